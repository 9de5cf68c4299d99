//! Force kernels: each reads the state (`&State`, so it cannot move a bot) and adds to the
//! force buffers ([`Forces`]). Forces are mobility-weighted: a "force" here is the velocity
//! (cm/s) it produces. The position update (`motion::update`) turns them into motion.
//!
//! Each is a plain function with bots (links, pairs, joints) in the outer loop and the eight
//! lanes in the inner loop. Inner loops are free of calls and of lane-dependent control flow
//! (conditions become selects), so they compile to SIMD code; every function is
//! `#[inline(always)]` so it is compiled inside each dispatch target (see `dispatch.rs`).

use crate::geometry::signed_distance;
use crate::math::{exp, sin_cos, wrap_half_closed};
use crate::plan::Plan;
use crate::rng::LANES;
use crate::scene::NotchForm;
use crate::state::{Breaks, Lane, State, any_closer};

/// What the force kernels write: per bot the force (as a velocity), per object the reaction
/// of its contacts as a velocity and an angular velocity.
#[derive(Debug, Clone)]
pub(crate) struct Forces {
    /// Bot forces (cm/s), zeroed at the start of every (sub)step that has force kernels.
    pub fx: Vec<Lane>,
    pub fy: Vec<Lane>,
    /// Object velocities (cm/s) and angular velocities (rad/s), overwritten by the object
    /// kernel every (sub)step.
    pub ofx: Vec<Lane>,
    pub ofy: Vec<Lane>,
    pub otq: Vec<Lane>,
}

impl Forces {
    /// Zero buffers for `bots` bots and `objects` objects.
    pub fn new(bots: usize, objects: usize) -> Forces {
        Forces {
            fx: vec![[0.0; LANES]; bots],
            fy: vec![[0.0; LANES]; bots],
            ofx: vec![[0.0; LANES]; objects],
            ofy: vec![[0.0; LANES]; objects],
            otq: vec![[0.0; LANES]; objects],
        }
    }

    /// Clears the bot forces before the force kernels add to them.
    #[inline(always)]
    pub fn clear(&mut self) {
        for f in self.fx.iter_mut().chain(self.fy.iter_mut()) {
            *f = [0.0; LANES];
        }
    }
}

/// Link springs: `F_i = k_link (|r_ij| - L) r_ij / |r_ij|` on both ends, equal and opposite.
#[inline(always)]
pub(crate) fn links(plan: &Plan, s: &State, out: &mut Forces, breaks: &mut Breaks) {
    let k = plan.link_rate;
    for link in &plan.topo.links {
        let (i, j) = (link.inner, link.outer);
        let (mut fxi, mut fyi) = (out.fx[i], out.fy[i]);
        let (mut fxj, mut fyj) = (out.fx[j], out.fy[j]);
        let mut broken = [false; LANES];
        for l in 0..LANES {
            let dx = s.x[j][l] - s.x[i][l];
            let dy = s.y[j][l] - s.y[i][l];
            let r = (dx * dx + dy * dy).sqrt();
            broken[l] = (r - link.rest).abs() > link.rest;
            let (ux, uy) = unit_or_x(dx, dy, r);
            let f = k * (r - link.rest);
            fxi[l] += f * ux;
            fyi[l] += f * uy;
            fxj[l] -= f * ux;
            fyj[l] -= f * uy;
        }
        (out.fx[i], out.fy[i], out.fx[j], out.fy[j]) = (fxi, fyi, fxj, fyj);
        breaks.record(&broken, i);
    }
}

/// The unit vector (dx, dy) / r of a pair at distance `r`, or +x when r = 0: coincident bots
/// are pushed apart along x rather than divided by 0. Shared by the link and steric springs so
/// both treat a coincident pair alike; `#[inline(always)]` and select-only, so the lane loops
/// that call it stay call-free and vectorise as before (the same operations in the same order).
#[inline(always)]
fn unit_or_x(dx: f64, dy: f64, r: f64) -> (f64, f64) {
    let pos = r > 0.0;
    let inv = if pos { 1.0 / r } else { 0.0 };
    if pos {
        (dx * inv, dy * inv)
    } else {
        (1.0, 0.0)
    }
}

/// One-sided overlap springs between every pair closer than d (same chain and between chains).
#[inline(always)]
pub(crate) fn sterics(plan: &Plan, s: &State, near: &[[usize; 2]], out: &mut Forces) {
    let (k, d) = (plan.steric_rate, plan.d);
    for &[i, j] in near {
        if !any_closer(&s.x[j], &s.y[j], &s.x[i], &s.y[i], d * d) {
            continue; // no lane in contact: nothing to add
        }
        let (mut fxi, mut fyi) = (out.fx[i], out.fy[i]);
        let (mut fxj, mut fyj) = (out.fx[j], out.fy[j]);
        for l in 0..LANES {
            let dx = s.x[j][l] - s.x[i][l];
            let dy = s.y[j][l] - s.y[i][l];
            let r2 = dx * dx + dy * dy;
            let r = r2.sqrt();
            let touch = r2 < d * d;
            let (ux, uy) = unit_or_x(dx, dy, r);
            let f = k * (d - r);
            // Selects, not additions of zero, so a pair that does not touch leaves the sums
            // bit for bit unchanged.
            fxi[l] = if touch { fxi[l] - f * ux } else { fxi[l] };
            fyi[l] = if touch { fyi[l] - f * uy } else { fyi[l] };
            fxj[l] = if touch { fxj[l] + f * ux } else { fxj[l] };
            fyj[l] = if touch { fyj[l] + f * uy } else { fyj[l] };
        }
        (out.fx[i], out.fy[i], out.fx[j], out.fy[j]) = (fxi, fyi, fxj, fyj);
    }
}

/// Gradient of a bar angle with respect to its outer bot, `(-dy, dx) / r^2` (the inner bot's
/// gradient is the negative).
#[inline(always)]
fn bar_gradient(s: &State, inner: usize, outer: usize, l: usize) -> (f64, f64) {
    let dx = s.x[outer][l] - s.x[inner][l];
    let dy = s.y[outer][l] - s.y[inner][l];
    let r2 = (dx * dx + dy * dy).max(1e-300);
    (-dy / r2, dx / r2)
}

/// Notch barrier: when the two crest windows of a joint stop overlapping by the excess
/// `g = |wrap_half_closed(c_b - c_a)| - (theta_a + theta_b)/2 + onset` (crest axes, modulo pi), every bot of the
/// two links is pushed along `-kappa f(g) grad g`. The gradients of a bar angle sum to zero over
/// its two bots, so the barrier exerts no net force (momentum-conserving, as a bending force
/// must be). Uses the bar angles left by the previous step's crest kernel (same positions) or, in a later sub-step, recomputed before it
/// (`crest::bar_angles`).
#[inline(always)]
pub(crate) fn notch(plan: &Plan, s: &State, psi: &[Lane], out: &mut Forces) {
    let kappa = plan.notch_rate;
    let onset = plan.notch_onset;
    let literal = plan.notch_form == NotchForm::Literal;
    let links = &plan.topo.links;
    for joint in &plan.topo.joints {
        let la = links[joint.a];
        let lb = links[joint.b];
        let half = 0.5 * (la.width + lb.width);
        let (pa, pb) = (psi[joint.a], psi[joint.b]);
        let (mut delta, mut g) = ([0.0; LANES], [0.0; LANES]);
        let mut any = false;
        for l in 0..LANES {
            delta[l] = wrap_half_closed(pb[l] + lb.offset - pa[l] - la.offset);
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
            let (gbx, gby) = bar_gradient(s, lb.inner, lb.outer, l);
            let (gax, gay) = bar_gradient(s, la.inner, la.outer, l);
            out.fx[lb.outer][l] -= m * gbx;
            out.fy[lb.outer][l] -= m * gby;
            out.fx[lb.inner][l] += m * gbx;
            out.fy[lb.inner][l] += m * gby;
            out.fx[la.outer][l] += m * gax;
            out.fy[la.outer][l] += m * gay;
            out.fx[la.inner][l] -= m * gax;
            out.fy[la.inner][l] -= m * gay;
        }
    }
}

/// Contact springs between bots and objects; accumulates the reaction on each object as a
/// velocity and an angular velocity (overdamped rigid body).
#[inline(always)]
pub(crate) fn object_forces(plan: &Plan, s: &State, out: &mut Forces) {
    let k = plan.contact_rate;
    let rad = plan.radius;
    for (oi, o) in plan.objects.iter().enumerate() {
        let reach = o.bound + rad;
        let (mut ofx, mut ofy, mut otq) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        let mut rot = [(0.0, 0.0); LANES];
        for l in 0..LANES {
            rot[l] = sin_cos(s.oa[oi][l]);
        }
        for bot in 0..plan.topo.bots {
            for l in 0..LANES {
                let rx = s.x[bot][l] - s.ox[oi][l];
                let ry = s.y[bot][l] - s.oy[oi][l];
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
                out.fx[bot][l] += f * wx;
                out.fy[bot][l] += f * wy;
                let m = o.spec.mobility;
                ofx[l] -= m * f * wx;
                ofy[l] -= m * f * wy;
                // Torque of the reaction about the centroid, lever to the contact point.
                let qx = cs * q[0] - sn * q[1];
                let qy = sn * q[0] + cs * q[1];
                otq[l] += o.rot_gain * (qx * (-f * wy) - qy * (-f * wx));
            }
        }
        (out.ofx[oi], out.ofy[oi], out.otq[oi]) = (ofx, ofy, otq);
    }
}

/// The worked example of `docs/contributing.md` ("Adding an effect kernel"): compiled and tested
/// here so the page cannot drift from the engine's real types. Not part of the model.
#[cfg(test)]
mod contributing_example {
    use super::*;

    /// Tilt: every bot drifts with velocity `g` (cm/s) down the slope.
    #[inline(always)]
    pub(crate) fn tilt(g: [f64; 2], s: &State, out: &mut Forces) {
        for i in 0..s.x.len() {
            for l in 0..LANES {
                out.fx[i][l] += g[0];
                out.fy[i][l] += g[1];
            }
        }
    }

    #[test]
    fn a_force_kernel_adds_forces_and_leaves_the_state_alone() {
        let s = State::new(3, 0, LANES);
        let mut f = Forces::new(3, 0);
        tilt([0.5, -1.0], &s, &mut f);
        tilt([0.5, -1.0], &s, &mut f);
        assert!(f.fx.iter().flatten().all(|&v| v == 1.0));
        assert!(f.fy.iter().flatten().all(|&v| v == -2.0));
        assert!(s.x.iter().chain(&s.y).flatten().all(|&v| v == 0.0));
    }

    #[test]
    fn the_page_shows_this_code() {
        let page = include_str!("../../../docs/contributing.md");
        let here = include_str!("forces.rs");
        let block = page
            .split("```rust,ignore\n")
            .nth(1)
            .and_then(|b| b.split("```").next())
            .unwrap_or_default();
        assert!(
            block.contains("fn tilt("),
            "docs/contributing.md lost its kernel example"
        );
        let lines: Vec<&str> = here.lines().map(str::trim).collect();
        for l in block.lines().map(str::trim).filter(|l| !l.is_empty()) {
            assert!(
                lines.contains(&l),
                "docs/contributing.md shows `{l}`, not in forces.rs"
            );
        }
    }
}
