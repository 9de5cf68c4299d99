//! Audit of solid bodies from recorded positions: does any link cross a wall, enter an object or
//! cross another link, and how far are links from their length?
//!
//! This is written from the geometry alone (exact orientation tests on the recorded bot centres
//! and object poses), independently of the engine's contact code, so it can check the engine:
//! a link is the straight bar between two linked bot centres; it *crosses a wall* when the bar
//! and a wall segment (or arc) intersect, *enters an object* when some point of the bar lies
//! inside the object's shape, and *crosses a link* when two bars that share no bot intersect.
//! Touching (a shared point with no crossing) is not counted.

use linkbots_sim::scene::{ObjectShape, Scene, Wall};

/// What one frame (or many, summed) showed.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Audit {
    /// Frames checked.
    pub frames: u64,
    /// Frames in which some link crosses a wall.
    pub wall_frames: u64,
    /// Frames in which some link enters an object.
    pub object_frames: u64,
    /// Frames in which two links cross.
    pub link_frames: u64,
    /// Worst |l - L| / L over every link and frame.
    pub worst_stretch: f64,
}

impl Audit {
    /// Adds another audit's counts.
    pub fn add(&mut self, o: &Audit) {
        self.frames += o.frames;
        self.wall_frames += o.wall_frames;
        self.object_frames += o.object_frames;
        self.link_frames += o.link_frames;
        self.worst_stretch = self.worst_stretch.max(o.worst_stretch);
    }

    /// Frames with any violation.
    pub fn violations(&self) -> u64 {
        self.wall_frames + self.object_frames + self.link_frames
    }
}

/// Twice the signed area of (a, b, c): > 0 when c is left of a -> b.
fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Whether segments p-q and a-b cross (each has its ends strictly on both sides of the other).
pub fn segments_cross(p: [f64; 2], q: [f64; 2], a: [f64; 2], b: [f64; 2]) -> bool {
    let (o1, o2) = (orient(p, q, a), orient(p, q, b));
    let (o3, o4) = (orient(a, b, p), orient(a, b, q));
    o1 * o2 < 0.0 && o3 * o4 < 0.0
}

/// Whether segment p-q meets the arc (circle of `radius` about `center`, from `start`
/// counter-clockwise by `sweep`) at a point strictly inside the segment.
pub fn segment_meets_arc(
    p: [f64; 2],
    q: [f64; 2],
    center: [f64; 2],
    radius: f64,
    start: f64,
    sweep: f64,
) -> bool {
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    let (fx, fy) = (p[0] - center[0], p[1] - center[1]);
    let a = dx * dx + dy * dy;
    let b = 2.0 * (fx * dx + fy * dy);
    let c = fx * fx + fy * fy - radius * radius;
    let disc = b * b - 4.0 * a * c;
    if a == 0.0 || disc <= 0.0 {
        return false;
    }
    let root = disc.sqrt();
    [(-b - root) / (2.0 * a), (-b + root) / (2.0 * a)]
        .into_iter()
        .filter(|s| *s > 0.0 && *s < 1.0)
        .any(|s| {
            let ang = (fy + s * dy).atan2(fx + s * dx);
            sweep >= std::f64::consts::TAU
                || (ang - start).rem_euclid(std::f64::consts::TAU) <= sweep
        })
}

fn inside_polygon(p: [f64; 2], v: &[[f64; 2]]) -> bool {
    let mut inside = false;
    let mut j = v.len() - 1;
    for i in 0..v.len() {
        let (a, b) = (v[i], v[j]);
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
        {
            inside = !inside;
        }
        j = i;
    }
    inside
}

/// Whether some point of segment p-q lies inside the object `shape` at `pose` (x, y, angle).
pub fn segment_enters_object(
    p: [f64; 2],
    q: [f64; 2],
    shape: &ObjectShape,
    pose: [f64; 3],
) -> bool {
    let (sn, cs) = pose[2].sin_cos();
    let body = |w: [f64; 2]| {
        let (rx, ry) = (w[0] - pose[0], w[1] - pose[1]);
        [cs * rx + sn * ry, -sn * rx + cs * ry]
    };
    let (bp, bq) = (body(p), body(q));
    match shape {
        ObjectShape::Disc { radius } => {
            let (dx, dy) = (bq[0] - bp[0], bq[1] - bp[1]);
            let len2 = dx * dx + dy * dy;
            let t = if len2 > 0.0 {
                (-(bp[0] * dx + bp[1] * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (cx, cy) = (bp[0] + t * dx, bp[1] + t * dy);
            cx * cx + cy * cy < radius * radius
        }
        ObjectShape::Polygon { vertices } => {
            inside_polygon(bp, vertices)
                || inside_polygon(bq, vertices)
                || (0..vertices.len()).any(|i| {
                    segments_cross(bp, bq, vertices[i], vertices[(i + 1) % vertices.len()])
                })
        }
    }
}

/// The links of a scene as (chain, global inner bot, global outer bot, rest length).
pub fn scene_links(scene: &Scene) -> Vec<(usize, usize, usize, f64)> {
    let mut out = Vec::new();
    let mut base = 0;
    for (c, ch) in scene.linkbots.iter().enumerate() {
        for j in 0..ch.n.saturating_sub(1) {
            out.push((c, base + j, base + j + 1, ch.l));
        }
        base += ch.n;
    }
    out
}

/// Audits one frame: `bots` are every bot centre of the scene in order, `objects` every object
/// pose. Frames with a non-finite position are skipped (counted as not checked).
pub fn audit_frame(
    scene: &Scene,
    links: &[(usize, usize, usize, f64)],
    bots: &[[f64; 2]],
    objects: &[[f64; 3]],
) -> Audit {
    let mut a = Audit::default();
    if bots.iter().any(|p| !(p[0].is_finite() && p[1].is_finite()))
        || objects.iter().any(|o| o.iter().any(|v| !v.is_finite()))
    {
        return a;
    }
    a.frames = 1;
    let (mut wall, mut obj, mut link) = (false, false, false);
    for (k, &(_, i, j, rest)) in links.iter().enumerate() {
        let (p, q) = (bots[i], bots[j]);
        let len = (q[0] - p[0]).hypot(q[1] - p[1]);
        a.worst_stretch = a.worst_stretch.max((len - rest).abs() / rest);
        wall = wall
            || scene.walls.iter().any(|w| match *w {
                Wall::Segment { a, b } => segments_cross(p, q, a, b),
                Wall::Arc {
                    center,
                    radius,
                    start,
                    sweep,
                } => segment_meets_arc(p, q, center, radius, start, sweep),
            });
        obj = obj
            || scene
                .objects
                .iter()
                .zip(objects)
                .any(|(o, pose)| segment_enters_object(p, q, &o.shape, *pose));
        link = link
            || links[k + 1..].iter().any(|&(_, i2, j2, _)| {
                let shares = i2 == i || i2 == j || j2 == i || j2 == j;
                !shares && segments_cross(p, q, bots[i2], bots[j2])
            });
    }
    a.wall_frames = u64::from(wall);
    a.object_frames = u64::from(obj);
    a.link_frames = u64::from(link);
    a
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkbots_sim::scene::LinkbotSpec;

    #[test]
    fn crossing_tests_see_crossings_and_not_touches() {
        assert!(segments_cross(
            [0.0, -1.0],
            [0.0, 1.0],
            [-1.0, 0.0],
            [1.0, 0.0]
        ));
        // Touching at an end point is not a crossing, nor are parallel segments.
        assert!(!segments_cross(
            [0.0, 0.0],
            [0.0, 1.0],
            [-1.0, 0.0],
            [1.0, 0.0]
        ));
        assert!(!segments_cross(
            [0.0, 1.0],
            [1.0, 1.0],
            [0.0, 0.0],
            [1.0, 0.0]
        ));
        // Past the end of the wall: no crossing.
        assert!(!segments_cross(
            [2.0, -1.0],
            [2.0, 1.0],
            [-1.0, 0.0],
            [1.0, 0.0]
        ));
        // A chord through a circle, and one outside the arc's angular range.
        assert!(segment_meets_arc(
            [-5.0, 0.5],
            [0.0, 0.5],
            [0.0, 0.0],
            3.0,
            0.0,
            6.3
        ));
        assert!(!segment_meets_arc(
            [-5.0, 0.5],
            [0.0, 0.5],
            [0.0, 0.0],
            3.0,
            -1.0,
            2.0
        ));
        // Inside a circle entirely: no boundary crossing.
        assert!(!segment_meets_arc(
            [-1.0, 0.0],
            [1.0, 0.0],
            [0.0, 0.0],
            3.0,
            0.0,
            6.3
        ));
    }

    #[test]
    fn a_bar_through_a_wall_or_an_object_or_another_bar_is_counted() {
        let mut s = Scene::empty("audit");
        let mut ch = LinkbotSpec::default_chain();
        ch.n = 3;
        s.linkbots.push(ch.clone());
        s.linkbots.push(ch);
        s.walls.push(Wall::Segment {
            a: [-10.0, 0.0],
            b: [0.0, 0.0],
        });
        s.objects.push(linkbots_sim::scene::ObjectSpec {
            kind: "square".into(),
            shape: ObjectShape::Polygon {
                vertices: vec![[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]],
            },
            x: 20.0,
            y: 0.0,
            angle: 0.3,
            mobility: 0.5,
            rot_mobility: 1.0,
            jitter: Default::default(),
        });
        let links = scene_links(&s);
        // Chain 0 straddles the wall at x = -5 (link 0 crosses); chain 1 far away.
        let mut bots = vec![
            [-5.0, -0.8],
            [-5.0, 0.8],
            [-3.4, 0.8],
            [30.0, 0.0],
            [31.6, 0.0],
            [33.2, 0.0],
        ];
        let far = [[20.0, 0.0, 0.3]];
        let a = audit_frame(&s, &links, &bots, &far);
        assert_eq!((a.wall_frames, a.object_frames, a.link_frames), (1, 0, 0));
        assert!(a.worst_stretch < 1e-12);
        // The square moved onto chain 1's first link; chain 1's second link crosses chain 0's.
        let on = [[30.8, 0.0, 0.3]];
        bots[4] = [-4.2, 1.6];
        bots[5] = [-4.2, 0.0];
        let a = audit_frame(&s, &links, &bots, &on);
        assert_eq!((a.wall_frames, a.object_frames, a.link_frames), (1, 1, 1));
        assert!(a.worst_stretch > 1.0);
    }
}
