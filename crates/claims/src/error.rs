//! Why claims could not be evaluated: each message names the file, the claim and the field.

use linkbots_message::one_line;
use std::path::PathBuf;

/// A claims error.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The claims file could not be read.
    #[error("{}: cannot read: {source}", one_line(path.display()), source = one_line(.source))]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The claims file is not valid TOML or does not have the claims' fields.
    #[error("{}: {message}", one_line(path.display()), message = one_line(.message))]
    Syntax {
        /// The file.
        path: PathBuf,
        /// The parser's message (it names the line and the key).
        message: String,
    },
    /// A claim's fields do not make a statement of its kind.
    #[error("{}: claim \"{id}\": {field}: {problem}", one_line(path.display()), id = one_line(.id), field = one_line(.field), problem = one_line(.problem))]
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
    /// A claim names a column its table does not have (`linkbots_tables::schema`).
    #[error("{}:{line}: claim \"{id}\": {field}: {problem}", one_line(path.display()), id = one_line(.id), field = one_line(.field), problem = one_line(.problem))]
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
    #[error("claim \"{id}\": {source}", id = one_line(.id), source = one_line(.source))]
    Table {
        /// The claim's id.
        id: String,
        /// The table reader's message (it names the file); boxed, it is large.
        source: Box<linkbots_tables::Error>,
    },
    /// A table lacks a column the claim names, or holds none of the points it selects.
    #[error("claim \"{id}\": {}: {problem}", one_line(path.display()), id = one_line(.id), problem = one_line(.problem))]
    Data {
        /// The claim's id.
        id: String,
        /// The table file.
        path: PathBuf,
        /// What is missing.
        problem: String,
    },
    /// `--only` named a claim the file does not have.
    #[error("no claim \"{id}\" in the claims file; it has: {}", one_line(known.join(", ")), id = one_line(.id))]
    UnknownClaim {
        /// The id asked for.
        id: String,
        /// The ids the file has.
        known: Vec<String>,
    },
    /// The error-model file (`linkbots labels --error-model`) is unreadable or malformed.
    #[error("{}{}: {problem}", one_line(path.display()), one_line(at_line(*line)), problem = one_line(.problem))]
    Model {
        /// The file.
        path: PathBuf,
        /// Its line (0: the whole file).
        line: usize,
        /// What is wrong, with what is allowed.
        problem: String,
    },
    /// A report file could not be written.
    #[error("{}: cannot write: {source}", one_line(path.display()), source = one_line(.source))]
    Write {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
}

/// `:LINE` after a file name, or nothing for line 0 (the whole file).
fn at_line(line: usize) -> String {
    if line == 0 {
        String::new()
    } else {
        format!(":{line}")
    }
}
