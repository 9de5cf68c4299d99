//! Motion kernels: the position and heading update, and the objects' motion. They move the
//! state (`&mut State`) by what the force kernels wrote ([`Forces`], read-only here), this
//! step's noise and the last projections' velocity ([`ContactVelocity`]).

use crate::forces::Forces;
use crate::math::{atan2, sin_cos};
use crate::noise::Noise;
use crate::plan::{HeadingRule, Plan};
use crate::rng::LANES;
use crate::state::{Lane, State};

/// Velocity of the last (sub)step's contact and rigid-link projections (cm/s), which the
/// heading alignment of the next one adds to the forces; empty unless the plan has them
/// (`Plan::projections_turn`).
#[derive(Debug, Clone, Default)]
pub(crate) struct ContactVelocity {
    pub cx: Vec<Lane>,
    pub cy: Vec<Lane>,
}

/// Position and heading update over `frac` of a step: propulsion, forces, `frac` of the step's
/// noise (sub-steps share it evenly), and the heading rule.
#[inline(always)]
pub(crate) fn update(
    plan: &Plan,
    s: &mut State,
    frc: &Forces,
    cv: &ContactVelocity,
    nz: &Noise,
    frac: f64,
) {
    let dt = plan.dt * frac;
    let v0 = plan.v0;
    let trans = plan.trans_amp > 0.0;
    let rot = plan.rot_amp > 0.0;
    let per = 2 * usize::from(trans) + usize::from(rot);
    let ta = if trans { plan.trans_amp * frac } else { 0.0 };
    let ra = if rot { plan.rot_amp * frac } else { 0.0 };
    let forces = plan.has_forces();
    let zero = [0.0; LANES];
    let noise = |i: usize| {
        let at = nz.at + i * per;
        let (nx, ny) = if trans {
            (nz.normals[at], nz.normals[at + 1])
        } else {
            (zero, zero)
        };
        let nr = if rot { nz.normals[at + per - 1] } else { zero };
        (nx, ny, nr)
    };
    match plan.heading {
        HeadingRule::Align { inv_length } => {
            let turn = inv_length * dt;
            let projections = !cv.cx.is_empty();
            for i in 0..s.x.len() {
                let (nx, ny, nr) = noise(i);
                let (fx, fy) = (frc.fx[i], frc.fy[i]);
                let (mut x, mut y, mut phi) = (s.x[i], s.y[i], s.phi[i]);
                if projections {
                    // The heading also turns toward the displacement the rigid links and contact
                    // projections gave last step (their forces, in the rigid limit).
                    let (cx, cy) = (cv.cx[i], cv.cy[i]);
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
                (s.x[i], s.y[i], s.phi[i]) = (x, y, phi);
            }
        }
        HeadingRule::FollowVelocity => {
            let vn = ta / dt;
            for i in 0..s.x.len() {
                let (nx, ny, _) = noise(i);
                let (fx, fy) = (frc.fx[i], frc.fy[i]);
                let (mut x, mut y, mut phi) = (s.x[i], s.y[i], s.phi[i]);
                for l in 0..LANES {
                    let (s, c) = sin_cos(phi[l]);
                    let vx = v0 * c + fx[l] + vn * nx[l];
                    let vy = v0 * s + fy[l] + vn * ny[l];
                    x[l] += vx * dt;
                    y[l] += vy * dt;
                    let moving = (vx != 0.0) | (vy != 0.0);
                    phi[l] = if moving { atan2(vy, vx) } else { phi[l] };
                }
                (s.x[i], s.y[i], s.phi[i]) = (x, y, phi);
            }
        }
    }
}

/// Moves objects by their accumulated velocities over `frac` of a step (walls keep them out
/// later, with the bots: `objects::object_walls`).
#[inline(always)]
pub(crate) fn move_objects(plan: &Plan, s: &mut State, frc: &Forces, frac: f64) {
    let dt = plan.dt * frac;
    for o in 0..s.ox.len() {
        for l in 0..LANES {
            s.ox[o][l] += frc.ofx[o][l] * dt;
            s.oy[o][l] += frc.ofy[o][l] * dt;
            s.oa[o][l] += frc.otq[o][l] * dt;
        }
    }
}
