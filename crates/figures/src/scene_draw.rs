//! How a scene is drawn: walls as polylines, objects as outlines at a pose, walls clipped to a
//! picture's box. Shared by the paper figures and `linkbots inspect`.

use linkbots_report::arc_polyline;
use linkbots_sim::scene::{ObjectShape, Scene, Wall};

/// Walls as polylines (degrees for the arc helper: the scene holds radians).
pub fn wall_polylines(scene: &Scene) -> Vec<Vec<(f64, f64)>> {
    scene
        .walls
        .iter()
        .map(|w| match w {
            Wall::Segment { a, b } => vec![(a[0], a[1]), (b[0], b[1])],
            Wall::Arc {
                center,
                radius,
                start,
                sweep,
            } => arc_polyline(
                (center[0], center[1]),
                *radius,
                start.to_degrees(),
                sweep.to_degrees(),
                180,
            ),
        })
        .collect()
}

/// Outline of an object's body shape moved to `pose` (x, y in cm, angle in rad); `None` for a
/// non-finite pose.
pub fn object_outline(shape: &ObjectShape, pose: [f64; 3]) -> Option<Vec<(f64, f64)>> {
    let [x, y, a] = pose;
    if !(x.is_finite() && y.is_finite() && a.is_finite()) {
        return None;
    }
    Some(match shape {
        ObjectShape::Disc { radius } => arc_polyline((x, y), *radius, 0.0, 360.0, 72),
        ObjectShape::Polygon { vertices } => {
            let (s, c) = a.sin_cos();
            vertices
                .iter()
                .map(|v| (x + c * v[0] - s * v[1], y + s * v[0] + c * v[1]))
                .collect()
        }
    })
}

/// Clips every wall polyline to a box, so a 200 cm wall does not shrink a 20 cm picture to a
/// line (Liang-Barsky on each segment).
pub fn clip_walls(walls: Vec<Vec<(f64, f64)>>, bx: (f64, f64, f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let (x0, x1, y0, y1) = bx;
    let mut out = Vec::new();
    for w in walls {
        let mut cur: Vec<(f64, f64)> = Vec::new();
        for s in w.windows(2) {
            let (p, q) = (s[0], s[1]);
            let (dx, dy) = (q.0 - p.0, q.1 - p.1);
            let (mut t0, mut t1) = (0.0f64, 1.0f64);
            let mut ok = true;
            for (pk, qk) in [
                (-dx, p.0 - x0),
                (dx, x1 - p.0),
                (-dy, p.1 - y0),
                (dy, y1 - p.1),
            ] {
                if pk == 0.0 {
                    if qk < 0.0 {
                        ok = false;
                    }
                } else {
                    let t = qk / pk;
                    if pk < 0.0 {
                        t0 = t0.max(t);
                    } else {
                        t1 = t1.min(t);
                    }
                }
            }
            if ok && t0 <= t1 {
                let a = (p.0 + t0 * dx, p.1 + t0 * dy);
                let b = (p.0 + t1 * dx, p.1 + t1 * dy);
                if cur.last() != Some(&a) && !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
                if cur.is_empty() {
                    cur.push(a);
                }
                cur.push(b);
            } else if !cur.is_empty() {
                out.push(std::mem::take(&mut cur));
            }
        }
        if cur.len() >= 2 {
            out.push(cur);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walls_are_clipped_to_the_box() {
        let w = clip_walls(
            vec![vec![(-100.0, 0.0), (100.0, 0.0)]],
            (-5.0, 5.0, -1.0, 1.0),
        );
        assert_eq!(w, vec![vec![(-5.0, 0.0), (5.0, 0.0)]]);
        let none = clip_walls(
            vec![vec![(-100.0, 3.0), (100.0, 3.0)]],
            (-5.0, 5.0, -1.0, 1.0),
        );
        assert!(none.is_empty());
    }
}
