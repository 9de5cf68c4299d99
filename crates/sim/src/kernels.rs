//! The effect kernels. Each is a plain function over the batch's arrays, with bots (links,
//! pairs, joints) in the outer loop and the eight lanes in the inner loop. Inner loops are free
//! of calls and of lane-dependent control flow (conditions become selects), so they compile to
//! SIMD code; every function is `#[inline(always)]` so it is compiled inside each dispatch
//! target (see `dispatch.rs`). Force kernels only add to the force buffers and never touch
//! positions.
//!
//! Forces are mobility-weighted: a "force" here is the velocity (cm/s) it produces.

use crate::batch::{Batch, Failure, FailureKind, Lane};
use crate::geometry::signed_distance;
use crate::math::{atan2, exp, round, sin_cos, wrap_half};
use crate::plan::{HeadingRule, Plan};
use crate::rng::LANES;
use crate::scene::{NotchForm, Wall};
use std::f64::consts::PI;

/// Link springs: `F_i = k_link (|r_ij| - L) r_ij / |r_ij|` on both ends, equal and opposite.
#[inline(always)]
pub fn links(plan: &Plan, b: &mut Batch) {
    let k = plan.link_rate;
    for link in &plan.topo.links {
        let (i, j) = (link.inner, link.outer);
        let (mut fxi, mut fyi) = (b.fx[i], b.fy[i]);
        let (mut fxj, mut fyj) = (b.fx[j], b.fy[j]);
        let mut broken = [false; LANES];
        for l in 0..LANES {
            let dx = b.x[j][l] - b.x[i][l];
            let dy = b.y[j][l] - b.y[i][l];
            let r = (dx * dx + dy * dy).sqrt();
            broken[l] = (r - link.rest).abs() > link.rest;
            // r = 0 only for coincident bots: push them apart along x rather than divide by 0.
            let pos = r > 0.0;
            let inv = if pos { 1.0 / r } else { 0.0 };
            let (ux, uy) = if pos {
                (dx * inv, dy * inv)
            } else {
                (1.0, 0.0)
            };
            let f = k * (r - link.rest);
            fxi[l] += f * ux;
            fyi[l] += f * uy;
            fxj[l] -= f * ux;
            fyj[l] -= f * uy;
        }
        (b.fx[i], b.fy[i], b.fx[j], b.fy[j]) = (fxi, fyi, fxj, fyj);
        if broken.iter().any(|&x| x) {
            b.any_broken = true;
            for l in 0..LANES {
                if broken[l] && b.broken[l].is_none() {
                    b.broken[l] = Some(i);
                }
            }
        }
    }
}

/// Neighbour lists pay off once there are more pairs than bots (N >= 5 chains): only about
/// one pair per bot is ever close.
fn uses_neighbour_list(plan: &Plan) -> bool {
    plan.pairs.len() + plan.inter_pairs.len() > plan.topo.bots
}

/// Extra distance beyond d kept in the neighbour list (cm).
const SKIN: f64 = 0.3;

/// Rebuilds the steric candidate list: every pair closer than d + skin in any lane, in the
/// (i, j) order of the full pair list. A lane adds a pair's force only when that pair overlaps
/// in that lane, so the force sums are term for term those of the full list: the result is the
/// same whatever the batch holds.
#[inline(always)]
pub fn rebuild_neighbours(plan: &Plan, b: &mut Batch) {
    b.near.clear();
    let cut = plan.d + SKIN;
    let mut all: Vec<[usize; 2]> = plan
        .pairs
        .iter()
        .chain(&plan.inter_pairs)
        .copied()
        .collect();
    all.sort_unstable();
    if !uses_neighbour_list(plan) {
        b.near = all;
        return;
    }
    for [i, j] in all {
        let mut close = false;
        for l in 0..LANES {
            let dx = b.x[j][l] - b.x[i][l];
            let dy = b.y[j][l] - b.y[i][l];
            close |= dx * dx + dy * dy < cut * cut;
        }
        if close {
            b.near.push([i, j]);
        }
    }
    b.ref_x.clone_from(&b.x);
    b.ref_y.clone_from(&b.y);
}

/// Rebuilds the list once some bot in some lane has moved more than skin/2 since the last build
/// (so no pair can have come within d unseen).
#[inline(always)]
pub fn maybe_rebuild_neighbours(plan: &Plan, b: &mut Batch) {
    if !uses_neighbour_list(plan) {
        return;
    }
    let lim = 0.25 * SKIN * SKIN;
    let mut far = false;
    for i in 0..b.x.len() {
        for l in 0..LANES {
            let dx = b.x[i][l] - b.ref_x[i][l];
            let dy = b.y[i][l] - b.ref_y[i][l];
            far |= dx * dx + dy * dy > lim;
        }
    }
    if far {
        rebuild_neighbours(plan, b);
    }
}

/// One-sided overlap springs between every pair closer than d (same chain and between chains).
#[inline(always)]
pub fn sterics(plan: &Plan, b: &mut Batch) {
    let (k, d) = (plan.steric_rate, plan.d);
    for idx in 0..b.near.len() {
        let [i, j] = b.near[idx];
        let mut any = false;
        for l in 0..LANES {
            let dx = b.x[j][l] - b.x[i][l];
            let dy = b.y[j][l] - b.y[i][l];
            any |= dx * dx + dy * dy < d * d;
        }
        if !any {
            continue; // no lane in contact: nothing to add
        }
        let (mut fxi, mut fyi) = (b.fx[i], b.fy[i]);
        let (mut fxj, mut fyj) = (b.fx[j], b.fy[j]);
        for l in 0..LANES {
            let dx = b.x[j][l] - b.x[i][l];
            let dy = b.y[j][l] - b.y[i][l];
            let r2 = dx * dx + dy * dy;
            let r = r2.sqrt();
            let touch = r2 < d * d;
            let pos = r > 0.0;
            let inv = if pos { 1.0 / r } else { 0.0 };
            let (ux, uy) = if pos {
                (dx * inv, dy * inv)
            } else {
                (1.0, 0.0)
            };
            let f = k * (d - r);
            // Selects, not additions of zero, so a pair that does not touch leaves the sums
            // bit for bit unchanged.
            fxi[l] = if touch { fxi[l] - f * ux } else { fxi[l] };
            fyi[l] = if touch { fyi[l] - f * uy } else { fyi[l] };
            fxj[l] = if touch { fxj[l] + f * ux } else { fxj[l] };
            fyj[l] = if touch { fyj[l] + f * uy } else { fyj[l] };
        }
        (b.fx[i], b.fy[i], b.fx[j], b.fy[j]) = (fxi, fyi, fxj, fyj);
    }
}

/// Bar angle of every link at the current positions.
#[inline(always)]
pub fn bar_angles(plan: &Plan, b: &mut Batch) {
    for (k, link) in plan.topo.links.iter().enumerate() {
        let (i, j) = (link.inner, link.outer);
        let mut psi = [0.0; LANES];
        for l in 0..LANES {
            psi[l] = atan2(b.y[j][l] - b.y[i][l], b.x[j][l] - b.x[i][l]);
        }
        b.psi[k] = psi;
    }
}

/// Gradient of a bar angle with respect to its outer bot, `(-dy, dx) / r^2` (the inner bot's
/// gradient is the negative).
#[inline(always)]
fn bar_gradient(b: &Batch, inner: usize, outer: usize, l: usize) -> (f64, f64) {
    let dx = b.x[outer][l] - b.x[inner][l];
    let dy = b.y[outer][l] - b.y[inner][l];
    let r2 = (dx * dx + dy * dy).max(1e-300);
    (-dy / r2, dx / r2)
}

/// Notch barrier: when the two crest windows of a joint stop overlapping by the excess
/// `g = |wrap_half(c_b - c_a)| - (theta_a + theta_b)/2 + onset` (crest axes, modulo pi), every bot of the
/// two links is pushed along `-kappa f(g) grad g`. The gradients of a bar angle sum to zero over
/// its two bots, so the barrier exerts no net force (momentum-conserving, as a bending force
/// must be). Uses the bar angles left by the previous step's crest kernel (same positions).
#[inline(always)]
pub fn notch(plan: &Plan, b: &mut Batch) {
    let kappa = plan.notch_rate;
    let onset = plan.notch_onset;
    let literal = plan.notch_form == NotchForm::Literal;
    let links = &plan.topo.links;
    for joint in &plan.topo.joints {
        let la = links[joint.a];
        let lb = links[joint.b];
        let half = 0.5 * (la.width + lb.width);
        let (pa, pb) = (b.psi[joint.a], b.psi[joint.b]);
        let (mut delta, mut g) = ([0.0; LANES], [0.0; LANES]);
        let mut any = false;
        for l in 0..LANES {
            delta[l] = wrap_half(pb[l] + lb.offset - pa[l] - la.offset);
            g[l] = delta[l].abs() - half + onset;
            any |= g[l] > 0.0;
        }
        if !any {
            continue; // common case: every lane inside its limits
        }
        let mut mag = [0.0; LANES];
        for l in 0..LANES {
            let f = if literal { exp(g[l]) } else { exp(g[l]) - 1.0 };
            let s = if delta[l] < 0.0 { -1.0 } else { 1.0 };
            mag[l] = if g[l] > 0.0 { kappa * f * s } else { 0.0 };
        }
        // grad g = sign(delta) (grad psi_b - grad psi_a); force = -kappa f(g) grad g.
        for l in 0..LANES {
            let m = mag[l];
            if m == 0.0 {
                continue;
            }
            let (gbx, gby) = bar_gradient(b, lb.inner, lb.outer, l);
            let (gax, gay) = bar_gradient(b, la.inner, la.outer, l);
            b.fx[lb.outer][l] -= m * gbx;
            b.fy[lb.outer][l] -= m * gby;
            b.fx[lb.inner][l] += m * gbx;
            b.fy[lb.inner][l] += m * gby;
            b.fx[la.outer][l] += m * gax;
            b.fy[la.outer][l] += m * gay;
            b.fx[la.inner][l] -= m * gax;
            b.fy[la.inner][l] -= m * gay;
        }
    }
}

/// Contact springs between bots and objects; accumulates the reaction on each object as a
/// velocity and an angular velocity (overdamped rigid body).
#[inline(always)]
pub fn object_forces(plan: &Plan, b: &mut Batch) {
    let k = plan.contact_rate;
    let rad = plan.radius;
    for (oi, o) in plan.objects.iter().enumerate() {
        let reach = o.bound + rad;
        let (mut ofx, mut ofy, mut otq) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        let mut rot = [(0.0, 0.0); LANES];
        for l in 0..LANES {
            rot[l] = sin_cos(b.oa[oi][l]);
        }
        for bot in 0..plan.topo.bots {
            for l in 0..LANES {
                let rx = b.x[bot][l] - b.ox[oi][l];
                let ry = b.y[bot][l] - b.oy[oi][l];
                if rx * rx + ry * ry >= reach * reach {
                    continue;
                }
                let (sn, cs) = rot[l];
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
                b.fx[bot][l] += f * wx;
                b.fy[bot][l] += f * wy;
                let m = o.spec.mobility;
                ofx[l] -= m * f * wx;
                ofy[l] -= m * f * wy;
                // Torque of the reaction about the centroid, lever to the contact point.
                let qx = cs * q[0] - sn * q[1];
                let qy = sn * q[0] + cs * q[1];
                otq[l] += o.rot_gain * (qx * (-f * wy) - qy * (-f * wx));
            }
        }
        (b.ofx[oi], b.ofy[oi], b.otq[oi]) = (ofx, ofy, otq);
    }
}

/// Draws this step's noise for every bot of every lane, in the fixed per-replica order
/// (x, y, heading per bot), and leaves it at `b.normals[b.noise_at..]`.
#[inline(always)]
pub fn draw_noise(plan: &Plan, b: &mut Batch) {
    let trans = plan.trans_amp > 0.0;
    let rot = plan.rot_amp > 0.0;
    if !trans && !rot {
        return;
    }
    let nb = plan.topo.bots;
    // Slots used per bot: x and y if translational, heading if rotational.
    let per = 2 * usize::from(trans) + usize::from(rot);
    let total = per * nb;
    let c = plan.noise_substeps;
    if c <= 1 {
        b.noise_at = take_normals(b, total);
    } else {
        // Sum c fine draws per slot: the coarse step's increment is exactly the sum of the c fine
        // increments a run at dt / c with the same seed would use.
        b.noise_sum.resize(total, [0.0; LANES]);
        b.noise_sum[..total].fill([0.0; LANES]);
        let mut at = 0;
        for _ in 0..c {
            at = take_normals(b, total);
            for k in 0..total {
                for l in 0..LANES {
                    b.noise_sum[k][l] += b.normals[at + k][l];
                }
            }
        }
        // The last slice taken is this step's to overwrite: its normals are used up.
        let norm = 1.0 / (c as f64).sqrt();
        for k in 0..total {
            for l in 0..LANES {
                b.normals[at + k][l] = b.noise_sum[k][l] * norm;
            }
        }
        b.noise_at = at;
    }
    if let Some(f) = plan.noise_frame {
        for bot in 0..nb {
            let base = b.noise_at + bot * per;
            for l in 0..LANES {
                if trans {
                    let (x, y) = (b.normals[base][l], b.normals[base + 1][l]);
                    b.normals[base][l] = f.m[0] * x + f.m[1] * y;
                    b.normals[base + 1][l] = f.m[2] * x + f.m[3] * y;
                }
                if rot {
                    b.normals[base + per - 1][l] *= f.rot_sign;
                }
            }
        }
    }
}

/// Takes the next `total` normals of every lane's stream and returns where they start in
/// `b.normals`. Normals come in Box-Muller pairs; a pool refilled with just enough whole pairs
/// keeps the odd one left over for the next call, so every normal of a replica's stream is used
/// once and in order, however the stream is cut into steps. (Drawing further ahead was measured
/// slower: a step's own draws overlap with its update on an out-of-order CPU, a burst does not.)
#[inline(always)]
fn take_normals(b: &mut Batch, total: usize) -> usize {
    if b.filled - b.next < total {
        b.normals.copy_within(b.next..b.filled, 0);
        b.filled -= b.next;
        b.next = 0;
        let end = b.filled + 2 * (total - b.filled).div_ceil(2);
        if b.normals.len() < end {
            b.normals.resize(end, [0.0; LANES]);
        }
        for k in (b.filled..end).step_by(2) {
            let (z0, z1) = b.rng.normal_pair();
            b.normals[k] = z0;
            b.normals[k + 1] = z1;
        }
        b.filled = end;
    }
    let at = b.next;
    b.next += total;
    at
}

/// Position and heading update over `frac` of a step: propulsion, forces, `frac` of the step's
/// noise (sub-steps share it evenly), and the heading rule.
#[inline(always)]
pub fn update(plan: &Plan, b: &mut Batch, frac: f64) {
    let dt = plan.dt * frac;
    let v0 = plan.v0;
    let trans = plan.trans_amp > 0.0;
    let rot = plan.rot_amp > 0.0;
    let per = 2 * usize::from(trans) + usize::from(rot);
    let ta = if trans { plan.trans_amp * frac } else { 0.0 };
    let ra = if rot { plan.rot_amp * frac } else { 0.0 };
    let forces = plan.has_forces();
    let zero = [0.0; LANES];
    let noise = |b: &Batch, i: usize| {
        let at = b.noise_at + i * per;
        let (nx, ny) = if trans {
            (b.normals[at], b.normals[at + 1])
        } else {
            (zero, zero)
        };
        let nr = if rot { b.normals[at + per - 1] } else { zero };
        (nx, ny, nr)
    };
    match plan.heading {
        HeadingRule::Align { inv_length } => {
            let turn = inv_length * dt;
            let projections = !b.cx.is_empty();
            for i in 0..b.x.len() {
                let (nx, ny, nr) = noise(b, i);
                let (fx, fy) = (b.fx[i], b.fy[i]);
                let (mut x, mut y, mut phi) = (b.x[i], b.y[i], b.phi[i]);
                if projections {
                    // The heading also turns toward the displacement the rigid links and contact
                    // projections gave last step (their forces, in the rigid limit).
                    let (cx, cy) = (b.cx[i], b.cy[i]);
                    for l in 0..LANES {
                        let (s, c) = sin_cos(phi[l]);
                        x[l] += (v0 * c + fx[l]) * dt + ta * nx[l];
                        y[l] += (v0 * s + fy[l]) * dt + ta * ny[l];
                        let (hx, hy) = (fx[l] + cx[l], fy[l] + cy[l]);
                        phi[l] += turn * (c * hy - s * hx) + ra * nr[l];
                    }
                } else if forces {
                    for l in 0..LANES {
                        let (s, c) = sin_cos(phi[l]);
                        x[l] += (v0 * c + fx[l]) * dt + ta * nx[l];
                        y[l] += (v0 * s + fy[l]) * dt + ta * ny[l];
                        phi[l] += turn * (c * fy[l] - s * fx[l]) + ra * nr[l];
                    }
                } else {
                    // The same update with the forces, all zero, left out (x + 0 = x: the same
                    // numbers, fewer loads).
                    for l in 0..LANES {
                        let (s, c) = sin_cos(phi[l]);
                        x[l] += (v0 * c) * dt + ta * nx[l];
                        y[l] += (v0 * s) * dt + ta * ny[l];
                        phi[l] += ra * nr[l];
                    }
                }
                (b.x[i], b.y[i], b.phi[i]) = (x, y, phi);
            }
        }
        HeadingRule::FollowVelocity => {
            let vn = ta / dt;
            for i in 0..b.x.len() {
                let (nx, ny, _) = noise(b, i);
                let (fx, fy) = (b.fx[i], b.fy[i]);
                let (mut x, mut y, mut phi) = (b.x[i], b.y[i], b.phi[i]);
                for l in 0..LANES {
                    let (s, c) = sin_cos(phi[l]);
                    let vx = v0 * c + fx[l] + vn * nx[l];
                    let vy = v0 * s + fy[l] + vn * ny[l];
                    x[l] += vx * dt;
                    y[l] += vy * dt;
                    let moving = (vx != 0.0) | (vy != 0.0);
                    phi[l] = if moving { atan2(vy, vx) } else { phi[l] };
                }
                (b.x[i], b.y[i], b.phi[i]) = (x, y, phi);
            }
        }
    }
}

/// Moves objects by their accumulated velocities over `frac` of a step (walls keep them out
/// later, with the bots: `contacts::object_walls`).
#[inline(always)]
pub fn move_objects(plan: &Plan, b: &mut Batch, frac: f64) {
    let dt = plan.dt * frac;
    for o in 0..b.ox.len() {
        for l in 0..LANES {
            b.ox[o][l] += b.ofx[o][l] * dt;
            b.oy[o][l] += b.ofy[o][l] * dt;
            b.oa[o][l] += b.otq[o][l] * dt;
        }
    }
}

/// Nearest point on a wall for every lane.
#[inline(always)]
fn nearest_lanes(w: &Wall, x: &Lane, y: &Lane) -> (Lane, Lane) {
    let (mut qx, mut qy) = ([0.0; LANES], [0.0; LANES]);
    match *w {
        Wall::Segment { a, b } => {
            let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
            let inv = 1.0 / (ex * ex + ey * ey);
            for l in 0..LANES {
                let t = (((x[l] - a[0]) * ex + (y[l] - a[1]) * ey) * inv).clamp(0.0, 1.0);
                qx[l] = a[0] + t * ex;
                qy[l] = a[1] + t * ey;
            }
        }
        Wall::Arc {
            center,
            radius,
            start,
            sweep,
        } => {
            let (s0, c0) = start.sin_cos();
            let (s1, c1) = (start + sweep).sin_cos();
            let e0 = [center[0] + radius * c0, center[1] + radius * s0];
            let e1 = [center[0] + radius * c1, center[1] + radius * s1];
            let full = sweep >= 2.0 * PI;
            for l in 0..LANES {
                let (dx, dy) = (x[l] - center[0], y[l] - center[1]);
                let r = (dx * dx + dy * dy).sqrt();
                let on = r > 0.0;
                let (ux, uy) = if on { (dx / r, dy / r) } else { (1.0, 0.0) };
                // Angle past the start, in [0, 2 pi).
                let rel0 = atan2(uy, ux) - start;
                let rel = rel0 - 2.0 * PI * round((rel0 - PI) * (0.5 / PI));
                let inside = full || rel <= sweep;
                let d0 = (x[l] - e0[0]).powi(2) + (y[l] - e0[1]).powi(2);
                let d1 = (x[l] - e1[0]).powi(2) + (y[l] - e1[1]).powi(2);
                let (ex, ey) = if d0 <= d1 {
                    (e0[0], e0[1])
                } else {
                    (e1[0], e1[1])
                };
                qx[l] = if inside { center[0] + radius * ux } else { ex };
                qy[l] = if inside { center[1] + radius * uy } else { ey };
            }
        }
    }
    (qx, qy)
}

/// Which walls a bot touched in a wall projection, per lane: the last contact normal and the
/// number of distinct contact directions (0 free, 1 on one wall, 2 or more: a corner, or stuck).
/// The rigid-link solve that follows lets a bot on one wall slide along it only (a bot in a
/// corner moves freely), so the wall projection after the solve has little left to undo.
pub(crate) struct WallContacts<'a> {
    pub nx: &'a mut Lane,
    pub ny: &'a mut Lane,
    pub hits: &'a mut Lane,
}

/// Moves every lane's point out to distance `r` from wall `w` where it is closer; returns whether
/// any lane moved. With `rec`, records the contact normals of the lanes it moved and of those it
/// found touching the wall (within [`TOUCH`] of `r`): a bot left on a wall by the last
/// projection must slide along it in the next solve too, or the solve pushes it back in.
#[inline(always)]
fn push_out(w: &Wall, r: f64, x: &mut Lane, y: &mut Lane, rec: Option<&mut WallContacts>) -> bool {
    let (qx, qy) = nearest_lanes(w, x, y);
    // Direction used when a point sits exactly on the wall: the segment's left normal, or toward
    // an arc's centre. Precomputed so the lane loop has no branches.
    let (nx0, ny0, arc_c, inv_radius) = match *w {
        Wall::Segment { a, b } => {
            let (tx, ty) = (b[0] - a[0], b[1] - a[1]);
            let t = (tx * tx + ty * ty).sqrt();
            (-ty / t, tx / t, [0.0, 0.0], 0.0)
        }
        Wall::Arc { center, radius, .. } => (0.0, 0.0, center, 1.0 / radius),
    };
    let is_arc = inv_radius > 0.0;
    let touch = if rec.is_some() { r * (1.0 + TOUCH) } else { r };
    // Most bots are far from most walls: skip the square root and division unless some lane
    // is in contact (a whole-vector test, so it cannot change any lane's result).
    let mut any = false;
    for l in 0..LANES {
        let (dx, dy) = (x[l] - qx[l], y[l] - qy[l]);
        any |= dx * dx + dy * dy < touch * touch;
    }
    if !any {
        return false;
    }
    let (mut moved, mut touching) = ([false; LANES], [false; LANES]);
    let (mut nx, mut ny) = ([0.0; LANES], [0.0; LANES]);
    for l in 0..LANES {
        let (dx, dy) = (x[l] - qx[l], y[l] - qy[l]);
        let d2 = dx * dx + dy * dy;
        let d = d2.sqrt();
        let tiny = d <= 1e-12;
        let inv = 1.0 / if tiny { 1.0 } else { d };
        let fbx = if is_arc {
            (arc_c[0] - qx[l]) * inv_radius
        } else {
            nx0
        };
        let fby = if is_arc {
            (arc_c[1] - qy[l]) * inv_radius
        } else {
            ny0
        };
        let ux = if tiny { fbx } else { dx * inv };
        let uy = if tiny { fby } else { dy * inv };
        let inside = d2 < r * r;
        x[l] = if inside { qx[l] + r * ux } else { x[l] };
        y[l] = if inside { qy[l] + r * uy } else { y[l] };
        moved[l] = inside;
        touching[l] = d2 < touch * touch;
        (nx[l], ny[l]) = (ux, uy);
    }
    if let Some(c) = rec {
        for l in 0..LANES {
            let same = (c.hits[l] > 0.0) & ((c.nx[l] * nx[l] + c.ny[l] * ny[l]).abs() > 0.999);
            let hits = if same { c.hits[l] } else { c.hits[l] + 1.0 };
            c.hits[l] = if touching[l] { hits } else { c.hits[l] };
            c.nx[l] = if touching[l] { nx[l] } else { c.nx[l] };
            c.ny[l] = if touching[l] { ny[l] } else { c.ny[l] };
        }
    }
    moved.iter().any(|&m| m)
}

/// Lanes whose point is inside wall `w` by more than rounding.
#[inline(always)]
fn inside_wall(w: &Wall, r: f64, x: &Lane, y: &Lane) -> [bool; LANES] {
    let (qx, qy) = nearest_lanes(w, x, y);
    let lim = (r - 1e-9) * (r - 1e-9);
    let mut out = [false; LANES];
    for l in 0..LANES {
        let (dx, dy) = (x[l] - qx[l], y[l] - qy[l]);
        out[l] = dx * dx + dy * dy < lim;
    }
    out
}

/// Relative slack within which a bot counts as touching a wall when contacts are recorded (a
/// bot the last projection put on a wall sits at d/2 up to rounding).
const TOUCH: f64 = 1e-6;

/// Most projection sweeps over several walls before a bot is declared stuck.
const WALL_SWEEPS: usize = 16;

/// Walls: a bot closer than d/2 to a wall is moved out along the wall normal; its heading is left
/// alone, so bots keep pushing into walls (which is what makes the stationary gait possible).
///
/// With several walls the projections are repeated (Gauss-Seidel, at most [`WALL_SWEEPS`]
/// sweeps) until none moves the bot. Where no position satisfies every wall (a gap narrower
/// than d) the sweeps cannot converge; the bot then stays where it was at the start of the step,
/// which did satisfy them: it cannot enter the gap, and never ends a step inside a wall.
///
/// With `record` (the projections before a rigid-link solve) it notes, per bot and lane, the
/// walls the bot touched ([`WallContacts`] in `Batch::wall_*`; a stuck bot counts as pinned).
#[inline(always)]
pub fn walls(plan: &Plan, b: &mut Batch, record: bool) {
    let r = plan.radius;
    let record = record && !b.wall_hits.is_empty();
    if record {
        b.wall_hits.fill([0.0; LANES]);
    }
    if plan.walls.len() == 1 {
        let w = &plan.walls[0];
        for i in 0..b.x.len() {
            let mut rec = record.then(|| WallContacts {
                nx: &mut b.wall_nx[i],
                ny: &mut b.wall_ny[i],
                hits: &mut b.wall_hits[i],
            });
            push_out(w, r, &mut b.x[i], &mut b.y[i], rec.as_mut());
        }
        return;
    }
    for i in 0..b.x.len() {
        let (mut x, mut y) = (b.x[i], b.y[i]);
        for _ in 0..WALL_SWEEPS {
            let mut moved = false;
            for w in &plan.walls {
                let mut rec = record.then(|| WallContacts {
                    nx: &mut b.wall_nx[i],
                    ny: &mut b.wall_ny[i],
                    hits: &mut b.wall_hits[i],
                });
                moved |= push_out(w, r, &mut x, &mut y, rec.as_mut());
            }
            if !moved {
                break;
            }
        }
        let mut stuck = [false; LANES];
        for w in &plan.walls {
            let inside = inside_wall(w, r, &x, &y);
            for l in 0..LANES {
                stuck[l] |= inside[l];
            }
        }
        for l in 0..LANES {
            x[l] = if stuck[l] { b.prev_x[i][l] } else { x[l] };
            y[l] = if stuck[l] { b.prev_y[i][l] } else { y[l] };
        }
        if record {
            for l in 0..LANES {
                b.wall_hits[i][l] = if stuck[l] { 2.0 } else { b.wall_hits[i][l] };
            }
        }
        (b.x[i], b.y[i]) = (x, y);
    }
}

/// Clamps `phi` into the allowed headings of one or two windows; returns the clamped heading.
///
/// A window is the set of crest axes within `w/2` of its centre `c`, modulo pi (a crest fits
/// its notch either way round). With two windows the allowed set is their intersection and the
/// heading moves to its nearest point (a projection), by the smallest axis rotation, so a bot
/// never flips to face backwards. When the intersection is empty (a joint past its notch limit)
/// the target is the midpoint of the gap between the windows, which is continuous with the single
/// point left at g = 0. A window of width pi or more admits every heading. Written with selects
/// and non-short-circuit `&`/`|` only, so a loop over lanes vectorises.
#[inline(always)]
pub fn clamp_heading(phi: f64, ca: f64, wa: f64, second: Option<(f64, f64)>) -> f64 {
    let (ha, a) = (0.5 * wa, wrap_half(phi - ca));
    let full_a = wa >= PI;
    let Some((cb, wb)) = second else {
        let inside = full_a | (a.abs() <= ha);
        let edge = if a > 0.0 { ha } else { -ha };
        let target = if inside { a } else { edge };
        return phi + wrap_half(target - a);
    };
    let (hb, delta) = (0.5 * wb, wrap_half(cb - ca));
    let full_b = wb >= PI;
    let in_a = |x: f64| full_a | (x.abs() <= ha);
    let in_b = |x: f64| full_b | (wrap_half(x - delta).abs() <= hb);
    // Candidate nearest points: the window edges that lie in the other window. The 1e-12 nudge
    // toward the other window's centre keeps an edge that lies exactly on the other window's
    // edge (g = 0).
    let shrink = 1.0 - 1e-12;
    let c1 = (ha, !full_a & in_b(ha * shrink + delta * 1e-12));
    let c2 = (-ha, !full_a & in_b(-ha * shrink + delta * 1e-12));
    let c3 = (delta + hb, !full_b & in_a(wrap_half(delta + hb) * shrink));
    let c4 = (delta - hb, !full_b & in_a(wrap_half(delta - hb) * shrink));
    let mut best = f64::INFINITY;
    let mut target = 0.0;
    for (t, ok) in [c1, c2, c3, c4] {
        let dist = wrap_half(t - a).abs();
        let better = ok & (dist < best);
        best = if better { dist } else { best };
        target = if better { t } else { target };
    }
    let any = c1.1 | c2.1 | c3.1 | c4.1;
    // Disjoint windows: the midpoint of the gap between them.
    let gap = if delta > 0.0 {
        0.5 * (ha + delta - hb)
    } else {
        0.5 * (-ha + delta + hb)
    };
    let target = if any { target } else { gap };
    let target = if in_a(a) & in_b(a) { a } else { target };
    phi + wrap_half(target - a)
}

/// Crest limits at the current positions (bar angles already computed), for every joint and end
/// bot of every lane.
#[inline(always)]
pub fn crest(plan: &Plan, b: &mut Batch) {
    let links = &plan.topo.links;
    for joint in &plan.topo.joints {
        let (la, lb) = (links[joint.a], links[joint.b]);
        let (pa, pb) = (b.psi[joint.a], b.psi[joint.b]);
        let phi = &mut b.phi[joint.bot];
        for l in 0..LANES {
            phi[l] = clamp_heading(
                phi[l],
                pa[l] + la.offset,
                la.width,
                Some((pb[l] + lb.offset, lb.width)),
            );
        }
    }
    for end in &plan.topo.ends {
        let lk = links[end.link];
        let p = b.psi[end.link];
        let phi = &mut b.phi[end.bot];
        for l in 0..LANES {
            phi[l] = clamp_heading(phi[l], p[l] + lk.offset, lk.width, None);
        }
    }
}

/// Records the first non-finite position or heading, or broken link, of each real lane.
#[inline(always)]
pub fn check_finite(b: &mut Batch) {
    // v - v is 0 for a finite v and NaN for an infinite or NaN one, so the sums stay 0 exactly
    // while every value is finite: three subtractions and adds per bot instead of classifying
    // every value (which cost a fifth of a free bot's step).
    let mut acc = [0.0; LANES];
    for i in 0..b.x.len() {
        let (x, y, phi) = (&b.x[i], &b.y[i], &b.phi[i]);
        for l in 0..LANES {
            #[allow(clippy::eq_op)] // v - v is the test itself
            let nan_if_not_finite = ((x[l] - x[l]) + (y[l] - y[l])) + (phi[l] - phi[l]);
            acc[l] += nan_if_not_finite;
        }
    }
    if acc.iter().all(|&a| a == 0.0) && !b.any_broken {
        return;
    }
    let broken = b.broken;
    b.broken = [None; LANES];
    b.any_broken = false;
    for l in 0..b.failed.len() {
        if b.failed[l].is_some() {
            continue;
        }
        let nonfinite = (0..b.x.len()).find(|&i| {
            !(b.x[i][l].is_finite() && b.y[i][l].is_finite() && b.phi[i][l].is_finite())
        });
        b.failed[l] = match (nonfinite, broken[l]) {
            (Some(bot), _) => Some(Failure {
                step: b.step,
                bot,
                kind: FailureKind::NonFinite,
            }),
            (None, Some(bot)) => Some(Failure {
                step: b.step,
                bot,
                kind: FailureKind::LinkBroken,
            }),
            (None, None) => None,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_finite_flags_exactly_the_lanes_with_a_nan_or_infinity() {
        let scenes = crate::standard::standard_scenes();
        let scene = &scenes
            .iter()
            .find(|(n, _)| *n == "n7-free")
            .expect("standard scene")
            .1;
        let plan = Plan::compile(scene);
        let mut b = Batch::new(&plan, 1, &[0, 1, 2, 3, 4, 5]).expect("initial condition");
        // Huge but finite values are not failures.
        b.x[0][0] = 1e300;
        b.phi[6][5] = -1e300;
        check_finite(&mut b);
        assert!(b.failures().iter().all(|f| f.is_none()));
        b.y[3][1] = f64::NAN;
        b.phi[5][4] = f64::NEG_INFINITY;
        b.x[6][4] = f64::INFINITY;
        check_finite(&mut b);
        let got: Vec<Option<(usize, FailureKind)>> = b
            .failures()
            .iter()
            .map(|f| f.map(|f| (f.bot, f.kind)))
            .collect();
        let nf = FailureKind::NonFinite;
        assert_eq!(got, [None, Some((3, nf)), None, None, Some((5, nf)), None]);
        // A broken link is reported for its lane only, once.
        b.broken[2] = Some(4);
        b.any_broken = true;
        check_finite(&mut b);
        assert_eq!(
            b.failures()[2].map(|f| f.kind),
            Some(FailureKind::LinkBroken)
        );
        assert!(!b.any_broken && b.broken.iter().all(|x| x.is_none()));
        assert!(b.failures()[0].is_none() && b.failures()[3].is_none());
    }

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
