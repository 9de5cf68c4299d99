//! The one error type of the crate. Every error names the output file it was about, because a
//! pipeline renders dozens of figures and "no data" alone does not say which one to look at.

use std::fmt;
use std::path::{Path, PathBuf};

/// Why a figure could not be written.
#[derive(Debug)]
pub struct ReportError {
    /// The output file concerned (for data errors: the PNG that would have been written).
    pub path: PathBuf,
    /// What went wrong.
    pub kind: ErrorKind,
}

/// The kinds of [`ReportError`].
#[derive(Debug)]
pub enum ErrorKind {
    /// The figure has no finite data point to draw (all series empty, or all NaN / infinite, or
    /// for log axes no positive value). The string says which part of the input was empty.
    EmptyData(String),
    /// The input is inconsistent (e.g. `x` and `y` of different lengths, a probability vector of
    /// the wrong length, a bad figure name).
    InvalidInput(String),
    /// The embedded font could not be registered with plotters.
    Font(String),
    /// plotters failed while drawing or encoding.
    Draw(String),
    /// Creating the directory, writing or renaming the file failed.
    Io(std::io::Error),
}

impl ReportError {
    pub(crate) fn new(path: &Path, kind: ErrorKind) -> Self {
        Self {
            path: path.to_path_buf(),
            kind,
        }
    }
}

impl fmt::Display for ReportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = self.path.display();
        match &self.kind {
            ErrorKind::EmptyData(what) => write!(f, "{p}: nothing to plot: {what}"),
            ErrorKind::InvalidInput(what) => write!(f, "{p}: invalid input: {what}"),
            ErrorKind::Font(what) => write!(f, "{p}: font: {what}"),
            ErrorKind::Draw(what) => write!(f, "{p}: drawing failed: {what}"),
            ErrorKind::Io(e) => write!(f, "{p}: {e}"),
        }
    }
}

impl std::error::Error for ReportError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &self.kind {
            ErrorKind::Io(e) => Some(e),
            _ => None,
        }
    }
}

/// Internal error of a drawing routine, before the output path is attached. Lets `?` work on
/// plotters' backend-generic error types inside code that is generic over the backend.
#[derive(Debug)]
pub(crate) enum Fail {
    Empty(String),
    Invalid(String),
    Draw(String),
    /// The embedded DejaVu Sans face (`regular`, `bold`, ...) plotters would not register.
    Font(&'static str),
}

impl<E: std::error::Error + Send + Sync> From<plotters::drawing::DrawingAreaErrorKind<E>> for Fail {
    fn from(e: plotters::drawing::DrawingAreaErrorKind<E>) -> Self {
        Fail::Draw(e.to_string())
    }
}

impl Fail {
    pub(crate) fn at(self, path: &Path) -> ReportError {
        let kind = match self {
            Fail::Empty(s) => ErrorKind::EmptyData(s),
            Fail::Invalid(s) => ErrorKind::InvalidInput(s),
            Fail::Draw(s) => ErrorKind::Draw(s),
            Fail::Font(face) => ErrorKind::Font(font_problem(face)),
        };
        ReportError::new(path, kind)
    }
}

/// The message of a [`Fail::Font`]: the face of the embedded font that is not a valid font.
pub(crate) fn font_problem(face: &str) -> String {
    format!("embedded DejaVu Sans {face} is not a valid font")
}
