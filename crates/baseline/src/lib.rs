//! `linkbots-baseline`: the statistical regression check run in CI.
//!
//! CI must fail when a change moves the physics and stay quiet when only the noise moves. A
//! bit-for-bit comparison cannot do that (any change of random-number use breaks it), and a
//! tolerance picked by eye either misses real changes or fails on noise. So the check compares
//! *statistics with their standard errors*:
//!
//! 1. [`spec`]: `pipelines/check/check.toml` names a CI-sized ensemble (sweep files under
//!    `pipelines/check/`) and the statistics measured on it (gait probabilities, MSD, wall and
//!    channel speeds, passage probabilities, a transport outcome, two link-bots' end states at
//!    a gap, leaving a curved obstacle and the arc length before, shape-mode amplitudes).
//! 2. [`measure`]: runs those sweeps with a given seed set (`linkbots_ensemble::run`) and
//!    computes every statistic with the analysis crate's Rust API.
//! 3. [`store`]: the baseline file (`data/baseline/baseline.toml`): values, SEs, counts, seeds,
//!    fingerprints of the sweeps and scenes, code version and why it was last updated.
//! 4. `linkbots_stats`: two-sample tests (Fisher's exact test for probabilities, a z test for
//!    means) and Holm's step-down correction for the family-wise false-alarm rate.
//! 5. [`check`]: check versus baseline, the table and the verdict.
//!
//! [`perturb`] applies a physical change to every scene of the ensemble, or to one scene
//! (`--perturb`, a hidden option): it is how the check's power is measured without editing
//! engine code.
//!
//! The library prints nothing: progress goes to a callback, errors come back as an [`Error`]
//! whose `Display` is one line that names the file and says what to run.

pub mod check;
pub mod error;
pub mod measure;
pub mod perturb;
pub mod spec;
pub mod store;

pub use check::{CheckOptions, CheckReport, UpdateOptions, run_check, run_update};
pub use error::Error;

/// Fingerprint of `parts` as hex: the workspace's one stable hash (the one sweep fingerprints
/// use), every part followed by a 0xff byte, as stored in existing baselines.
pub(crate) fn fnv_hex(parts: &[&[u8]]) -> String {
    linkbots_fingerprint::hex(linkbots_fingerprint::hash_parts(parts, 0xff))
}
