//! The scene crate's error: where in which file a value is wrong, and what is allowed.

use std::fmt;

/// A problem with a scene file. Display gives `file:line: field: message`.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The scene file (or `<string>`).
    pub file: String,
    /// 1-based line, when it can be located.
    pub line: Option<usize>,
    /// Dotted field path, e.g. `linkbot[1].theta_c`.
    pub field: String,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{}: {}: {}", self.file, l, self.field, self.message),
            None => write!(f, "{}: {}: {}", self.file, self.field, self.message),
        }
    }
}

impl std::error::Error for SceneError {}
