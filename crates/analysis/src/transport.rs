//! Transport of a mobile object: push forward, pull backward, pass, wrap (enclosure for
//! non-circular shapes), from the centre-bot and object tracks every run has.
//!
//! Operational definitions (thresholds in [`TransportParams`], defaults in `docs/analysis.md`):
//! contact = the centre bot within `size/2 + d/2 + contact_margin` of the object's centroid.
//! - **none**: never in contact;
//! - **wrap** (disc) / **enclosure** (other shapes): in contact for at least `hold_fraction` of
//!   the frames after first contact: the chain holds on to the object, which a V can only do with
//!   the object between its arms;
//! - otherwise the object's displacement from first contact to the end, projected on the centre
//!   bot's heading at first contact, s: **push** if s > `move_threshold`, **pull** if
//!   s < -`move_threshold`, **pass** if |s| <= `move_threshold` (the chain went by or round it).

/// Thresholds of the transport classifier.
#[derive(Debug, Clone, PartialEq)]
pub struct TransportParams {
    /// Extra distance beyond touching (cm) that still counts as contact.
    pub contact_margin: f64,
    /// Object displacement along the approach direction that counts as transport (cm).
    pub move_threshold: f64,
    /// Fraction of post-contact frames in contact for wrap / enclosure.
    pub hold_fraction: f64,
}

impl Default for TransportParams {
    fn default() -> Self {
        TransportParams {
            contact_margin: 0.5,
            move_threshold: 1.0,
            hold_fraction: 0.8,
        }
    }
}

/// The class names, in table column order.
pub const CLASSES: &[&str] = &["push", "pull", "pass", "wrap", "enclosure", "none"];

/// One run's transport: class and the object displacement s along the approach direction (cm).
pub fn classify(
    centre: &[[f64; 3]],
    object: &[[f64; 2]],
    size: f64,
    circular: bool,
    d: f64,
    p: &TransportParams,
) -> (&'static str, f64) {
    let n = centre
        .iter()
        .zip(object)
        .position(|(c, o)| !(c[0].is_finite() && c[1].is_finite() && o[0].is_finite()))
        .unwrap_or(centre.len().min(object.len()));
    let reach = size / 2.0 + d / 2.0 + p.contact_margin;
    let dist = |i: usize| (centre[i][0] - object[i][0]).hypot(centre[i][1] - object[i][1]);
    let Some(first) = (0..n).find(|&i| dist(i) <= reach) else {
        return ("none", 0.0);
    };
    let held = (first..n).filter(|&i| dist(i) <= reach).count();
    let h = centre[first][2];
    let (ox, oy) = (
        object[n - 1][0] - object[first][0],
        object[n - 1][1] - object[first][1],
    );
    let s = ox * h.cos() + oy * h.sin();
    if held as f64 >= p.hold_fraction * (n - first) as f64 && n - first > 1 {
        return (if circular { "wrap" } else { "enclosure" }, s);
    }
    let class = if s > p.move_threshold {
        "push"
    } else if s < -p.move_threshold {
        "pull"
    } else {
        "pass"
    };
    (class, s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn synthetic_transport_classes() {
        let p = TransportParams::default();
        let n = 100;
        // Bot moving +y, object ahead of it moving with it: contact part of the time... push.
        let mut c = Vec::new();
        let mut o = Vec::new();
        for i in 0..n {
            let t = i as f64 * 0.1;
            c.push([0.0, -6.0 + t, std::f64::consts::FRAC_PI_2]);
            o.push([if i < 50 { 0.0 } else { 5.0 }, (t - 3.0).max(0.0)]);
        }
        assert_eq!(classify(&c, &o, 4.0, true, 1.5, &p).0, "push");
        // Object never reached.
        let far: Vec<[f64; 2]> = (0..n).map(|_| [50.0, 50.0]).collect();
        assert_eq!(classify(&c, &far, 4.0, true, 1.5, &p).0, "none");
        // Object carried in contact throughout: wrap (disc) or enclosure (square).
        let held: Vec<[f64; 2]> = c.iter().map(|c| [c[0], c[1] + 2.0]).collect();
        assert_eq!(classify(&c, &held, 4.0, true, 1.5, &p).0, "wrap");
        assert_eq!(classify(&c, &held, 4.0, false, 1.5, &p).0, "enclosure");
        // A faster bot goes past a fixed object: pass; past one dragged back: pull.
        let c: Vec<[f64; 3]> = (0..n)
            .map(|i| [0.0, -6.0 + 0.3 * i as f64, std::f64::consts::FRAC_PI_2])
            .collect();
        let fixed: Vec<[f64; 2]> = (0..n).map(|_| [1.0, 0.0]).collect();
        assert_eq!(classify(&c, &fixed, 4.0, true, 1.5, &p).0, "pass");
        let back: Vec<[f64; 2]> = (0..n)
            .map(|i| [3.0, -((i as f64 - 50.0).max(0.0)) * 0.1])
            .collect();
        assert_eq!(classify(&c, &back, 4.0, true, 1.5, &p).0, "pull");
    }
}
