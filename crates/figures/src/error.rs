//! Why a figure could not be built, with the file, column or input it concerns.

use std::fmt;
use std::path::PathBuf;

/// A figure's inputs are missing, unreadable, or do not hold what the figure shows.
#[derive(Debug)]
pub enum Error {
    /// The stage declares fewer inputs than the figure reads.
    Inputs {
        /// The figure (its output stem).
        figure: String,
        /// How many inputs it needs at least.
        need: usize,
        /// How many the stage declares.
        declared: usize,
    },
    /// A file could not be read.
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// A table lacks a column the figure reads.
    Column {
        /// The table file.
        path: PathBuf,
        /// The column.
        column: String,
    },
    /// A point file or table was read but does not hold what the figure needs (a point, a seed,
    /// full-chain tracks, a labelled example of a class).
    Data(String),
    /// The analysis crate could not read a point file, the labelled set or a replay.
    Analysis(linkbots_analysis::Error),
    /// Drawing failed.
    Render(linkbots_report::ReportError),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Inputs {
                figure,
                need,
                declared,
            } => write!(
                f,
                "figure {figure} needs at least {need} input(s), the stage declares {declared}"
            ),
            Error::Read { path, source } => write!(f, "{}: cannot read ({source})", path.display()),
            Error::Column { path, column } => write!(
                f,
                "{}: no column `{column}` (does the analysis apply to this ensemble?)",
                path.display()
            ),
            Error::Data(s) => f.write_str(s),
            Error::Analysis(e) => write!(f, "{e}"),
            Error::Render(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for Error {}

impl From<linkbots_report::ReportError> for Error {
    fn from(e: linkbots_report::ReportError) -> Error {
        Error::Render(e)
    }
}
