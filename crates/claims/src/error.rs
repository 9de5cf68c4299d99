//! Why claims could not be evaluated: each message names the file, the claim and the field.

use std::fmt;
use std::path::PathBuf;

/// A claims error.
#[derive(Debug)]
pub enum Error {
    /// The claims file could not be read.
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The claims file is not valid TOML or does not have the claims' fields.
    Syntax {
        /// The file.
        path: PathBuf,
        /// The parser's message (it names the line and the key).
        message: String,
    },
    /// A claim's fields do not make a statement of its kind.
    Claim {
        /// The claims file.
        path: PathBuf,
        /// The claim's id.
        id: String,
        /// The field at fault.
        field: String,
        /// What is wrong and what is allowed.
        problem: String,
    },
    /// A claim names a column its table does not have (`linkbots_analysis::schema`).
    Column {
        /// The claims file.
        path: PathBuf,
        /// The line of the claim's `id`.
        line: usize,
        /// The claim's id.
        id: String,
        /// The field naming the column.
        field: String,
        /// The column, its table and the known columns.
        problem: String,
    },
    /// A table the claim reads could not be read.
    Table {
        /// The claim's id.
        id: String,
        /// The analysis crate's message (it names the file); boxed, it is large.
        source: Box<linkbots_analysis::Error>,
    },
    /// A table lacks a column the claim names, or holds none of the points it selects.
    Data {
        /// The claim's id.
        id: String,
        /// The table file.
        path: PathBuf,
        /// What is missing.
        problem: String,
    },
    /// `--only` named a claim the file does not have.
    UnknownClaim {
        /// The id asked for.
        id: String,
        /// The ids the file has.
        known: Vec<String>,
    },
    /// The error-model file (`linkbots labels --error-model`) is unreadable or malformed.
    Model {
        /// The file.
        path: PathBuf,
        /// Its line (0: the whole file).
        line: usize,
        /// What is wrong, with what is allowed.
        problem: String,
    },
    /// A report file could not be written.
    Write {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Read { path, source } => write!(f, "{}: cannot read: {source}", path.display()),
            Error::Syntax { path, message } => write!(f, "{}: {message}", path.display()),
            Error::Claim {
                path,
                id,
                field,
                problem,
            } => write!(f, "{}: claim \"{id}\": {field}: {problem}", path.display()),
            Error::Column {
                path,
                line,
                id,
                field,
                problem,
            } => write!(
                f,
                "{}:{line}: claim \"{id}\": {field}: {problem}",
                path.display()
            ),
            Error::Table { id, source } => write!(f, "claim \"{id}\": {source}"),
            Error::Data { id, path, problem } => {
                write!(f, "claim \"{id}\": {}: {problem}", path.display())
            }
            Error::UnknownClaim { id, known } => write!(
                f,
                "no claim \"{id}\" in the claims file; it has: {}",
                known.join(", ")
            ),
            Error::Model {
                path,
                line: 0,
                problem,
            } => write!(f, "{}: {problem}", path.display()),
            Error::Model {
                path,
                line,
                problem,
            } => write!(f, "{}:{line}: {problem}", path.display()),
            Error::Write { path, source } => {
                write!(f, "{}: cannot write: {source}", path.display())
            }
        }
    }
}

impl std::error::Error for Error {}
