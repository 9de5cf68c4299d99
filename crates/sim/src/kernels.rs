//! The effect kernels. Each is a plain function over the batch's arrays, with bots (links,
//! pairs, joints) in the outer loop and lanes in the inner loop. Force kernels only add to the
//! force buffers and never touch positions, so their order does not matter.
//!
//! Forces are mobility-weighted: a "force" here is the velocity (cm/s) it produces.

use crate::batch::{Batch, Failure};
use crate::geometry::{nearest_on_wall, signed_distance};
use crate::plan::{HeadingRule, Plan};
use crate::scene::{NotchForm, Wall};
use crate::topology::wrap_half;
use std::f64::consts::PI;

/// Link springs: `F_i = k_link (|r_ij| - L) r_ij / |r_ij|` on both ends, equal and opposite.
pub fn links(plan: &Plan, b: &mut Batch) {
    let n = b.lanes;
    let k = plan.link_rate;
    for link in &plan.topo.links {
        let (i, j) = (link.inner * n, link.outer * n);
        for l in 0..n {
            let dx = b.x[j + l] - b.x[i + l];
            let dy = b.y[j + l] - b.y[i + l];
            let r = (dx * dx + dy * dy).sqrt();
            // r = 0 only for coincident bots: push them apart along x rather than divide by 0.
            let (ux, uy) = if r > 0.0 {
                (dx / r, dy / r)
            } else {
                (1.0, 0.0)
            };
            let f = k * (r - link.rest);
            b.fx[i + l] += f * ux;
            b.fy[i + l] += f * uy;
            b.fx[j + l] -= f * ux;
            b.fy[j + l] -= f * uy;
        }
    }
}

/// One-sided overlap springs between every listed pair closer than d.
pub fn sterics(plan: &Plan, b: &mut Batch, pairs: &[[usize; 2]]) {
    let n = b.lanes;
    let (k, d) = (plan.steric_rate, plan.d);
    for &[pi, pj] in pairs {
        let (i, j) = (pi * n, pj * n);
        for l in 0..n {
            let dx = b.x[j + l] - b.x[i + l];
            let dy = b.y[j + l] - b.y[i + l];
            let r2 = dx * dx + dy * dy;
            if r2 >= d * d {
                continue;
            }
            let r = r2.sqrt();
            let (ux, uy) = if r > 0.0 {
                (dx / r, dy / r)
            } else {
                (1.0, 0.0)
            };
            let f = k * (d - r);
            b.fx[i + l] -= f * ux;
            b.fy[i + l] -= f * uy;
            b.fx[j + l] += f * ux;
            b.fy[j + l] += f * uy;
        }
    }
}

/// Bar direction of a link and the gradient of that direction with respect to its outer bot,
/// `(-dy, dx) / r^2` (the inner bot's gradient is the negative).
#[inline]
fn bar(b: &Batch, inner: usize, outer: usize) -> (f64, f64, f64) {
    let dx = b.x[outer] - b.x[inner];
    let dy = b.y[outer] - b.y[inner];
    let r2 = (dx * dx + dy * dy).max(1e-300);
    (dy.atan2(dx), -dy / r2, dx / r2)
}

/// Notch barrier: when the two crest windows of a joint stop overlapping by the excess
/// `g = |wrap_half(c_b - c_a)| - (theta_a + theta_b)/2` (crest axes, modulo pi), every bot of the two links is pushed along
/// `-kappa f(g) grad g`. The gradients of a bar angle sum to zero over its two bots, so the
/// barrier exerts no net force (momentum-conserving, as a bending force must be).
pub fn notch(plan: &Plan, b: &mut Batch) {
    let n = b.lanes;
    let kappa = plan.notch_rate;
    let onset = plan.notch_onset;
    let links = &plan.topo.links;
    for joint in &plan.topo.joints {
        let la = links[joint.a];
        let lb = links[joint.b];
        let half = 0.5 * (la.width + lb.width);
        for l in 0..n {
            let (ai, ao) = (la.inner * n + l, la.outer * n + l);
            let (bi, bo) = (lb.inner * n + l, lb.outer * n + l);
            let (psi_a, gax, gay) = bar(b, ai, ao);
            let (psi_b, gbx, gby) = bar(b, bi, bo);
            let delta = wrap_half(psi_b + lb.offset - psi_a - la.offset);
            let g = delta.abs() - half + onset;
            if g <= 0.0 {
                continue;
            }
            let mag = match plan.notch_form {
                NotchForm::Literal => g.exp(),
                NotchForm::Continuous => g.exp_m1(),
            } * kappa
                * delta.signum();
            // grad g = sign(delta) (grad psi_b - grad psi_a); force = -kappa f(g) grad g.
            b.fx[bo] -= mag * gbx;
            b.fy[bo] -= mag * gby;
            b.fx[bi] += mag * gbx;
            b.fy[bi] += mag * gby;
            b.fx[ao] += mag * gax;
            b.fy[ao] += mag * gay;
            b.fx[ai] -= mag * gax;
            b.fy[ai] -= mag * gay;
        }
    }
}

/// Contact springs between bots and objects; accumulates the reaction on each object as a
/// velocity and an angular velocity (overdamped rigid body).
pub fn object_forces(plan: &Plan, b: &mut Batch) {
    let n = b.lanes;
    let k = plan.contact_rate;
    let rad = plan.radius;
    b.ofx.fill(0.0);
    b.ofy.fill(0.0);
    b.otq.fill(0.0);
    for (oi, o) in plan.objects.iter().enumerate() {
        let reach = o.bound + rad;
        for bot in 0..plan.topo.bots {
            for l in 0..n {
                let (i, io) = (bot * n + l, oi * n + l);
                let rx = b.x[i] - b.ox[io];
                let ry = b.y[i] - b.oy[io];
                if rx * rx + ry * ry >= reach * reach {
                    continue;
                }
                let (sn, cs) = b.oa[io].sin_cos();
                let body = [cs * rx + sn * ry, -sn * rx + cs * ry];
                let (sd, q) = signed_distance(body, &o.spec.shape);
                if sd >= rad {
                    continue;
                }
                // Outward normal in the body frame: from the surface point to the bot centre
                // (outside) or the reverse (inside); radial if the bot sits on the surface.
                let (mut nx, mut ny) = (body[0] - q[0], body[1] - q[1]);
                if sd < 0.0 {
                    (nx, ny) = (-nx, -ny);
                }
                let len = (nx * nx + ny * ny).sqrt();
                if len > 1e-12 {
                    (nx, ny) = (nx / len, ny / len);
                } else {
                    let ql = (q[0] * q[0] + q[1] * q[1]).sqrt().max(1e-300);
                    (nx, ny) = (q[0] / ql, q[1] / ql);
                }
                let wx = cs * nx - sn * ny;
                let wy = sn * nx + cs * ny;
                let f = k * (rad - sd);
                b.fx[i] += f * wx;
                b.fy[i] += f * wy;
                let m = o.spec.mobility;
                b.ofx[io] -= m * f * wx;
                b.ofy[io] -= m * f * wy;
                // Torque of the reaction about the centroid, lever to the contact point.
                let qx = cs * q[0] - sn * q[1];
                let qy = sn * q[0] + cs * q[1];
                b.otq[io] += o.rot_gain * (qx * (-f * wy) - qy * (-f * wx));
            }
        }
    }
}

/// Draws this step's noise for every bot of every lane, in the fixed per-replica order
/// (x, y, heading per bot).
pub fn draw_noise(plan: &Plan, b: &mut Batch) {
    let n = b.lanes;
    let trans = plan.trans_amp > 0.0;
    let rot = plan.rot_amp > 0.0;
    if !trans && !rot {
        return;
    }
    for bot in 0..plan.topo.bots {
        for l in 0..n {
            let i = bot * n + l;
            let s = &mut b.streams[l];
            if trans {
                b.nx[i] = s.normal();
                b.ny[i] = s.normal();
            }
            if rot {
                b.nr[i] = s.normal();
            }
        }
    }
    if let Some(f) = plan.noise_frame {
        for i in 0..b.nx.len() {
            let (x, y) = (b.nx[i], b.ny[i]);
            b.nx[i] = f.m[0] * x + f.m[1] * y;
            b.ny[i] = f.m[2] * x + f.m[3] * y;
            b.nr[i] *= f.rot_sign;
        }
    }
}

/// Position and heading update: propulsion, forces, noise, and the heading rule.
pub fn update(plan: &Plan, b: &mut Batch) {
    let dt = plan.dt;
    let v0 = plan.v0;
    let ta = plan.trans_amp;
    let ra = plan.rot_amp;
    let forces = plan.has_forces();
    match plan.heading {
        HeadingRule::Align { inv_length } => {
            let turn = if forces { inv_length * dt } else { 0.0 };
            for i in 0..b.x.len() {
                let (s, c) = b.phi[i].sin_cos();
                let (fx, fy) = (b.fx[i], b.fy[i]);
                b.x[i] += (v0 * c + fx) * dt + ta * b.nx[i];
                b.y[i] += (v0 * s + fy) * dt + ta * b.ny[i];
                b.phi[i] += turn * (c * fy - s * fx) + ra * b.nr[i];
            }
        }
        HeadingRule::FollowVelocity => {
            let vn = ta / dt;
            for i in 0..b.x.len() {
                let (s, c) = b.phi[i].sin_cos();
                let vx = v0 * c + b.fx[i] + vn * b.nx[i];
                let vy = v0 * s + b.fy[i] + vn * b.ny[i];
                b.x[i] += vx * dt;
                b.y[i] += vy * dt;
                if vx != 0.0 || vy != 0.0 {
                    b.phi[i] = vy.atan2(vx);
                }
            }
        }
    }
}

/// Moves objects by their accumulated velocities, then keeps them out of walls.
pub fn move_objects(plan: &Plan, b: &mut Batch) {
    let dt = plan.dt;
    for i in 0..b.ox.len() {
        b.ox[i] += b.ofx[i] * dt;
        b.oy[i] += b.ofy[i] * dt;
        b.oa[i] += b.otq[i] * dt;
    }
    let n = b.lanes;
    for (oi, o) in plan.objects.iter().enumerate() {
        for w in &plan.walls {
            for l in 0..n {
                let i = oi * n + l;
                let (x, y) = push_out([b.ox[i], b.oy[i]], w, o.bound);
                b.ox[i] = x;
                b.oy[i] = y;
            }
        }
    }
}

/// Moves point `p` out to distance `r` from wall `w` if it is closer.
#[inline]
fn push_out(p: [f64; 2], w: &Wall, r: f64) -> (f64, f64) {
    let q = nearest_on_wall(p, w);
    let (dx, dy) = (p[0] - q[0], p[1] - q[1]);
    let d2 = dx * dx + dy * dy;
    if d2 >= r * r {
        return (p[0], p[1]);
    }
    let d = d2.sqrt();
    let (ux, uy) = if d > 1e-12 {
        (dx / d, dy / d)
    } else {
        // Exactly on the wall: leave along its normal.
        match *w {
            Wall::Segment { a, b } => {
                let (tx, ty) = (b[0] - a[0], b[1] - a[1]);
                let t = (tx * tx + ty * ty).sqrt().max(1e-300);
                (-ty / t, tx / t)
            }
            Wall::Arc { center, .. } => {
                let (cx, cy) = (q[0] - center[0], q[1] - center[1]);
                let t = (cx * cx + cy * cy).sqrt().max(1e-300);
                (-cx / t, -cy / t)
            }
        }
    };
    (q[0] + r * ux, q[1] + r * uy)
}

/// Walls: a bot closer than d/2 to a wall is moved out along the wall normal; its heading is left
/// alone, so bots keep pushing into walls (which is what makes the stationary gait possible).
pub fn walls(plan: &Plan, b: &mut Batch) {
    let r = plan.radius;
    for w in &plan.walls {
        for i in 0..b.x.len() {
            let (x, y) = push_out([b.x[i], b.y[i]], w, r);
            b.x[i] = x;
            b.y[i] = y;
        }
    }
}

/// Clamps `phi` into the allowed headings of one or two windows; returns the clamped heading.
///
/// A window is the set of crest axes within `w/2` of its centre `c`, modulo pi (a crest fits
/// its notch either way round). With two windows the allowed set is their intersection and the
/// heading moves to its nearest point (a projection), by the smallest axis rotation, so a bot
/// never flips to face backwards. When the intersection is empty (a joint past its notch limit)
/// the target is the midpoint of the gap between the windows, which is continuous with the single
/// point left at g = 0. A window of width pi or more admits every heading.
#[inline]
pub fn clamp_heading(phi: f64, ca: f64, wa: f64, second: Option<(f64, f64)>) -> f64 {
    let (ha, a) = (0.5 * wa, wrap_half(phi - ca));
    let in_a = |x: f64| wa >= PI || x.abs() <= ha;
    let Some((cb, wb)) = second else {
        if in_a(a) {
            return phi;
        }
        let target = if a > 0.0 { ha } else { -ha };
        return phi + wrap_half(target - a);
    };
    let (hb, delta) = (0.5 * wb, wrap_half(cb - ca));
    let in_b = |x: f64| wb >= PI || wrap_half(x - delta).abs() <= hb;
    if in_a(a) && in_b(a) {
        return phi;
    }
    let mut best: Option<(f64, f64)> = None;
    let mut consider = |t: f64| {
        let dist = wrap_half(t - a).abs();
        if best.is_none_or(|(d, _)| dist < d) {
            best = Some((dist, t));
        }
    };
    let candidates = [
        (wa < PI).then_some(ha),
        (wa < PI).then_some(-ha),
        (wb < PI).then_some(delta + hb),
        (wb < PI).then_some(delta - hb),
    ];
    for t in candidates.into_iter().flatten() {
        // Tiny tolerance: an end point of one window lies exactly on the other's edge at g = 0.
        if in_a(wrap_half(t) * (1.0 - 1e-12)) && in_b(t - 1e-12 * (t - delta)) {
            consider(t);
        }
    }
    let target = match best {
        Some((_, t)) => t,
        // Disjoint windows: the midpoint of the gap between them.
        None if delta > 0.0 => 0.5 * (ha + delta - hb),
        None => 0.5 * (-ha + delta + hb),
    };
    phi + wrap_half(target - a)
}

/// Crest limits at the current positions, for every joint and end bot of every lane.
pub fn crest(plan: &Plan, b: &mut Batch) {
    let n = b.lanes;
    let links = &plan.topo.links;
    for joint in &plan.topo.joints {
        let (la, lb) = (links[joint.a], links[joint.b]);
        for l in 0..n {
            let (psi_a, _, _) = bar(b, la.inner * n + l, la.outer * n + l);
            let (psi_b, _, _) = bar(b, lb.inner * n + l, lb.outer * n + l);
            let i = joint.bot * n + l;
            b.phi[i] = clamp_heading(
                b.phi[i],
                psi_a + la.offset,
                la.width,
                Some((psi_b + lb.offset, lb.width)),
            );
        }
    }
    for end in &plan.topo.ends {
        let lk = links[end.link];
        for l in 0..n {
            let (psi, _, _) = bar(b, lk.inner * n + l, lk.outer * n + l);
            let i = end.bot * n + l;
            b.phi[i] = clamp_heading(b.phi[i], psi + lk.offset, lk.width, None);
        }
    }
}

/// Records the first non-finite position or heading of each lane.
pub fn check_finite(b: &mut Batch) {
    let n = b.lanes;
    for l in 0..n {
        if b.failed[l].is_some() {
            continue;
        }
        let bad = (0..b.x.len() / n).find(|&bot| {
            let i = bot * n + l;
            !(b.x[i].is_finite() && b.y[i].is_finite() && b.phi[i].is_finite())
        });
        if let Some(bot) = bad {
            b.failed[l] = Some(Failure { step: b.step, bot });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn clamp_single_window() {
        assert_eq!(clamp_heading(0.1, 0.0, 0.4, None), 0.1);
        assert!((clamp_heading(0.5, 0.0, 0.4, None) - 0.2).abs() < 1e-15);
        assert!((clamp_heading(-0.9, 0.0, 0.4, None) + 0.2).abs() < 1e-15);
        // A crest axis: a heading near the opposite direction is clamped into the opposite window.
        assert!((clamp_heading(PI - 0.5, 0.0, 0.4, None) - (PI - 0.2)).abs() < 1e-12);
        // A 180 deg notch admits everything.
        assert_eq!(clamp_heading(1.3, 0.0, PI, None), 1.3);
    }

    #[test]
    fn clamp_intersection_and_empty_fallback() {
        // Windows [-0.2, 0.2] and [0.1, 0.5]: intersection [0.1, 0.2].
        let phi = clamp_heading(0.4, 0.0, 0.4, Some((0.3, 0.4)));
        assert!((phi - 0.2).abs() < 1e-15);
        let phi = clamp_heading(-0.4, 0.0, 0.4, Some((0.3, 0.4)));
        assert!((phi - 0.1).abs() < 1e-15);
        // Disjoint [-0.2, 0.2] and [0.4, 0.8]: gap (0.2, 0.4), midpoint 0.3.
        let phi = clamp_heading(-1.0, 0.0, 0.4, Some((0.6, 0.4)));
        assert!((phi - 0.3).abs() < 1e-12);
        // Continuity at g = 0: touching windows give their common point from both sides.
        let touch = clamp_heading(1.0, 0.0, 0.4, Some((0.4, 0.4)));
        let gap = clamp_heading(1.0, 0.0, 0.4, Some((0.4 + 1e-9, 0.4)));
        assert!((touch - 0.2).abs() < 1e-9 && (touch - gap).abs() < 1e-9);
        // Window centres differing by pi are the same axis window.
        let phi = clamp_heading(0.4, 0.0, 0.4, Some((0.3 + PI, 0.4)));
        assert!((phi - 0.2).abs() < 1e-12);
        // A full window leaves the other alone.
        let phi = clamp_heading(0.9, 0.0, PI, Some((0.5, 0.4)));
        assert!((phi - 0.7).abs() < 1e-12);
    }
}
