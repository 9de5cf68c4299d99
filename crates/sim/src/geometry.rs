//! Nearest points on walls and signed distances to object shapes.
//!
//! Kept free of state so the wall and object kernels, the scene checks and the tests share one
//! implementation.

use crate::scene::{ObjectShape, Wall};
use std::f64::consts::PI;

/// Nearest point to `p` on the segment `a`-`b`.
#[inline]
pub fn nearest_on_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let len2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    [a[0] + t * ab[0], a[1] + t * ab[1]]
}

/// Nearest point to `p` on an arc (centre, radius, start angle, counter-clockwise sweep).
#[inline]
pub fn nearest_on_arc(p: [f64; 2], c: [f64; 2], r: f64, start: f64, sweep: f64) -> [f64; 2] {
    let ang = (p[1] - c[1]).atan2(p[0] - c[0]);
    let rel = (ang - start).rem_euclid(2.0 * PI);
    let at = |a: f64| [c[0] + r * a.cos(), c[1] + r * a.sin()];
    if rel <= sweep {
        return at(ang);
    }
    // Outside the arc's angular range: one of its end points.
    let e0 = at(start);
    let e1 = at(start + sweep);
    if dist2(p, e0) <= dist2(p, e1) { e0 } else { e1 }
}

/// Nearest point to `p` on a wall primitive.
#[inline]
pub fn nearest_on_wall(p: [f64; 2], w: &Wall) -> [f64; 2] {
    match *w {
        Wall::Segment { a, b } => nearest_on_segment(p, a, b),
        Wall::Arc {
            center,
            radius,
            start,
            sweep,
        } => nearest_on_arc(p, center, radius, start, sweep),
    }
}

/// Squared distance.
#[inline]
pub fn dist2(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

/// Whether `p` lies inside a simple polygon (even-odd rule).
pub fn inside_polygon(p: [f64; 2], v: &[[f64; 2]]) -> bool {
    let mut inside = false;
    let mut j = v.len() - 1;
    for i in 0..v.len() {
        let (a, b) = (v[i], v[j]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Signed distance from `p` (body frame) to a shape's boundary (negative inside), and the nearest
/// boundary point.
pub fn signed_distance(p: [f64; 2], shape: &ObjectShape) -> (f64, [f64; 2]) {
    match shape {
        ObjectShape::Disc { radius } => {
            let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
            let q = if r > 0.0 {
                [p[0] * radius / r, p[1] * radius / r]
            } else {
                [*radius, 0.0]
            };
            (r - radius, q)
        }
        ObjectShape::Polygon { vertices } => {
            let mut best = f64::INFINITY;
            let mut q = vertices[0];
            for i in 0..vertices.len() {
                let a = vertices[i];
                let b = vertices[(i + 1) % vertices.len()];
                let c = nearest_on_segment(p, a, b);
                let d2 = dist2(p, c);
                if d2 < best {
                    best = d2;
                    q = c;
                }
            }
            let d = best.sqrt();
            (if inside_polygon(p, vertices) { -d } else { d }, q)
        }
    }
}

/// Signed distance (cm, negative inside) from world point `p` to the boundary of an object of
/// `shape` at `pose` (x, y, angle in rad): [`signed_distance`] in the object's body frame.
pub fn distance_to_object(p: [f64; 2], pose: [f64; 3], shape: &ObjectShape) -> f64 {
    let (sn, cs) = pose[2].sin_cos();
    let rel = [p[0] - pose[0], p[1] - pose[1]];
    let body = [cs * rel[0] + sn * rel[1], -sn * rel[0] + cs * rel[1]];
    signed_distance(body, shape).0
}

/// Surface-to-surface gap (cm, <= 0 in contact) between an object of `shape` at `pose` and the
/// nearest of discs of `radius` centred at `centres`: the transport classifier's contact signal,
/// recorded by the ensemble runner and drawn by `linkbots inspect`.
pub fn object_gap(
    centres: impl IntoIterator<Item = [f64; 2]>,
    pose: [f64; 3],
    shape: &ObjectShape,
    radius: f64,
) -> f64 {
    centres
        .into_iter()
        .map(|q| distance_to_object(q, pose, shape) - radius)
        .fold(f64::INFINITY, f64::min)
}

/// Radius of the smallest origin-centred disc containing the shape.
pub fn bounding_radius(shape: &ObjectShape) -> f64 {
    match shape {
        ObjectShape::Disc { radius } => *radius,
        ObjectShape::Polygon { vertices } => vertices
            .iter()
            .map(|v| (v[0] * v[0] + v[1] * v[1]).sqrt())
            .fold(0.0, f64::max),
    }
}

/// Radius of gyration of a uniform lamina of the shape about its centroid.
pub fn radius_of_gyration(shape: &ObjectShape) -> f64 {
    match shape {
        ObjectShape::Disc { radius } => radius / 2f64.sqrt(),
        ObjectShape::Polygon { vertices } => {
            // Second moment of area about the origin (the centroid) over the area.
            let (mut area, mut j) = (0.0, 0.0);
            for i in 0..vertices.len() {
                let a = vertices[i];
                let b = vertices[(i + 1) % vertices.len()];
                let cr = a[0] * b[1] - b[0] * a[1];
                area += cr / 2.0;
                j += cr
                    * (a[0] * a[0]
                        + a[0] * b[0]
                        + b[0] * b[0]
                        + a[1] * a[1]
                        + a[1] * b[1]
                        + b[1] * b[1])
                    / 12.0;
            }
            (j / area).abs().sqrt()
        }
    }
}

/// Translates polygon vertices so their area centroid is the origin.
pub fn centre_polygon(v: &mut [[f64; 2]]) {
    let (mut area, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for i in 0..v.len() {
        let a = v[i];
        let b = v[(i + 1) % v.len()];
        let cr = a[0] * b[1] - b[0] * a[1];
        area += cr / 2.0;
        cx += (a[0] + b[0]) * cr / 6.0;
        cy += (a[1] + b[1]) * cr / 6.0;
    }
    if area != 0.0 {
        for p in v.iter_mut() {
            p[0] -= cx / area;
            p[1] -= cy / area;
        }
    }
}

/// The body-frame shape of a named object with characteristic size `size` (cm): the diameter of a
/// disc, the major axis of an ellipse (minor = `aspect` x major), the side of a square or
/// equilateral triangle, the bounding square of an L or a cross (arm width size/3).
pub fn named_shape(kind: &str, size: f64, aspect: f64) -> Option<ObjectShape> {
    let s = size;
    let mut v: Vec<[f64; 2]> = match kind {
        "disc" => return Some(ObjectShape::Disc { radius: s / 2.0 }),
        "ellipse" => (0..64)
            .map(|k| {
                let t = 2.0 * PI * k as f64 / 64.0;
                [s / 2.0 * t.cos(), aspect * s / 2.0 * t.sin()]
            })
            .collect(),
        "square" => vec![[0.0, 0.0], [s, 0.0], [s, s], [0.0, s]],
        "triangle" => vec![[0.0, 0.0], [s, 0.0], [s / 2.0, s * 3f64.sqrt() / 2.0]],
        "L" => {
            let w = s / 3.0;
            vec![[0.0, 0.0], [s, 0.0], [s, w], [w, w], [w, s], [0.0, s]]
        }
        "cross" => {
            let (a, b) = (s / 3.0, 2.0 * s / 3.0);
            vec![
                [a, 0.0],
                [b, 0.0],
                [b, a],
                [s, a],
                [s, b],
                [b, b],
                [b, s],
                [a, s],
                [a, b],
                [0.0, b],
                [0.0, a],
                [a, a],
            ]
        }
        _ => return None,
    };
    centre_polygon(&mut v);
    Some(ObjectShape::Polygon { vertices: v })
}

/// The object names [`named_shape`] knows.
pub const OBJECT_KINDS: &[&str] = &["disc", "ellipse", "square", "triangle", "L", "cross"];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arc_nearest_points() {
        let q = nearest_on_arc([3.0, 0.0], [0.0, 0.0], 1.0, 0.0, 2.0 * PI);
        assert!((q[0] - 1.0).abs() < 1e-12 && q[1].abs() < 1e-12);
        // Quarter arc from 0 to pi/2: a point at angle pi is nearest the end at angle pi/2.
        let q = nearest_on_arc([-2.0, 0.1], [0.0, 0.0], 1.0, 0.0, PI / 2.0);
        assert!(q[0].abs() < 1e-12 && (q[1] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn polygon_signed_distance_and_moments() {
        let sq = named_shape("square", 2.0, 1.0).expect("square");
        let (d, _) = signed_distance([0.0, 0.0], &sq);
        assert!((d + 1.0).abs() < 1e-12);
        let (d, q) = signed_distance([3.0, 0.0], &sq);
        assert!((d - 2.0).abs() < 1e-12 && (q[0] - 1.0).abs() < 1e-12);
        // Square of side a: J/A = a^2/6.
        assert!((radius_of_gyration(&sq) - (4.0f64 / 6.0).sqrt()).abs() < 1e-12);
        // The L's re-entrant corner: a point in the notch is outside.
        let l = named_shape("L", 3.0, 1.0).expect("L");
        let ObjectShape::Polygon { vertices } = &l else {
            panic!("L is a polygon")
        };
        let notch = [vertices[3][0] + 0.5, vertices[3][1] + 0.5];
        assert!(signed_distance(notch, &l).0 > 0.0);
    }
}
