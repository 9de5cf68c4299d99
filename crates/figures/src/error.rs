//! Why a figure could not be built, with the file, column or input it concerns.

use std::path::PathBuf;

/// A figure's inputs are missing, unreadable, or do not hold what the figure shows.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The stage declares fewer inputs than the figure reads.
    #[error("figure {figure} needs at least {need} input(s), the stage declares {declared}")]
    Inputs {
        /// The figure (its output stem).
        figure: String,
        /// How many inputs it needs at least.
        need: usize,
        /// How many the stage declares.
        declared: usize,
    },
    /// A file could not be read.
    #[error("{}: cannot read ({source})", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// A table lacks a column the figure reads.
    #[error("{}: no column `{column}` (does the analysis apply to this ensemble?)", path.display())]
    Column {
        /// The table file.
        path: PathBuf,
        /// The column.
        column: String,
    },
    /// A point file or table was read but does not hold what the figure needs (a point, a seed,
    /// full-chain tracks, a labelled example of a class).
    #[error("{0}")]
    Data(String),
    /// A table file could not be read, or holds a column of another type than its schema's.
    #[error("{0}")]
    Table(#[from] linkbots_tables::Error),
    /// A run could not be read back from its point file.
    #[error("{0}")]
    Replay(#[from] linkbots_formats::error::ReadError),
    /// The analysis crate could not read a point file or the labelled set.
    #[error("{0}")]
    Analysis(linkbots_analysis::Error),
    /// Drawing failed.
    #[error("{0}")]
    Render(#[from] linkbots_report::ReportError),
}
