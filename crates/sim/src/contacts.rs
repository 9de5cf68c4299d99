//! Solid bodies: the projections that run after the position update and keep the whole body of
//! every link-bot solid (docs/model.md, "Solid bodies").
//!
//! A link-bot's body is the union of its bots (discs of diameter d) and its links (bars of width
//! w between the bot centres, capsules of radius w/2). The bots already keep d/2 from walls
//! (`kernels::walls`), from objects (contact springs) and from each other (sterics); what the
//! bot discs cannot stop is something thin passing between two linked bots, across the bar: a
//! wall's end point, an object's sharp corner, or (when sterics give way) a bot of another
//! chain. These kernels keep those out of the bars, and keep every link at its length L.
//!
//! Every contact is a position projection with the correction shared by inverse mobility: a bot
//! has 1, the bar's point at parameter t along it has (1-t)^2 + t^2 (its two bots moved by the
//! lever rule, 1-t and t), an object `mobility + rot_gain (q x n)^2` (translation and rotation
//! about its centroid), a wall 0. The two sides move by equal and opposite amounts along the
//! contact normal, weighted by those mobilities: the discrete form of equal and opposite
//! contact forces and torques in an overdamped system.
//!
//! Like the other kernels, loops run over bots, links or points outside and lanes inside, with
//! a whole-vector test that skips the expensive part when no lane is in contact.

use crate::batch::{Batch, Lane};
use crate::plan::Plan;
use crate::rng::LANES;

/// Largest move of one bot in one rigid-link solve, as a fraction of L.
const MAX_MOVE: f64 = 0.1;

/// A link's row in the solve is dropped when its diagonal is below this fraction of |e|^2.
const DROP_ROW: f64 = 0.05;

/// Rigid links: one Newton step on every chain's length constraints (the step runs
/// `link_iterations` of them, each after a wall projection), an exact solve of the linearised
/// problem (SHAKE for an overdamped chain of equal mobilities, solved directly instead of by
/// sweeps, which converge too slowly for long chains under load: a Gauss-Seidel sweep over a
/// chain of m links removes only about 1 - cos^2(pi / (m + 1)) of the error).
///
/// With e_j = r_{j+1} - r_j the bar of link j and g_j = L^2 - |e_j|^2 its error, the smallest
/// displacement (equal weights) that zeroes the linearised errors moves bot k by
/// `e_{k-1} lam_{k-1} - e_k lam_k`, where the multipliers solve the tridiagonal system
/// `4 |e_j|^2 lam_j - 2 (e_j . e_{j-1}) lam_{j-1} - 2 (e_j . e_{j+1}) lam_{j+1} = g_j`
/// (the Laplacian of a path, weighted by the bars: symmetric positive definite for any chain
/// that is not folded onto itself), solved by the Thomas algorithm per lane. The error left
/// after one step is second order in the error before it. A link stretched past 2 L is reported
/// as broken, as the spring kernel does.
///
/// Bots that the wall projection just before put against exactly one wall take part with a
/// mobility W_k that lets them slide along it only (W = I - n n^T): the rigid chain slides on a
/// frictionless wall instead of being pushed back into it (bots in a corner take part freely). Then every product above becomes `e . W e'`, the displacement `W_k (...)`, and the system
/// stays tridiagonal and symmetric.
#[inline(always)]
pub fn rigid_links(plan: &Plan, b: &mut Batch) {
    if b.wall_hits.is_empty() {
        rigid_links_with::<false>(plan, b);
    } else {
        rigid_links_with::<true>(plan, b);
    }
}

/// W_k v for one lane: `w = [single, nx, ny]` (single 1 for a bot on one wall with normal n,
/// which then slides along it; 0 for a free bot).
#[inline(always)]
fn wmul(w: &[Lane; 3], l: usize, vx: f64, vy: f64) -> (f64, f64) {
    let on = w[0][l] * (vx * w[1][l] + vy * w[2][l]);
    (vx - on * w[1][l], vy - on * w[2][l])
}

#[inline(always)]
fn rigid_links_with<const WALLS: bool>(plan: &Plan, b: &mut Batch) {
    let mut s = std::mem::take(&mut b.solve);
    // The mobility of every bot: free, or sliding along the one wall it touches.
    let free: [Lane; 3] = [[0.0; LANES]; 3];
    let wof = |b: &Batch, k: usize| -> [Lane; 3] {
        if !WALLS {
            return free;
        }
        let (h, nx, ny) = (b.wall_hits[k], b.wall_nx[k], b.wall_ny[k]);
        let mut w = [[0.0; LANES]; 3];
        for l in 0..LANES {
            // Only a bot on exactly one wall is held to its tangent; a bot in a corner or stuck
            // takes part freely (holding it fixed left some chains with no way to satisfy
            // their links, and the solve then kicked bots by centimetres); the wall projection
            // after the solve keeps it out of the walls.
            w[0][l] = if h[l] == 1.0 { 1.0 } else { 0.0 };
        }
        w[1] = nx;
        w[2] = ny;
        w
    };
    for (range, _, _) in &plan.chain_reach {
        let m = range.len();
        if m == 0 {
            continue;
        }
        let base = plan.topo.chain_start[plan.topo.chain_of[plan.topo.links[range.start].inner]];
        let l2 = plan.topo.links[range.start].rest.powi(2);
        let tiny = 1e-6 * l2;
        let max2 = MAX_MOVE * MAX_MOVE * l2;
        {
            s.resize(4 * m, [0.0; LANES]);
            let (ex, rest) = s.split_at_mut(m);
            let (ey, rest) = rest.split_at_mut(m);
            let (cp, dp) = rest.split_at_mut(m);
            for j in 0..m {
                let (x0, x1, y0, y1) = (
                    b.x[base + j],
                    b.x[base + j + 1],
                    b.y[base + j],
                    b.y[base + j + 1],
                );
                let (mut dx, mut dy) = ([0.0; LANES], [0.0; LANES]);
                for l in 0..LANES {
                    dx[l] = x1[l] - x0[l];
                    dy[l] = y1[l] - y0[l];
                }
                (ex[j], ey[j]) = (dx, dy);
            }
            {
                for j in 0..m {
                    let (dx, dy) = (ex[j], ey[j]);
                    let mut broken = [false; LANES];
                    for l in 0..LANES {
                        broken[l] = dx[l] * dx[l] + dy[l] * dy[l] > 4.0 * l2;
                    }
                    if broken.iter().any(|&x| x) {
                        b.any_broken = true;
                        for l in 0..LANES {
                            if broken[l] && b.broken[l].is_none() {
                                b.broken[l] = Some(plan.topo.links[range.start + j].inner);
                            }
                        }
                    }
                }
            }
            // Forward elimination: cp = modified super-diagonal, dp = modified right-hand side.
            let (mut prev_c, mut prev_d) = ([0.0; LANES], [0.0; LANES]);
            let mut w_lo = wof(b, base);
            for j in 0..m {
                let w_hi = wof(b, base + j + 1);
                let (ejx, ejy) = (ex[j], ey[j]);
                let (epx, epy) = if j > 0 {
                    (ex[j - 1], ey[j - 1])
                } else {
                    ([0.0; LANES], [0.0; LANES])
                };
                let (enx, eny) = if j + 1 < m {
                    (ex[j + 1], ey[j + 1])
                } else {
                    ([0.0; LANES], [0.0; LANES])
                };
                let (mut c, mut d) = ([0.0; LANES], [0.0; LANES]);
                for l in 0..LANES {
                    let e2 = ejx[l] * ejx[l] + ejy[l] * ejy[l];
                    let (wlx, wly) = wmul(&w_lo, l, ejx[l], ejy[l]);
                    let (whx, why) = wmul(&w_hi, l, ejx[l], ejy[l]);
                    let diag = 2.0 * (ejx[l] * (wlx + whx) + ejy[l] * (wly + why));
                    // A link whose bots the walls leave (almost) no way to change its length
                    // (both sliding across the bar) is left as it is this step: its
                    // multiplier would be unbounded. Free bots give diag = 4 |e|^2, bots
                    // sliding along walls 4 |e|^2 cos^2 of the bar's angle to the wall; below
                    // |e|^2 / 20 (both bots sliding, bar within 6.4 degrees of the normal) the
                    // row is dropped (lam = 0). A link in a corridor between two walls, at 72
                    // degrees to them, is corrected (a bound of |e|^2 / 2 dropped it, and the
                    // jammed chain stayed 6 % off); MAX_MOVE bounds the larger moves this
                    // allows.
                    let ok = diag > DROP_ROW * e2;
                    // Zero neighbours at the chain's ends make these terms vanish.
                    let sub = if ok {
                        -2.0 * (wlx * epx[l] + wly * epy[l])
                    } else {
                        0.0
                    };
                    let sup = if ok {
                        -2.0 * (whx * enx[l] + why * eny[l])
                    } else {
                        0.0
                    };
                    let rhs = if ok { l2 - e2 } else { 0.0 };
                    let inv = 1.0 / (diag - sub * prev_c[l]).max(tiny);
                    c[l] = sup * inv;
                    d[l] = (rhs - sub * prev_d[l]) * inv;
                }
                (cp[j], dp[j]) = (c, d);
                (prev_c, prev_d) = (c, d);
                w_lo = w_hi;
            }
            // Back substitution, in place: dp becomes the multipliers.
            for j in (0..m.saturating_sub(1)).rev() {
                let (c, next) = (cp[j], dp[j + 1]);
                let mut d = dp[j];
                for l in 0..LANES {
                    d[l] -= c[l] * next[l];
                }
                dp[j] = d;
            }
            // Bot k moves by W_k (e_{k-1} lam_{k-1} - e_k lam_k).
            let zero = [0.0; LANES];
            for k in 0..=m {
                let w = wof(b, base + k);
                let (pex, pey, plam) = if k > 0 {
                    (ex[k - 1], ey[k - 1], dp[k - 1])
                } else {
                    (zero, zero, zero)
                };
                let (nex, ney, nlam) = if k < m {
                    (ex[k], ey[k], dp[k])
                } else {
                    (zero, zero, zero)
                };
                let (mut x, mut y) = (b.x[base + k], b.y[base + k]);
                for l in 0..LANES {
                    let vx = pex[l] * plam[l] - nex[l] * nlam[l];
                    let vy = pey[l] * plam[l] - ney[l] * nlam[l];
                    let (dx, dy) = if WALLS { wmul(&w, l, vx, vy) } else { (vx, vy) };
                    // A guard, not a model: no bot moves by more than MAX_MOVE L in one solve
                    // (a nearly singular system, e.g. links pressed across a wall's tangent,
                    // would otherwise throw it); lengths left off are corrected next step.
                    let m2 = dx * dx + dy * dy;
                    let s = if m2 > max2 { (max2 / m2).sqrt() } else { 1.0 };
                    x[l] += s * dx;
                    y[l] += s * dy;
                }
                (b.x[base + k], b.y[base + k]) = (x, y);
            }
        }
    }
    b.solve = s;
}

/// Per lane, whether some link is off its rest length by more than the fraction `tol`
/// (stretched or compressed): the test for a settle round (`Batch::settle`).
pub fn jammed(plan: &Plan, b: &Batch, tol: f64) -> [bool; LANES] {
    let mut out = [false; LANES];
    for lk in &plan.topo.links {
        let (lo, hi) = (
            (1.0 - tol) * (1.0 - tol) * lk.rest * lk.rest,
            (1.0 + tol) * (1.0 + tol) * lk.rest * lk.rest,
        );
        let (xi, yi, xo, yo) = (b.x[lk.inner], b.y[lk.inner], b.x[lk.outer], b.y[lk.outer]);
        for l in 0..LANES {
            let (dx, dy) = (xo[l] - xi[l], yo[l] - yi[l]);
            let e2 = dx * dx + dy * dy;
            out[l] |= (e2 < lo) | (e2 > hi);
        }
    }
    out
}

/// One bar against one point per lane: where the point is closer than `reach` to the interior
/// of the bar, the bar parameter t, the unit direction that moves the bar away from the point,
/// and the depth (0 where there is no contact). `None` when no lane is in contact.
///
/// Only the interior of the bar (0 <= t <= 1) is tested: near its ends the bots' discs, which
/// are wider than the bar, already keep the point away.
#[inline(always)]
fn bar_point(
    b: &Batch,
    i: usize,
    j: usize,
    px: &Lane,
    py: &Lane,
    reach: f64,
) -> Option<(Lane, Lane, Lane, Lane)> {
    let mut any = false;
    for l in 0..LANES {
        let (ex, ey) = (b.x[j][l] - b.x[i][l], b.y[j][l] - b.y[i][l]);
        let (wx, wy) = (px[l] - b.x[i][l], py[l] - b.y[i][l]);
        let e2 = ex * ex + ey * ey;
        let along = wx * ex + wy * ey;
        let cross = ex * wy - ey * wx;
        any |= (cross * cross < reach * reach * e2) & (along >= 0.0) & (along <= e2);
    }
    if !any {
        return None;
    }
    let (mut t, mut nx, mut ny, mut depth) =
        ([0.0; LANES], [0.0; LANES], [0.0; LANES], [0.0; LANES]);
    for l in 0..LANES {
        let (ex, ey) = (b.x[j][l] - b.x[i][l], b.y[j][l] - b.y[i][l]);
        let (wx, wy) = (px[l] - b.x[i][l], py[l] - b.y[i][l]);
        let e2 = (ex * ex + ey * ey).max(1e-300);
        let along = wx * ex + wy * ey;
        let cross = ex * wy - ey * wx;
        let inside = (cross * cross < reach * reach * e2) & (along >= 0.0) & (along <= e2);
        let len = e2.sqrt();
        // The point is left of the bar when cross >= 0: the bar then moves to its right.
        let s = if cross >= 0.0 { -1.0 } else { 1.0 };
        t[l] = along / e2;
        nx[l] = s * -ey / len;
        ny[l] = s * ex / len;
        depth[l] = if inside {
            reach - cross.abs() / len
        } else {
            0.0
        };
    }
    Some((t, nx, ny, depth))
}

/// Moves bar (i, j) by `lam` along (nx, ny) at parameter t, by the lever rule.
#[inline(always)]
fn move_bar(b: &mut Batch, i: usize, j: usize, t: &Lane, nx: &Lane, ny: &Lane, lam: &Lane) {
    for l in 0..LANES {
        let (wi, wj) = ((1.0 - t[l]) * lam[l], t[l] * lam[l]);
        b.x[i][l] += wi * nx[l];
        b.y[i][l] += wi * ny[l];
        b.x[j][l] += wj * nx[l];
        b.y[j][l] += wj * ny[l];
    }
}

/// Inverse mobility of a bar's point at parameter t (its two bots, each of mobility 1, moved by
/// the lever rule).
#[inline(always)]
fn bar_weight(t: f64) -> f64 {
    (1.0 - t) * (1.0 - t) + t * t
}

/// Bars kept off wall end points (gap edges, free wall ends): the bar moves, the wall does not.
#[inline(always)]
pub fn link_walls(plan: &Plan, b: &mut Batch) {
    let reach = plan.bar_radius;
    for p in &plan.wall_points {
        let (px, py) = ([p[0]; LANES], [p[1]; LANES]);
        for (links, centre, radius) in &plan.chain_reach {
            // Most wall ends are far from most chains: one test per chain and lane.
            let far = radius + reach;
            let mut near = false;
            for l in 0..LANES {
                let (dx, dy) = (b.x[*centre][l] - p[0], b.y[*centre][l] - p[1]);
                near |= dx * dx + dy * dy < far * far;
            }
            if near {
                link_walls_of_chain(plan, b, &px, &py, reach, links.clone());
            }
        }
    }
}

#[inline(always)]
fn link_walls_of_chain(
    plan: &Plan,
    b: &mut Batch,
    px: &Lane,
    py: &Lane,
    reach: f64,
    links: std::ops::Range<usize>,
) {
    {
        for link in &plan.topo.links[links] {
            let (i, j) = (link.inner, link.outer);
            let Some((t, nx, ny, depth)) = bar_point(b, i, j, px, py, reach) else {
                continue;
            };
            let mut lam = [0.0; LANES];
            for l in 0..LANES {
                lam[l] = depth[l] / bar_weight(t[l]);
            }
            move_bar(b, i, j, &t, &nx, &ny, &lam);
        }
    }
}

/// A bot and a bar it is not part of: the bot's disc and the bar's capsule may not overlap.
///
/// Two bars can cross only if two of their bots come closer than L / sqrt(2) (the four ends of
/// two crossing bars of length L span a quadrilateral with diagonals L, whose shortest side is
/// at most L / sqrt 2), and a bot can reach a bar's capsule only within
/// sqrt((L/2)^2 + (d/2 + w/2)^2) of one of its bots, which is less than d. So only pairs on the
/// steric neighbour list that overlap in some lane are tested, against the links of each other:
/// this costs a scene almost nothing while sterics hold, and stops a crossing where they give way.
#[inline(always)]
pub fn link_contacts(plan: &Plan, b: &mut Batch) {
    let reach = plan.radius + plan.bar_radius;
    let same = plan.runs(crate::Kernel::LinkCrossing);
    let inter = plan.runs(crate::Kernel::InterChainLinks);
    let d2 = plan.d * plan.d;
    for idx in 0..b.near.len() {
        let [p, q] = b.near[idx];
        let in_chain = plan.topo.chain_of[p] == plan.topo.chain_of[q];
        if (in_chain && !same) || (!in_chain && !inter) {
            continue;
        }
        let mut close = false;
        for l in 0..LANES {
            let dx = b.x[q][l] - b.x[p][l];
            let dy = b.y[q][l] - b.y[p][l];
            close |= dx * dx + dy * dy < d2;
        }
        if !close {
            continue;
        }
        for (bot, other) in [(p, q), (q, p)] {
            for &k in &plan.links_of[other] {
                let link = plan.topo.links[k];
                let (i, j) = (link.inner, link.outer);
                if i == bot || j == bot {
                    continue;
                }
                let (px, py) = (b.x[bot], b.y[bot]);
                let Some((t, nx, ny, depth)) = bar_point(b, i, j, &px, &py, reach) else {
                    continue;
                };
                let mut lam = [0.0; LANES];
                for l in 0..LANES {
                    lam[l] = depth[l] / (1.0 + bar_weight(t[l]));
                }
                move_bar(b, i, j, &t, &nx, &ny, &lam);
                for l in 0..LANES {
                    b.x[bot][l] -= lam[l] * nx[l];
                    b.y[bot][l] -= lam[l] * ny[l];
                }
            }
        }
    }
}

/// Bars kept out of objects: a disc's edge (the point is its centre, the reach its radius plus
/// the bar's) and a polygon's sharp corners. The object takes the opposite share, translation
/// and rotation about its centroid.
#[inline(always)]
pub fn link_objects(plan: &Plan, b: &mut Batch) {
    for (oi, o) in plan.objects.iter().enumerate() {
        let mobility = o.spec.mobility;
        let mut rot = [(0.0, 0.0); LANES];
        for l in 0..LANES {
            rot[l] = crate::math::sin_cos(b.oa[oi][l]);
        }
        let (points, reach): (Vec<[f64; 2]>, f64) = match &o.spec.shape {
            crate::scene::ObjectShape::Disc { radius } => {
                (vec![[0.0, 0.0]], radius + plan.bar_radius)
            }
            crate::scene::ObjectShape::Polygon { .. } => (o.corners.clone(), plan.bar_radius),
        };
        // Within this of the centroid some point of a bar can touch the object (its inner bot
        // may be a link length further off than the contact point).
        let far = o.bound + 1.1 * plan.topo.links.first().map_or(0.0, |k| k.rest) + plan.bar_radius;
        for link in &plan.topo.links {
            let (i, j) = (link.inner, link.outer);
            let mut near = false;
            for l in 0..LANES {
                let dx = b.x[i][l] - b.ox[oi][l];
                let dy = b.y[i][l] - b.oy[oi][l];
                near |= dx * dx + dy * dy < far * far;
            }
            if !near {
                continue;
            }
            for q in &points {
                let (mut px, mut py, mut qx, mut qy) =
                    ([0.0; LANES], [0.0; LANES], [0.0; LANES], [0.0; LANES]);
                for l in 0..LANES {
                    let (sn, cs) = rot[l];
                    qx[l] = cs * q[0] - sn * q[1];
                    qy[l] = sn * q[0] + cs * q[1];
                    px[l] = b.ox[oi][l] + qx[l];
                    py[l] = b.oy[oi][l] + qy[l];
                }
                let Some((t, nx, ny, depth)) = bar_point(b, i, j, &px, &py, reach) else {
                    continue;
                };
                let mut lam = [0.0; LANES];
                for l in 0..LANES {
                    // The object is pushed along -n at its contact point: for a disc that is the
                    // point of its edge facing the bar, for a corner the corner itself.
                    let (cx, cy) = if reach > plan.bar_radius {
                        (
                            qx[l] + nx[l] * (reach - plan.bar_radius),
                            qy[l] + ny[l] * (reach - plan.bar_radius),
                        )
                    } else {
                        (qx[l], qy[l])
                    };
                    let arm = cx * ny[l] - cy * nx[l];
                    let w_obj = mobility + o.rot_gain * arm * arm;
                    lam[l] = depth[l] / (bar_weight(t[l]) + w_obj);
                    b.ox[oi][l] -= mobility * lam[l] * nx[l];
                    b.oy[oi][l] -= mobility * lam[l] * ny[l];
                    b.oa[oi][l] -= o.rot_gain * arm * lam[l];
                }
                move_bar(b, i, j, &t, &nx, &ny, &lam);
            }
        }
    }
}

/// The world-frame test points of an object and their reach: a disc's centre (reach: its
/// radius), or a polygon's vertices (reach 0).
fn object_points(shape: &crate::scene::ObjectShape, pose: [f64; 3]) -> (Vec<[f64; 2]>, f64) {
    let (sn, cs) = crate::math::sin_cos(pose[2]);
    let world = |v: &[f64; 2]| {
        [
            pose[0] + cs * v[0] - sn * v[1],
            pose[1] + sn * v[0] + cs * v[1],
        ]
    };
    match shape {
        crate::scene::ObjectShape::Disc { radius } => (vec![[pose[0], pose[1]]], *radius),
        crate::scene::ObjectShape::Polygon { vertices } => {
            (vertices.iter().map(world).collect(), 0.0)
        }
    }
}

/// Signed distance of world point `p` to object `shape` at `pose`, the outward unit normal at
/// the nearest surface point and that point (world frame).
fn object_distance(
    shape: &crate::scene::ObjectShape,
    pose: [f64; 3],
    p: [f64; 2],
) -> (f64, [f64; 2], [f64; 2]) {
    let (sn, cs) = crate::math::sin_cos(pose[2]);
    let rel = [p[0] - pose[0], p[1] - pose[1]];
    let body = [cs * rel[0] + sn * rel[1], -sn * rel[0] + cs * rel[1]];
    let (sd, q) = crate::geometry::signed_distance(body, shape);
    let (mut nx, mut ny) = (body[0] - q[0], body[1] - q[1]);
    if sd < 0.0 {
        (nx, ny) = (-nx, -ny);
    }
    let len = len2(nx, ny);
    let (nx, ny) = if len > 1e-12 {
        (nx / len, ny / len)
    } else {
        let ql = len2(q[0], q[1]).max(1e-300);
        (q[0] / ql, q[1] / ql)
    };
    let n = [cs * nx - sn * ny, sn * nx + cs * ny];
    let qw = [
        pose[0] + cs * q[0] - sn * q[1],
        pose[1] + sn * q[0] + cs * q[1],
    ];
    (sd, n, qw)
}

/// The deepest overlap of object `a` into object `b` (points of `a` against `b`'s shape):
/// depth, the unit direction that moves `a` out of `b`, and the contact point.
fn deepest(
    a: &crate::plan::PlannedObject,
    pa: [f64; 3],
    b: &crate::plan::PlannedObject,
    pb: [f64; 3],
) -> Option<(f64, [f64; 2], [f64; 2])> {
    let (pts, reach) = object_points(&a.spec.shape, pa);
    let mut best: Option<(f64, [f64; 2], [f64; 2])> = None;
    for p in pts {
        let (sd, n, q) = object_distance(&b.spec.shape, pb, p);
        let depth = reach - sd;
        if depth > 0.0 && best.is_none_or(|(d, _, _)| depth > d) {
            best = Some((depth, n, q));
        }
    }
    best
}

/// Objects kept out of each other: the deepest point of either inside the other is projected
/// out, the correction shared by the two objects' inverse mobilities (translation and rotation).
pub fn object_objects(plan: &Plan, b: &mut Batch) {
    let objs = &plan.objects;
    for ia in 0..objs.len() {
        for ib in ia + 1..objs.len() {
            let reach = objs[ia].bound + objs[ib].bound;
            for l in 0..LANES {
                let pa = [b.ox[ia][l], b.oy[ia][l], b.oa[ia][l]];
                let pb = [b.ox[ib][l], b.oy[ib][l], b.oa[ib][l]];
                if len2(pa[0] - pb[0], pa[1] - pb[1]) >= reach {
                    continue;
                }
                // a's points in b move a along n; b's points in a move b along n, i.e. a along -n.
                let ab = deepest(&objs[ia], pa, &objs[ib], pb);
                let ba =
                    deepest(&objs[ib], pb, &objs[ia], pa).map(|(d, n, q)| (d, [-n[0], -n[1]], q));
                let hit = match (ab, ba) {
                    (Some(x), Some(y)) => Some(if x.0 >= y.0 { x } else { y }),
                    (x, y) => x.or(y),
                };
                let Some((depth, n, q)) = hit else { continue };
                let arm = |o: [f64; 3]| (q[0] - o[0]) * n[1] - (q[1] - o[1]) * n[0];
                let (arm_a, arm_b) = (arm(pa), arm(pb));
                let (oa, ob) = (&objs[ia], &objs[ib]);
                let w = oa.spec.mobility
                    + oa.rot_gain * arm_a * arm_a
                    + ob.spec.mobility
                    + ob.rot_gain * arm_b * arm_b;
                if w <= 0.0 {
                    continue;
                }
                let lam = depth / w;
                b.ox[ia][l] += oa.spec.mobility * lam * n[0];
                b.oy[ia][l] += oa.spec.mobility * lam * n[1];
                b.oa[ia][l] += oa.rot_gain * arm_a * lam;
                b.ox[ib][l] -= ob.spec.mobility * lam * n[0];
                b.oy[ib][l] -= ob.spec.mobility * lam * n[1];
                b.oa[ib][l] -= ob.rot_gain * arm_b * lam;
            }
        }
    }
}

/// Which side of a wall a point is on: the sign of the cross product for a segment, inside or
/// outside the circle for an arc.
fn wall_side(w: &crate::scene::Wall, p: [f64; 2]) -> bool {
    match *w {
        crate::scene::Wall::Segment { a, b } => {
            (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) >= 0.0
        }
        crate::scene::Wall::Arc { center, radius, .. } => {
            len2(p[0] - center[0], p[1] - center[1]) >= radius
        }
    }
}

/// Objects kept out of walls by their true shape. A disc keeps its radius from every wall
/// (exact); a polygon's vertices stay on its centroid's side of each wall (where the wall is
/// under them), and the wall's end points stay outside the polygon.
pub fn object_walls(plan: &Plan, b: &mut Batch) {
    use crate::geometry::nearest_on_wall;
    for (oi, o) in plan.objects.iter().enumerate() {
        for l in 0..LANES {
            for _ in 0..4 {
                let pose = [b.ox[oi][l], b.oy[oi][l], b.oa[oi][l]];
                let c = [pose[0], pose[1]];
                let mut best: Option<(f64, [f64; 2])> = None; // depth, move direction
                let mut consider = |depth: f64, dir: [f64; 2]| {
                    if depth > 0.0 && best.is_none_or(|(d, _)| depth > d) {
                        best = Some((depth, dir));
                    }
                };
                for w in &plan.walls {
                    let qc = nearest_on_wall(c, w);
                    if len2(qc[0] - c[0], qc[1] - c[1]) >= o.bound {
                        continue;
                    }
                    match &o.spec.shape {
                        crate::scene::ObjectShape::Disc { radius } => {
                            let d = len2(c[0] - qc[0], c[1] - qc[1]);
                            if d > 1e-12 {
                                consider(radius - d, [(c[0] - qc[0]) / d, (c[1] - qc[1]) / d]);
                            }
                        }
                        crate::scene::ObjectShape::Polygon { .. } => {
                            let side = wall_side(w, c);
                            let (verts, _) = object_points(&o.spec.shape, pose);
                            for v in verts {
                                let q = nearest_on_wall(v, w);
                                let (dx, dy) = (q[0] - v[0], q[1] - v[1]);
                                let d = len2(dx, dy);
                                // A vertex across the wall, with the wall under it (its nearest
                                // point is not an end, past which the other side is open): move it
                                // back to the wall.
                                let at_end = crate::plan::wall_ends(w)
                                    .iter()
                                    .any(|e| len2(e[0] - q[0], e[1] - q[1]) < 1e-12);
                                if wall_side(w, v) != side && d > 0.0 && !at_end {
                                    consider(d, [dx / d, dy / d]);
                                }
                            }
                        }
                    }
                }
                if matches!(o.spec.shape, crate::scene::ObjectShape::Polygon { .. }) {
                    for e in &plan.wall_points {
                        let (sd, n, _) = object_distance(&o.spec.shape, pose, *e);
                        consider(-sd, [-n[0], -n[1]]);
                    }
                }
                let Some((depth, dir)) = best else { break };
                b.ox[oi][l] += depth * dir[0];
                b.oy[oi][l] += depth * dir[1];
            }
        }
    }
}

/// Length of (x, y) by an exactly rounded square root (libm's `hypot` may differ by machine).
#[inline(always)]
fn len2(x: f64, y: f64) -> f64 {
    (x * x + y * y).sqrt()
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::scene::{LinkbotSpec, ObjectShape, ObjectSpec, Scene, Wall};

    fn chain3(x: f64, y: f64) -> LinkbotSpec {
        LinkbotSpec {
            n: 3,
            x,
            y,
            ..LinkbotSpec::default_chain()
        }
    }

    fn set(b: &mut Batch, bot: usize, p: [f64; 2]) {
        b.x[bot] = [p[0]; LANES];
        b.y[bot] = [p[1]; LANES];
    }

    fn sum_pos(b: &Batch, bots: std::ops::Range<usize>) -> [f64; 2] {
        bots.fold([0.0, 0.0], |a, k| [a[0] + b.x[k][0], a[1] + b.y[k][0]])
    }

    #[test]
    fn rigid_links_restore_lengths_and_keep_the_centre_of_mass() {
        let mut s = Scene::empty("rigid");
        let mut ch = chain3(0.0, 0.0);
        ch.n = 7;
        s.linkbots.push(ch);
        let plan = Plan::compile(&s);
        let mut b = Batch::new(&plan, 1, &[0]).unwrap();
        // Stretch and compress the links by up to 5 %, then solve once.
        let dx = [0.0, 0.03, -0.02, 0.05, 0.0, -0.04, 0.02];
        for (k, d) in dx.iter().enumerate() {
            set(&mut b, k, [1.6 * k as f64 + d, 0.3 * (k % 2) as f64]);
        }
        let before = sum_pos(&b, 0..7);
        rigid_links(&plan, &mut b);
        let after = sum_pos(&b, 0..7);
        let mut worst: f64 = 0.0;
        for k in 0..6 {
            let r = (b.x[k + 1][0] - b.x[k][0]).hypot(b.y[k + 1][0] - b.y[k][0]);
            worst = worst.max((r - 1.6).abs() / 1.6);
        }
        // One Newton step leaves an error of second order in the 2-5 % it started from.
        assert!(worst < 3e-3, "worst {worst}");
        rigid_links(&plan, &mut b);
        let mut worst2: f64 = 0.0;
        for k in 0..6 {
            let r = (b.x[k + 1][0] - b.x[k][0]).hypot(b.y[k + 1][0] - b.y[k][0]);
            worst2 = worst2.max((r - 1.6).abs() / 1.6);
        }
        assert!(worst2 < 1e-5, "worst after two steps {worst2}");
        // Internal forces: the centre of mass does not move.
        assert!((before[0] - after[0]).abs() < 1e-12 && (before[1] - after[1]).abs() < 1e-12);
    }

    #[test]
    fn a_wall_end_between_two_bots_pushes_the_bar_off_it() {
        let mut s = Scene::empty("end");
        s.linkbots.push(chain3(0.0, -5.0));
        s.walls.push(Wall::Segment {
            a: [0.8, 0.0],
            b: [0.8, 10.0],
        });
        let plan = Plan::compile(&s);
        let mut b = Batch::new(&plan, 1, &[0]).unwrap();
        // Bar of link 1 (bots 1, 2) from (0, 0.05) to (1.6, 0.05): the wall's end (0.8, 0) sits
        // 0.05 cm from its middle, inside the bar's half-width of 0.125.
        set(&mut b, 0, [-1.2, -1.0]);
        set(&mut b, 1, [0.0, 0.05]);
        set(&mut b, 2, [1.6, 0.05]);
        let before = sum_pos(&b, 1..3);
        link_walls(&plan, &mut b);
        let after = sum_pos(&b, 1..3);
        let (p, q) = ([b.x[1][0], b.y[1][0]], [b.x[2][0], b.y[2][0]]);
        let n = crate::geometry::nearest_on_segment([0.8, 0.0], p, q);
        let gap = (n[0] - 0.8).hypot(n[1]);
        assert!((gap - plan.bar_radius).abs() < 1e-12, "gap {gap}");
        // Both bots moved up by the same amount (the end point is at the middle: t = 1/2,
        // lam = depth / (1/4 + 1/4), each bot lam / 2 = depth).
        assert!((after[1] - before[1] - 2.0 * 0.075).abs() < 1e-12);
        assert!((b.y[1][0] - b.y[2][0]).abs() < 1e-12);
    }

    #[test]
    fn bar_and_object_contact_is_equal_and_opposite() {
        let mut s = Scene::empty("disc");
        s.linkbots.push(chain3(0.0, -6.0));
        s.objects.push(ObjectSpec {
            kind: "disc".into(),
            shape: ObjectShape::Disc { radius: 0.5 },
            x: 0.0,
            y: 5.0,
            angle: 0.0,
            mobility: 0.5,
            rot_mobility: 1.0,
            jitter: Default::default(),
        });
        let plan = Plan::compile(&s);
        let mut b = Batch::new(&plan, 1, &[0]).unwrap();
        // Disc centred 0.5 cm above the middle of bar (1, 2): it overlaps the capsule by 0.125.
        set(&mut b, 0, [-1.0, -1.2]);
        set(&mut b, 1, [-0.8, 0.0]);
        set(&mut b, 2, [0.8, 0.0]);
        b.ox[0] = [0.0; LANES];
        b.oy[0] = [0.5; LANES];
        let bots = sum_pos(&b, 0..3);
        let (ox, oy) = (b.ox[0][0], b.oy[0][0]);
        link_objects(&plan, &mut b);
        let moved = sum_pos(&b, 0..3);
        let (dbx, dby) = (moved[0] - bots[0], moved[1] - bots[1]);
        let (dox, doy) = (b.ox[0][0] - ox, b.oy[0][0] - oy);
        // Impulses: lam n on the bar, -lam n on the object (which moves by mobility x impulse).
        assert!(dby < 0.0 && doy > 0.0);
        assert!((dbx + dox / 0.5).abs() < 1e-12 && (dby + doy / 0.5).abs() < 1e-12);
        // The overlap is gone.
        let gap = b.oy[0][0] - b.y[1][0];
        assert!((gap - (0.5 + plan.bar_radius)).abs() < 1e-12, "gap {gap}");
        // Head-on through the centre: no torque.
        assert!(b.oa[0][0].abs() < 1e-15);
    }

    #[test]
    fn a_bot_on_another_chains_bar_is_pushed_off_and_momentum_is_kept() {
        let mut s = Scene::empty("chains");
        s.linkbots.push(chain3(0.0, -6.0));
        s.linkbots.push(chain3(10.0, -6.0));
        let plan = Plan::compile(&s);
        assert!(plan.runs(crate::Kernel::InterChainLinks));
        let mut b = Batch::new(&plan, 1, &[0]).unwrap();
        // Bot 3 (chain 1) 0.5 cm above the middle of chain 0's bar (1, 2): it overlaps the bar's
        // capsule (reach d/2 + w/2 = 0.875) and the bots of the bar (sterics give way).
        set(&mut b, 0, [-1.0, -1.2]);
        set(&mut b, 1, [-0.8, 0.0]);
        set(&mut b, 2, [0.8, 0.0]);
        set(&mut b, 3, [0.0, 0.5]);
        set(&mut b, 4, [0.0, 2.1]);
        set(&mut b, 5, [0.0, 3.7]);
        crate::kernels::rebuild_neighbours(&plan, &mut b);
        let before = sum_pos(&b, 0..6);
        link_contacts(&plan, &mut b);
        let after = sum_pos(&b, 0..6);
        let gap = b.y[3][0] - b.y[1][0];
        assert!((gap - 0.875).abs() < 1e-9, "gap {gap}");
        assert!((before[0] - after[0]).abs() < 1e-12 && (before[1] - after[1]).abs() < 1e-12);
    }

    #[test]
    fn overlapping_objects_are_separated_by_their_mobilities() {
        let mut s = Scene::empty("objects");
        s.linkbots.push(chain3(0.0, -8.0));
        for (x, m) in [(0.0, 0.5), (1.5, 0.25)] {
            s.objects.push(ObjectSpec {
                kind: "disc".into(),
                shape: ObjectShape::Disc { radius: 1.0 },
                x,
                y: 5.0,
                angle: 0.0,
                mobility: m,
                rot_mobility: 1.0,
                jitter: Default::default(),
            });
        }
        let plan = Plan::compile(&s);
        assert!(plan.runs(crate::Kernel::ObjectObjects));
        let mut b = Batch::new(&plan, 1, &[0]).unwrap();
        object_objects(&plan, &mut b);
        let (a, c) = (b.ox[0][0], b.ox[1][0]);
        assert!(((c - a) - 2.0).abs() < 1e-12, "{a} {c}");
        // Displacements in the ratio of the mobilities, opposite: -0.5 x 2/3 x 0.5 ... exactly
        // 0.5 : 0.25 of the 0.5 cm overlap.
        assert!(
            (a + 0.5 * 0.5 / 0.75).abs() < 1e-12 && (c - 1.5 - 0.5 * 0.25 / 0.75).abs() < 1e-12
        );
    }
}
