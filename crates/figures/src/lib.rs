//! linkbots-figures: the paper's figures as values.
//!
//! A figure is a function from typed inputs (the analysis tables and ensemble directories a
//! pipeline stage declares, [`Inputs`]) to a [`Figure`]: the plot, as data for one of
//! `linkbots_report`'s plot kinds, and a caption built from facts read from the same data (run
//! counts, parameters, the labelled run it shows), so a caption cannot disagree with its figure.
//! Nothing here draws: [`Figure::render`] hands the plot to `linkbots_report::render`, the one
//! drawing entry point, and tests compare figure values ([`Figure::digest`]) instead of pixels.
//!
//! Modules follow the paper: [`single_bot`] (Fig 2A), [`relaxation`] (2B), [`gaits`] (2C),
//! [`gap`], [`channel`], [`broken_walls`], [`curved`] (Fig 3), [`transport`] and
//! [`two_linkbots`] (Fig 4), then [`accuracy`] and [`performance`] for the method figures.
//! Shared reading lives in `inputs`, caption wording in `caption`, plot pieces in `parts`;
//! [`registry`] names every figure a pipeline stage may ask for.
//!
//! Tables are read from the CSV files `linkbots analyze` writes rather than through polars: the
//! figures need a handful of columns, and the CSV is the documented, human-readable form of every
//! table (`docs/analysis.md`).

mod caption;
mod digest;
mod error;
mod inputs;
mod parts;
pub mod registry;
pub mod scene_draw;

pub mod accuracy;
pub mod broken_walls;
pub mod channel;
pub mod curved;
pub mod gaits;
pub mod gap;
pub mod performance;
pub mod relaxation;
pub mod single_bot;
pub mod transport;
pub mod two_linkbots;

/// `docs/contributing.md`, included so that its example figure is compiled and run as a doctest.
#[doc = include_str!("../../../docs/contributing.md")]
pub mod contributing {}

pub use error::Error;
pub use inputs::{Csv, Inputs, Tables};

use linkbots_report::{Plot, ReportError, Style};
use std::path::{Path, PathBuf};

/// A figure as a value: what to draw and what to say about it.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The plot, as data for one of the report crate's plot kinds.
    pub plot: Plot,
    /// One markdown paragraph; every number in it is read from the inputs.
    pub caption: String,
}

impl Figure {
    /// A figure from its plot and caption.
    pub fn new(plot: Plot, caption: String) -> Figure {
        Figure { plot, caption }
    }

    /// Writes `dir/stem.png` and `dir/stem.svg` in the project's one style.
    pub fn render(&self, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, ReportError> {
        linkbots_report::render(&self.plot, &Style::default(), dir, stem)
    }

    /// A reviewable text form of the figure for snapshot tests: the caption, then the plot's
    /// structure with every run of numbers summarised (count, first, last, min, max, sum, to 9
    /// significant digits), so a snapshot is short enough to read in a diff and still changes
    /// when any value of the figure does.
    pub fn digest(&self) -> String {
        format!(
            "caption: {}\n{}",
            self.caption,
            digest::summarise(&format!("{:#?}", self.plot))
        )
    }
}

/// A figure generator: the stage's inputs in, the figure out.
pub type Make = fn(&Inputs) -> Result<Figure, Error>;
