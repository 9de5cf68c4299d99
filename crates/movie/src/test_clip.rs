//! A two-bot clip walking along +x at 1 cm/s for 5 s, for the module tests.

use crate::clip::{Chain, Clip};

/// Bots at (t, 0) and (t, 2), linked, frames every 0.5 s.
pub(crate) fn walker() -> Clip {
    let time: Vec<f64> = (0..11).map(|k| k as f64 * 0.5).collect();
    let bots = time.iter().map(|&t| vec![[t, 0.0], [t, 2.0]]).collect();
    let heading = time.iter().map(|_| vec![0.0, 0.0]).collect();
    Clip {
        label: "walker".into(),
        d: 1.0,
        chains: vec![Chain {
            first: 0,
            n: 2,
            centre: 0,
        }],
        walls: vec![],
        objects: vec![],
        time,
        bots,
        heading,
    }
}
