//! Why a run could not be read back (`crate::replay`): the file, the attribute or dataset, and
//! what is wrong with it.

use std::fmt;
use std::path::PathBuf;

/// A point file or run file could not be read back into a run.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// A file could not be opened as HDF5.
    #[error("{}: cannot read as HDF5 ({source})", path.display())]
    Hdf5 {
        /// The file.
        path: PathBuf,
        /// The HDF5 layer's reason (boxed: it is large).
        source: Box<linkbots_h5::H5Error>,
    },
    /// An HDF5 file lacks an attribute every point file has: it is not a point file.
    #[error("{}: {}: not an ensemble point file", path.display(), if *integer { format!("no integer attribute {attribute:?}") } else { format!("no {attribute} attribute") })]
    NotAPointFile {
        /// The file.
        path: PathBuf,
        /// The missing attribute.
        attribute: String,
        /// Whether the attribute is one that must be an integer.
        integer: bool,
    },
    /// An HDF5 file lacks, or has a wrong, attribute every `linkbots simulate` run file has.
    #[error("{}: {}", path.display(), match problem { RunFileProblem::Missing => format!("no attribute {field}: not a `linkbots simulate` run file"), RunFileProblem::Value(v) => format!("attribute {field} = {v}") })]
    RunFile {
        /// The file.
        path: PathBuf,
        /// The attribute, as `name` (root) or `/group@name`.
        field: String,
        /// What is wrong with it.
        problem: RunFileProblem,
    },
    /// A file's scene did not parse.
    #[error("{}: {source}", path.display())]
    Scene {
        /// The file.
        path: PathBuf,
        /// The scene reader's reason.
        source: linkbots_scene::SceneError,
    },
    /// A seed index beyond the point's seeds was asked for.
    #[error("{}: seed index {seed} out of range: the point has seeds 0..{}", path.display(), seeds - 1)]
    SeedRange {
        /// The point file.
        path: PathBuf,
        /// The seed index asked for.
        seed: u64,
        /// How many seeds the point has.
        seeds: i64,
    },
    /// Re-simulating a run failed to draw its initial conditions.
    #[error("{}: seed {seed}: {}", path.display(), source.message)]
    Resimulate {
        /// The point file.
        path: PathBuf,
        /// The seed index.
        seed: u64,
        /// The engine's reason.
        source: linkbots_sim::InitError,
    },
    /// A dataset could not be read or has the wrong shape.
    #[error("{}: dataset /{dataset}: {problem}", path.display())]
    Dataset {
        /// The file.
        path: PathBuf,
        /// The dataset path inside the file (without the leading `/`).
        dataset: String,
        /// What is wrong with it.
        problem: DatasetProblem,
    },
}

/// What is wrong with a dataset.
#[derive(Debug)]
pub enum DatasetProblem {
    /// The HDF5 layer could not read it (boxed: the error is large).
    Read(Box<linkbots_h5::H5Error>),
    /// It has another shape than the scene implies.
    Shape {
        /// Its shape.
        shape: Vec<usize>,
        /// The expected `[> seed, frames, bots]` leading sizes, where the message states them.
        expected: Option<[usize; 3]>,
    },
}

impl fmt::Display for DatasetProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DatasetProblem::Read(e) => write!(f, "{e}"),
            DatasetProblem::Shape {
                shape,
                expected: None,
            } => write!(f, "shape {shape:?}"),
            DatasetProblem::Shape {
                shape,
                expected: Some([s, frames, n]),
            } => write!(f, "shape {shape:?}, expected [>{s}, {frames}, {n}, 2]"),
        }
    }
}

/// What is wrong with an attribute of a run file.
#[derive(Debug, Clone, PartialEq)]
pub enum RunFileProblem {
    /// The attribute is absent: the file is not a run file.
    Missing,
    /// The attribute has a value a run file cannot have (the text says which and what is allowed).
    Value(String),
}
