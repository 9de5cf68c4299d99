//! Why a work-precision study could not run, with the step sizes and limits the message names.
//!
//! Every variant keeps the numbers its message is built from, so a caller can tell a setting
//! beyond the stability limit from a dt that does not fit the frame grid without parsing text.

use linkbots_sim::scene::Scheme;
use std::fmt;

/// A study error: a setting the study cannot run as asked.
#[derive(Debug)]
pub enum Error {
    /// A setting's dt is at or above its scheme's stability limit.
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
    Frame {
        /// The setting's dt (s).
        dt: f64,
        /// The frame interval (s).
        frame: f64,
    },
    /// A coupled setting's dt is not a whole multiple of the reference dt.
    NotMultiple {
        /// The setting's dt (s).
        dt: f64,
        /// The reference dt (s).
        reference_dt: f64,
    },
    /// The engine could not draw a replica's initial conditions.
    Init(linkbots_sim::InitError),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Unstable {
                dt,
                dt_max,
                effect,
                scheme,
            } => write!(
                f,
                "dt = {dt} s is above the stability limit {dt_max:.4e} s ({effect}) of {}",
                scheme.name()
            ),
            Error::Frame { dt, frame } => write!(
                f,
                "dt = {dt} s does not divide the frame interval {frame} s"
            ),
            Error::NotMultiple { dt, reference_dt } => write!(
                f,
                "dt = {dt} s is not a multiple of the reference dt {reference_dt} s"
            ),
            Error::Init(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Init(e) => Some(e),
            _ => None,
        }
    }
}

impl From<linkbots_sim::InitError> for Error {
    fn from(e: linkbots_sim::InitError) -> Error {
        Error::Init(e)
    }
}
