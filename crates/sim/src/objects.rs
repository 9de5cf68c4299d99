//! Objects as solid bodies: kept out of each other and out of walls by their true shape
//! (kernels that move the state: object poses).

use crate::plan::Plan;
use crate::rng::LANES;
use crate::state::State;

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
pub(crate) fn object_objects(plan: &Plan, b: &mut State) {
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
pub(crate) fn object_walls(plan: &Plan, b: &mut State) {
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
    use crate::batch::Batch;
    use crate::scene::{ObjectSpec, Scene};
    use crate::testing::chain3;

    #[test]
    fn overlapping_objects_are_separated_by_their_mobilities() {
        let mut s = Scene::empty("objects");
        s.linkbots.push(chain3(0.0, -8.0));
        for (x, m) in [(0.0, 0.5), (1.5, 0.25)] {
            s.objects.push(ObjectSpec::disc(x, 5.0, 1.0, m));
        }
        let plan = Plan::compile(&s);
        assert!(plan.runs(crate::Kernel::ObjectObjects));
        let mut e = Batch::new(&plan, 1, &[0]).unwrap().engine;
        let b = &mut e.state;
        object_objects(&plan, b);
        let (a, c) = (b.ox[0][0], b.ox[1][0]);
        assert!(((c - a) - 2.0).abs() < 1e-12, "{a} {c}");
        // Displacements in the ratio of the mobilities, opposite: -0.5 x 2/3 x 0.5 ... exactly
        // 0.5 : 0.25 of the 0.5 cm overlap.
        assert!(
            (a + 0.5 * 0.5 / 0.75).abs() < 1e-12 && (c - 1.5 - 0.5 * 0.25 / 0.75).abs() < 1e-12
        );
    }
}
