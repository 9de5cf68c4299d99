//! Why a design search could not run: each message is one line naming the file, the field and
//! what is allowed, or the ensemble's or the analysis's own message.

use linkbots_message::one_line;
use std::path::PathBuf;

/// A design error.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A goal file field is missing, of the wrong type or out of range.
    #[error("{}: {field}: {problem}", one_line(file.display()), field = one_line(.field), problem = one_line(.problem))]
    Goal {
        /// The goal file.
        file: PathBuf,
        /// The field at fault (dotted).
        field: String,
        /// What is wrong and what is allowed.
        problem: String,
    },
    /// A file or directory could not be read or written.
    #[error("{}: {doing}: {source}", one_line(path.display()), source = one_line(.source))]
    Io {
        /// The path.
        path: PathBuf,
        /// What was being done.
        doing: &'static str,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The budget cannot pay for what the goal asks.
    #[error("--budget {budget} bot-steps is below the {needed} that {what} needs; raise --budget", what = one_line(.what))]
    Budget {
        /// The budget given (bot-steps).
        budget: u64,
        /// What is needed at least (bot-steps).
        needed: u64,
        /// For what.
        what: String,
    },
    /// The ensemble runner refused or failed (its message names the file).
    #[error("{inner}", inner = one_line(.0))]
    Ensemble(Box<linkbots_ensemble::Error>),
    /// The analysis of a batch failed (its message names the file).
    #[error("{inner}", inner = one_line(.0))]
    Analysis(Box<linkbots_analysis::Error>),
    /// A stored batch tally is unreadable: it names the file and says to delete it.
    #[error("{}: {problem}; delete it to recompute that batch", one_line(path.display()), problem = one_line(.problem))]
    Tally {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        problem: String,
    },
    /// The figure could not be drawn.
    #[error("design figure: {inner}", inner = one_line(.0))]
    Figure(String),
}

impl From<linkbots_ensemble::Error> for Error {
    fn from(e: linkbots_ensemble::Error) -> Self {
        Error::Ensemble(Box::new(e))
    }
}

impl From<linkbots_analysis::Error> for Error {
    fn from(e: linkbots_analysis::Error) -> Self {
        Error::Analysis(Box::new(e))
    }
}

/// `Error::Io` for `path`.
pub(crate) fn io(
    path: &std::path::Path,
    doing: &'static str,
) -> impl FnOnce(std::io::Error) -> Error {
    let path = path.to_path_buf();
    move |source| Error::Io {
        path,
        doing,
        source,
    }
}
