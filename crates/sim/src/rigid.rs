//! Rigid links: every link length projected back to L after the update (a kernel that moves
//! the state), and the test for a jammed replica that needs a settle round.

use crate::plan::Plan;
use crate::rng::LANES;
use crate::state::{Breaks, Lane, State};
use crate::walls::WallHits;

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
pub(crate) fn rigid_links(
    plan: &Plan,
    b: &mut State,
    hits: &WallHits,
    solve: &mut Vec<Lane>,
    breaks: &mut Breaks,
) {
    if hits.count.is_empty() {
        rigid_links_with::<false>(plan, b, hits, solve, breaks);
    } else {
        rigid_links_with::<true>(plan, b, hits, solve, breaks);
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
fn rigid_links_with<const WALLS: bool>(
    plan: &Plan,
    b: &mut State,
    hits: &WallHits,
    solve: &mut Vec<Lane>,
    breaks: &mut Breaks,
) {
    let mut s = std::mem::take(solve);
    // The mobility of every bot: free, or sliding along the one wall it touches.
    let free: [Lane; 3] = [[0.0; LANES]; 3];
    let wof = |k: usize| -> [Lane; 3] {
        if !WALLS {
            return free;
        }
        let (h, nx, ny) = (hits.count[k], hits.nx[k], hits.ny[k]);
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
                    breaks.record(&broken, plan.topo.links[range.start + j].inner);
                }
            }
            // Forward elimination: cp = modified super-diagonal, dp = modified right-hand side.
            let (mut prev_c, mut prev_d) = ([0.0; LANES], [0.0; LANES]);
            let mut w_lo = wof(base);
            for j in 0..m {
                let w_hi = wof(base + j + 1);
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
                let w = wof(base + k);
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
    *solve = s;
}

/// Per lane, whether some link is off its rest length by more than the fraction `tol`
/// (stretched or compressed): the test for a settle round (`step::Engine::settle`).
pub(crate) fn jammed(plan: &Plan, b: &State, tol: f64) -> [bool; LANES] {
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

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::batch::Batch;
    use crate::scene::Scene;
    use crate::testing::{chain3, set, sum_pos};

    #[test]
    fn rigid_links_restore_lengths_and_keep_the_centre_of_mass() {
        let mut s = Scene::empty("rigid");
        let mut ch = chain3(0.0, 0.0);
        ch.n = 7;
        s.linkbots.push(ch);
        let plan = Plan::compile(&s);
        let mut e = Batch::new(&plan, 1, &[0]).unwrap().engine;
        let b = &mut e.state;
        // Stretch and compress the links by up to 5 %, then solve once.
        let dx = [0.0, 0.03, -0.02, 0.05, 0.0, -0.04, 0.02];
        for (k, d) in dx.iter().enumerate() {
            set(b, k, [1.6 * k as f64 + d, 0.3 * (k % 2) as f64]);
        }
        let before = sum_pos(b, 0..7);
        rigid_links(&plan, b, &e.wall_hits, &mut e.solve, &mut e.breaks);
        let after = sum_pos(b, 0..7);
        let mut worst: f64 = 0.0;
        for k in 0..6 {
            let r = (b.x[k + 1][0] - b.x[k][0]).hypot(b.y[k + 1][0] - b.y[k][0]);
            worst = worst.max((r - 1.6).abs() / 1.6);
        }
        // One Newton step leaves an error of second order in the 2-5 % it started from.
        assert!(worst < 3e-3, "worst {worst}");
        rigid_links(&plan, b, &e.wall_hits, &mut e.solve, &mut e.breaks);
        let mut worst2: f64 = 0.0;
        for k in 0..6 {
            let r = (b.x[k + 1][0] - b.x[k][0]).hypot(b.y[k + 1][0] - b.y[k][0]);
            worst2 = worst2.max((r - 1.6).abs() / 1.6);
        }
        assert!(worst2 < 1e-5, "worst after two steps {worst2}");
        // Internal forces: the centre of mass does not move.
        assert!((before[0] - after[0]).abs() < 1e-12 && (before[1] - after[1]).abs() < 1e-12);
    }
}
