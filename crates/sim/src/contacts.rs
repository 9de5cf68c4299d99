//! Solid bodies: the projections that run after the position update and keep the whole body of
//! every link-bot solid (docs/model.md, "Solid bodies").
//!
//! A link-bot's body is the union of its bots (discs of diameter d) and its links (bars of width
//! w between the bot centres, capsules of radius w/2). The bots already keep d/2 from walls
//! (`walls::walls`), from objects (contact springs) and from each other (sterics); what the
//! bot discs cannot stop is something thin passing between two linked bots, across the bar: a
//! wall's end point, an object's sharp corner, or (when sterics give way) a bot of another
//! chain. The kernels here keep those out of the bars (`rigid.rs` keeps every link at its
//! length L, `objects.rs` keeps objects out of each other and of walls).
//!
//! Every contact is a position projection with the correction shared by inverse mobility: a bot
//! has 1, the bar's point at parameter t along it has (1-t)^2 + t^2 (its two bots moved by the
//! lever rule, 1-t and t), an object `mobility + rot_gain (q x n)^2` (translation and rotation
//! about its centroid), a wall 0. The two sides move by equal and opposite amounts along the
//! contact normal, weighted by those mobilities: the discrete form of equal and opposite
//! contact forces and torques in an overdamped system.
//!
//! These kernels move the state (`&mut State`). Like the other kernels, loops run over bots,
//! links or points outside and lanes inside, with a whole-vector test that skips the expensive
//! part when no lane is in contact.

use crate::plan::{Kernel, Plan};
use crate::rng::LANES;
use crate::state::{Lane, State, any_closer};

/// One bar against one point per lane: where the point is closer than `reach` to the interior
/// of the bar, the bar parameter t, the unit direction that moves the bar away from the point,
/// and the depth (0 where there is no contact). `None` when no lane is in contact.
///
/// Only the interior of the bar (0 <= t <= 1) is tested: near its ends the bots' discs, which
/// are wider than the bar, already keep the point away.
#[inline(always)]
fn bar_point(
    b: &State,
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
fn move_bar(b: &mut State, i: usize, j: usize, t: &Lane, nx: &Lane, ny: &Lane, lam: &Lane) {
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
pub(crate) fn link_walls(plan: &Plan, b: &mut State) {
    let reach = plan.bar_radius;
    for p in &plan.wall_points {
        let (px, py) = ([p[0]; LANES], [p[1]; LANES]);
        for (links, centre, radius) in &plan.chain_reach {
            // Most wall ends are far from most chains: one test per chain and lane.
            let far = radius + reach;
            if any_closer(&b.x[*centre], &b.y[*centre], &px, &py, far * far) {
                link_walls_of_chain(plan, b, &px, &py, reach, links.clone());
            }
        }
    }
}

#[inline(always)]
fn link_walls_of_chain(
    plan: &Plan,
    b: &mut State,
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
pub(crate) fn link_contacts(plan: &Plan, b: &mut State, near: &[[usize; 2]]) {
    let reach = plan.radius + plan.bar_radius;
    let same = plan.runs(Kernel::LinkCrossing);
    let inter = plan.runs(Kernel::InterChainLinks);
    let d2 = plan.d * plan.d;
    for &[p, q] in near {
        let in_chain = plan.topo.chain_of[p] == plan.topo.chain_of[q];
        if (in_chain && !same) || (!in_chain && !inter) {
            continue;
        }
        if !any_closer(&b.x[q], &b.y[q], &b.x[p], &b.y[p], d2) {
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
pub(crate) fn link_objects(plan: &Plan, b: &mut State) {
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
            if !any_closer(&b.x[i], &b.y[i], &b.ox[oi], &b.oy[oi], far * far) {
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

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::batch::Batch;
    use crate::scene::{ObjectSpec, Scene, Wall};
    use crate::testing::{chain3, set, sum_pos};

    #[test]
    fn a_wall_end_between_two_bots_pushes_the_bar_off_it() {
        let mut s = Scene::empty("end");
        s.linkbots.push(chain3(0.0, -5.0));
        s.walls.push(Wall::Segment {
            a: [0.8, 0.0],
            b: [0.8, 10.0],
        });
        let plan = Plan::compile(&s);
        let mut e = Batch::new(&plan, 1, &[0]).unwrap().engine;
        let b = &mut e.state;
        // Bar of link 1 (bots 1, 2) from (0, 0.05) to (1.6, 0.05): the wall's end (0.8, 0) sits
        // 0.05 cm from its middle, inside the bar's half-width of 0.125.
        set(b, 0, [-1.2, -1.0]);
        set(b, 1, [0.0, 0.05]);
        set(b, 2, [1.6, 0.05]);
        let before = sum_pos(b, 1..3);
        link_walls(&plan, b);
        let after = sum_pos(b, 1..3);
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
        s.objects.push(ObjectSpec::disc(0.0, 5.0, 0.5, 0.5));
        let plan = Plan::compile(&s);
        let mut e = Batch::new(&plan, 1, &[0]).unwrap().engine;
        let b = &mut e.state;
        // Disc centred 0.5 cm above the middle of bar (1, 2): it overlaps the capsule by 0.125.
        set(b, 0, [-1.0, -1.2]);
        set(b, 1, [-0.8, 0.0]);
        set(b, 2, [0.8, 0.0]);
        b.ox[0] = [0.0; LANES];
        b.oy[0] = [0.5; LANES];
        let bots = sum_pos(b, 0..3);
        let (ox, oy) = (b.ox[0][0], b.oy[0][0]);
        link_objects(&plan, b);
        let moved = sum_pos(b, 0..3);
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
        assert!(plan.runs(Kernel::InterChainLinks));
        let mut e = Batch::new(&plan, 1, &[0]).unwrap().engine;
        let b = &mut e.state;
        // Bot 3 (chain 1) 0.5 cm above the middle of chain 0's bar (1, 2): it overlaps the bar's
        // capsule (reach d/2 + w/2 = 0.875) and the bots of the bar (sterics give way).
        set(b, 0, [-1.0, -1.2]);
        set(b, 1, [-0.8, 0.0]);
        set(b, 2, [0.8, 0.0]);
        set(b, 3, [0.0, 0.5]);
        set(b, 4, [0.0, 2.1]);
        set(b, 5, [0.0, 3.7]);
        e.neighbours.rebuild(&plan, b);
        let before = sum_pos(b, 0..6);
        link_contacts(&plan, b, &e.neighbours.near);
        let after = sum_pos(b, 0..6);
        let gap = b.y[3][0] - b.y[1][0];
        assert!((gap - 0.875).abs() < 1e-9, "gap {gap}");
        assert!((before[0] - after[0]).abs() < 1e-12 && (before[1] - after[1]).abs() < 1e-12);
    }
}
