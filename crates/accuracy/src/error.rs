//! Why a work-precision study could not run, with the step sizes and limits the message names.
//!
//! Every variant keeps the numbers its message is built from, so a caller can tell a setting
//! beyond the stability limit from a dt that does not fit the frame grid without parsing text.

use linkbots_sim::scene::Scheme;

/// A study error: a setting the study cannot run as asked.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A setting's dt is at or above its scheme's stability limit.
    #[error("dt = {dt} s is above the stability limit {dt_max:.4e} s ({effect}) of {}", scheme.name())]
    Unstable {
        /// The setting's dt (s).
        dt: f64,
        /// The largest stable dt (s).
        dt_max: f64,
        /// The effect that sets the limit.
        effect: &'static str,
        /// The scheme.
        scheme: Scheme,
    },
    /// A setting's dt does not divide the frame interval.
    #[error("dt = {dt} s does not divide the frame interval {frame} s")]
    Frame {
        /// The setting's dt (s).
        dt: f64,
        /// The frame interval (s).
        frame: f64,
    },
    /// A coupled setting's dt is not a whole multiple of the reference dt.
    #[error("dt = {dt} s is not a multiple of the reference dt {reference_dt} s")]
    NotMultiple {
        /// The setting's dt (s).
        dt: f64,
        /// The reference dt (s).
        reference_dt: f64,
    },
    /// The engine could not draw a replica's initial conditions.
    #[error("{0}")]
    Init(#[from] linkbots_sim::InitError),
}
