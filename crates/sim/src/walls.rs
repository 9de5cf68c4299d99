//! Wall projection: bots pushed out of walls after the update (a kernel that moves the state).

use crate::math::{atan2, round};
use crate::plan::Plan;
use crate::rng::LANES;
use crate::scene::Wall;
use crate::state::{Lane, State, any_closer};
use std::f64::consts::PI;

/// Per bot, the walls it touched in the last recording wall projection (the one before each
/// rigid-link solve, which reads them): last contact normal and number of distinct contact
/// directions. Empty unless the plan has rigid links and walls.
#[derive(Debug, Clone, Default)]
pub(crate) struct WallHits {
    pub nx: Vec<Lane>,
    pub ny: Vec<Lane>,
    pub count: Vec<Lane>,
}

/// Bot positions before the last update: where a bot that no position satisfies every wall for
/// stays. Kept only for scenes with several walls.
#[derive(Debug, Clone, Default)]
pub(crate) struct Previous {
    pub x: Vec<Lane>,
    pub y: Vec<Lane>,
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
            if sweep >= 2.0 * PI {
                // A full circle (an arena, a round obstacle): every direction is inside the
                // arc, so the end points, the angle and the libm sine and cosine of the
                // general case below are not needed (it gives the same bits: `inside` is
                // always true there).
                for l in 0..LANES {
                    let (dx, dy) = (x[l] - center[0], y[l] - center[1]);
                    let r = (dx * dx + dy * dy).sqrt();
                    let on = r > 0.0;
                    let (ux, uy) = if on { (dx / r, dy / r) } else { (1.0, 0.0) };
                    qx[l] = center[0] + radius * ux;
                    qy[l] = center[1] + radius * uy;
                }
                return (qx, qy);
            }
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

/// Whether every lane's point is certainly farther than `reach` from wall `w`. For an arc this
/// compares squared distances from its centre with the band `radius +- reach` (the arc and its
/// end points lie on that circle, so a point outside the band is farther than `reach` from all
/// of it), widened by a margin of 1e-9 of the band's size, seven orders of magnitude above the
/// rounding of the full computation. It is a whole-vector test in front of the arc's nearest
/// point (a square root, a division and an arctangent per lane): most bots are far from an
/// arena's wall most of the time. It answers "far" only where the full computation finds no
/// lane within `reach`, so it changes no result. A segment's nearest point costs a few products
/// and is not tested.
#[inline(always)]
fn certainly_far(w: &Wall, reach: f64, x: &Lane, y: &Lane) -> bool {
    let Wall::Arc { center, radius, .. } = *w else {
        return false;
    };
    let slack = 1e-9 * (radius + reach);
    let outer = radius + reach + slack;
    let inner = radius - reach - slack;
    let outer2 = outer * outer;
    // No lane is "inside the band's hole" when the band reaches the centre.
    let inner2 = if inner > 0.0 { inner * inner } else { -1.0 };
    let mut far = true;
    for l in 0..LANES {
        let (dx, dy) = (x[l] - center[0], y[l] - center[1]);
        let d2 = dx * dx + dy * dy;
        far &= (d2 > outer2) | (d2 < inner2);
    }
    far
}

/// Which walls a bot touched in a wall projection, per lane: the last contact normal and the
/// number of distinct contact directions (0 free, 1 on one wall, 2 or more: a corner, or stuck).
/// The rigid-link solve that follows lets a bot on one wall slide along it only (a bot in a
/// corner moves freely), so the wall projection after the solve has little left to undo.
struct WallContacts<'a> {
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
    let touch = if rec.is_some() { r * (1.0 + TOUCH) } else { r };
    if certainly_far(w, touch, x, y) {
        return false;
    }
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
    // Most bots are far from most walls: skip the square root and division unless some lane
    // is in contact (a whole-vector test, so it cannot change any lane's result).
    if !any_closer(x, y, &qx, &qy, touch * touch) {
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
    if certainly_far(w, r, x, y) {
        return [false; LANES];
    }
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
/// walls the bot touched ([`WallHits`]; a stuck bot counts as pinned).
#[inline(always)]
pub(crate) fn walls(
    plan: &Plan,
    s: &mut State,
    prev: &Previous,
    hits: &mut WallHits,
    record: bool,
) {
    let r = plan.radius;
    let record = record && !hits.count.is_empty();
    if record {
        hits.count.fill([0.0; LANES]);
    }
    if plan.walls.len() == 1 {
        let w = &plan.walls[0];
        for i in 0..s.x.len() {
            let mut rec = record.then(|| WallContacts {
                nx: &mut hits.nx[i],
                ny: &mut hits.ny[i],
                hits: &mut hits.count[i],
            });
            push_out(w, r, &mut s.x[i], &mut s.y[i], rec.as_mut());
        }
        return;
    }
    for i in 0..s.x.len() {
        let (mut x, mut y) = (s.x[i], s.y[i]);
        let mut converged = false;
        // Wall evaluations in a row that moved no lane: once every wall has said "no move" at
        // the current positions, every later evaluation would repeat one of those at the same
        // positions and say it again, so the sweeps have converged. Without `record` that ends
        // the loop early with the same result; a recording projection runs its sweeps out,
        // because repeated evaluations of touching walls update the contact counts.
        let mut still = 0;
        'sweeps: for _ in 0..WALL_SWEEPS {
            let mut moved = false;
            for w in &plan.walls {
                let mut rec = record.then(|| WallContacts {
                    nx: &mut hits.nx[i],
                    ny: &mut hits.ny[i],
                    hits: &mut hits.count[i],
                });
                let m = push_out(w, r, &mut x, &mut y, rec.as_mut());
                moved |= m;
                still = if m { 0 } else { still + 1 };
                if !record && still == plan.walls.len() {
                    converged = true;
                    break 'sweeps;
                }
            }
            if !moved {
                converged = true;
                break;
            }
        }
        if converged {
            // The last sweep found every lane at least r from every wall at these very
            // positions, so the stuck test below (inside by more than rounding) is false for
            // every lane: skipping it changes nothing.
            (s.x[i], s.y[i]) = (x, y);
            continue;
        }
        let mut stuck = [false; LANES];
        for w in &plan.walls {
            let inside = inside_wall(w, r, &x, &y);
            for l in 0..LANES {
                stuck[l] |= inside[l];
            }
        }
        for l in 0..LANES {
            x[l] = if stuck[l] { prev.x[i][l] } else { x[l] };
            y[l] = if stuck[l] { prev.y[i][l] } else { y[l] };
        }
        if record {
            for l in 0..LANES {
                hits.count[i][l] = if stuck[l] { 2.0 } else { hits.count[i][l] };
            }
        }
        (s.x[i], s.y[i]) = (x, y);
    }
}
