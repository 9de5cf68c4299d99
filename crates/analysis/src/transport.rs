//! Transport of a mobile object: push forward, pull backward, pass, wrap (enclosure for
//! non-circular shapes), from the whole chain's contact with the object and the object's path.
//!
//! Operational definitions (thresholds in [`TransportParams`], defaults in `docs/analysis.md`).
//! Contact at a frame = some bot of any chain within `contact_margin` of the object's surface
//! (the runner's per-frame `objects/gap`). From the first contact to the end of the run:
//! - **none**: never in contact;
//! - the chain **holds** the object when it is in contact in at least `hold_fraction` of those
//!   frames: a held disc is **wrap** if its net displacement stays under `carry_distance`, or
//!   its path is more than `loop_ratio` times its net displacement (the chain rotates round or
//!   with it, in loops, "staying relatively stationary"); a held non-circular object is
//!   **enclosure** (closed in, carried or not);
//! - otherwise, and for a held disc carried `carry_distance` or more, the object's net
//!   displacement from first contact to the end, d, decides: **push** when d is at least
//!   `carry_distance` and its component s along the approach direction (the centre bot's travel
//!   from the start to first contact) is >= 0, **pull** when s < 0, and **pass** when
//!   |d| < `carry_distance` (touched and left behind without being carried far).
//!
//! Why not the centre bot alone (the rule before 2026-12-16): a V holds an object between its
//! arms, often with the centre bot out of contact, and a chain that shoves the object a few cm
//! while going by leaves a net displacement that a 1 cm threshold calls transport; the labelled
//! runs (`data/labels/`) showed both (`docs/analysis.md`, "Labelled runs").

/// Thresholds of the transport classifier.
#[derive(Debug, Clone, PartialEq)]
pub struct TransportParams {
    /// Gap between a bot's surface and the object's (cm) that still counts as contact.
    pub contact_margin: f64,
    /// Net object displacement (cm) from which the object was carried (push or pull).
    pub carry_distance: f64,
    /// Fraction of post-contact frames in contact for the chain to hold the object.
    pub hold_fraction: f64,
    /// Path length over net displacement above which a held object went round in loops.
    pub loop_ratio: f64,
}

impl Default for TransportParams {
    fn default() -> Self {
        TransportParams {
            contact_margin: 0.5,
            carry_distance: 7.5,
            hold_fraction: 0.8,
            loop_ratio: 5.0,
        }
    }
}

/// The class names, in table column order.
pub const CLASSES: &[&str] = &["push", "pull", "pass", "wrap", "enclosure", "none"];

/// What the classifier measured on one run.
#[derive(Debug, Clone, PartialEq)]
pub struct TransportResult {
    /// The class (one of [`CLASSES`]).
    pub class: &'static str,
    /// Object displacement from first contact to the end along the approach direction (cm).
    pub along: f64,
    /// Length of that displacement (cm).
    pub net: f64,
    /// Length of the object's path over the same frames (cm).
    pub path: f64,
    /// Fraction of frames from first contact on with the chain in contact.
    pub held: f64,
    /// Frame of first contact, `None` when never in contact.
    pub first_contact: Option<usize>,
}

/// Classifies one run from the centre bot's track (`x, y, heading`), the object's track
/// (`x, y`) and the per-frame chain-object gap (cm). Frames after the first non-finite value
/// are ignored.
pub fn classify(
    centre: &[[f64; 3]],
    object: &[[f64; 2]],
    gap: &[f64],
    circular: bool,
    p: &TransportParams,
) -> TransportResult {
    let n = (0..centre.len().min(object.len()).min(gap.len()))
        .find(|&i| !(centre[i][0].is_finite() && object[i][0].is_finite() && gap[i].is_finite()))
        .unwrap_or(centre.len().min(object.len()).min(gap.len()));
    let touching = |i: usize| gap[i] <= p.contact_margin;
    let Some(first) = (0..n).find(|&i| touching(i)) else {
        return TransportResult {
            class: "none",
            along: 0.0,
            net: 0.0,
            path: 0.0,
            held: 0.0,
            first_contact: None,
        };
    };
    let held = (first..n).filter(|&i| touching(i)).count() as f64 / (n - first) as f64;
    // Approach direction: the centre bot's travel from the start to first contact (its heading
    // when contact comes at once); a V's heading and its travel differ by up to tens of degrees.
    let (tx, ty) = (
        centre[first][0] - centre[0][0],
        centre[first][1] - centre[0][1],
    );
    let h = if tx.hypot(ty) > 1e-9 {
        ty.atan2(tx)
    } else {
        centre[first][2]
    };
    let path: f64 = (first + 1..n)
        .map(|i| (object[i][0] - object[i - 1][0]).hypot(object[i][1] - object[i - 1][1]))
        .sum();
    let (dx, dy) = (
        object[n - 1][0] - object[first][0],
        object[n - 1][1] - object[first][1],
    );
    let along = dx * h.cos() + dy * h.sin();
    let net = dx.hypot(dy);

    let holds = held >= p.hold_fraction && n - first > 1;
    // A held disc that went round in loops (path over `loop_ratio` times its net displacement)
    // rotated with the chain: wrap, however far the loops drifted.
    let carried = net >= p.carry_distance && !(holds && path > p.loop_ratio * net);
    let class = match (holds, circular, carried) {
        (true, false, _) => "enclosure",
        (true, true, false) => "wrap",
        (_, _, true) if along >= 0.0 => "push",
        (_, _, true) => "pull",
        (false, _, false) => "pass",
    };
    TransportResult {
        class,
        along,
        net,
        path,
        held,
        first_contact: Some(first),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    /// A chain approaching along +y at 1 cm per frame: centre track and heading.
    fn approach(n: usize) -> Vec<[f64; 3]> {
        (0..n)
            .map(|i| [0.0, -6.0 + i as f64 * 0.1, FRAC_PI_2])
            .collect()
    }

    fn class(o: &[[f64; 2]], gap: &[f64], circular: bool) -> &'static str {
        classify(
            &approach(o.len()),
            o,
            gap,
            circular,
            &TransportParams::default(),
        )
        .class
    }

    #[test]
    fn every_class_from_its_defining_path() {
        let n = 200;
        let still: Vec<[f64; 2]> = vec![[0.0, 0.0]; n];
        let ahead: Vec<[f64; 2]> = (0..n)
            .map(|i| [0.0, (i as f64 * 0.1 - 5.0).max(0.0)])
            .collect();
        let behind: Vec<[f64; 2]> = ahead.iter().map(|o| [o[0], -o[1]]).collect();
        let touch_all = vec![0.0; n];
        // In contact for 3 frames only, from frame 50.
        let touch_brief: Vec<f64> = (0..n)
            .map(|i| if (50..53).contains(&i) { 0.0 } else { 5.0 })
            .collect();
        assert_eq!(class(&still, &[9.0; 200], true), "none");
        assert_eq!(class(&still, &touch_brief, true), "pass");
        assert_eq!(class(&still, &touch_all, true), "wrap");
        assert_eq!(class(&still, &touch_all, false), "enclosure");
        assert_eq!(class(&ahead, &touch_all, false), "enclosure");
        // Carried 14.5 cm, held or not: push ahead, pull behind.
        assert_eq!(class(&ahead, &touch_all, true), "push");
        assert_eq!(class(&ahead, &touch_brief, true), "push");
        assert_eq!(class(&behind, &touch_brief, true), "pull");
        assert_eq!(class(&behind, &touch_all, true), "pull");
    }

    #[test]
    fn thresholds_sit_where_the_docs_say() {
        let p = TransportParams::default();
        let n = 100;
        let c = approach(n);
        let touch: Vec<f64> = (0..n).map(|i| if i < 10 { 0.5 } else { 0.51 }).collect();
        // Shoved 7.4 cm forward then left: pass; 7.5 cm: push (the contact margin is inclusive).
        let shove = |d: f64| -> Vec<[f64; 2]> {
            (0..n).map(|i| [0.0, if i < 5 { 0.0 } else { d }]).collect()
        };
        assert_eq!(classify(&c, &shove(7.4), &touch, true, &p).class, "pass");
        let r = classify(&c, &shove(7.5), &touch, true, &p);
        assert_eq!((r.class, r.first_contact), ("push", Some(0)));
        assert!((r.held - 0.1).abs() < 1e-12 && (r.along - 7.5).abs() < 1e-12);
        // Sideways carries count by the sign of their component along the approach.
        let side = |y: f64| -> Vec<[f64; 2]> {
            (0..n)
                .map(|i| [i as f64 * 0.2, if i > 0 { y } else { 0.0 }])
                .collect()
        };
        assert_eq!(classify(&c, &side(0.1), &touch, true, &p).class, "push");
        assert_eq!(classify(&c, &side(-0.1), &touch, true, &p).class, "pull");
        // A NaN frame (failure) ends the run there: before the shove of frame 5, with the
        // disc touched in every frame so far, so held and not carried.
        let mut o = shove(9.0);
        assert_eq!(classify(&c, &o, &touch, true, &p).class, "push");
        o[4] = [f64::NAN, f64::NAN];
        assert_eq!(classify(&c, &o, &touch, true, &p).class, "wrap");
    }
}
