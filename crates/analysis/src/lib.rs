//! `linkbots-analysis`: from ensemble point files to the numbers a paper reports, each with its
//! uncertainty. MSD by FFT with errors across runs and an active-Brownian fit (calibration),
//! gaits at a wall with Wilson intervals and a phase diagram, escape and passage with
//! Kaplan-Meier survival, transport classes of mobile objects, and shape modes by SVD (faer).
//! Tables are built with polars and written as Parquet and CSV (`docs/analysis.md`).
//!
//! Library code prints nothing: notes come back in [`Report`], errors as an [`Error`] whose
//! fields name the file and the problem and whose `Display` is one line.

pub mod analyze;
pub mod error;
pub mod fft;
pub mod fit;
pub mod gait;
pub mod labels;
pub mod msd;
pub mod point;
pub mod series;
pub mod shape;
pub mod solid;
pub mod stats;
pub mod tables;
pub mod transport;

pub use analyze::{Analysis, Options};
pub use error::Error;
pub use tables::{Report, Tables, analyze_dir, analyze_tables};
