//! The one error type of this crate.
//!
//! Every variant carries the file it concerns and the object (dataset, group
//! or attribute) inside it, because a simulation run writes many files and an
//! error that only says "invalid shape" is useless in a log of thousands.
//! Backend errors are kept as boxed trait objects so that no `hdf5_pure` type
//! leaks into the public API: swapping the backend must not change it.

use std::path::{Path, PathBuf};

/// A boxed backend or I/O error, kept opaque so the backend can be swapped.
type Source = Box<dyn std::error::Error + Send + Sync + 'static>;

/// Everything that can go wrong writing or reading an HDF5 file.
///
/// Why one enum with a file path in every variant: callers (the CLI, analysis
/// code) mostly just print the error, and the printed line must be enough to
/// find the offending file and object without a debugger.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum H5Error {
    /// The [`FileSpec`](crate::FileSpec) was rejected before anything was
    /// written: bad shape, bad chunk, bad path, duplicate name. Nothing on disk
    /// changed.
    #[error("{}: invalid object `{object}`: {reason}", file.display())]
    Invalid {
        /// The file that would have been written.
        file: PathBuf,
        /// The dataset, group or attribute (`object@attr`) at fault.
        object: String,
        /// What is wrong with it.
        reason: String,
    },
    /// F64 data held a NaN or infinity and the dataset did not opt in with
    /// the attribute `("allow_nonfinite", I64(1))`. Refused because a
    /// non-finite value in simulation output almost always means a blown-up
    /// integrator, and silently storing it hides the bug.
    #[error(
        "{}: dataset `{dataset}` holds non-finite value {value} at flat index {index} \
         (set attribute allow_nonfinite=1 on the dataset to permit this)",
        file.display()
    )]
    NonFinite {
        /// The file that would have been written.
        file: PathBuf,
        /// The dataset path.
        dataset: String,
        /// Flat (row-major) index of the first offending element.
        index: usize,
        /// The offending value (NaN, inf or -inf).
        value: f64,
    },
    /// An operating-system I/O operation failed (create, write, fsync,
    /// rename, read).
    #[error("{}: (whole file) I/O error during {op}: {source}", file.display())]
    Io {
        /// The file concerned (for a write: the final path, not the `.partial`).
        file: PathBuf,
        /// What was being done, e.g. `"fsync"` or `"rename .partial into place"`.
        op: &'static str,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file could not be opened as HDF5: not HDF5 at all, truncated, or
    /// corrupt metadata.
    #[error(
        "{}: (whole file) cannot open as HDF5 (not HDF5, truncated or corrupt): {source}",
        file.display()
    )]
    Open {
        /// The file.
        file: PathBuf,
        /// The backend's explanation.
        source: Source,
    },
    /// No object (group or dataset) exists at the given path.
    #[error("{}: no group or dataset `{object}`", file.display())]
    NotFound {
        /// The file.
        file: PathBuf,
        /// The object path that was looked up.
        object: String,
    },
    /// The object exists but has no attribute of that name.
    #[error("{}: object `{object}` has no attribute `{name}`", file.display())]
    AttrNotFound {
        /// The file.
        file: PathBuf,
        /// The object path (`/` for the root group).
        object: String,
        /// The attribute name.
        name: String,
    },
    /// The object or attribute exists but holds a type this API cannot
    /// return losslessly (e.g. reading an f32 dataset through `f64s`).
    #[error("{}: `{object}` holds {found}, expected {expected}", file.display())]
    TypeMismatch {
        /// The file.
        file: PathBuf,
        /// The dataset path, or `object@attr` for an attribute.
        object: String,
        /// What the caller asked for.
        expected: &'static str,
        /// What the file holds.
        found: String,
    },
    /// The backend failed while serializing or reading a specific object
    /// (corrupt chunk, decompression failure, unsupported layout, ...).
    #[error("{}: HDF5 error at `{object}`: {source}", file.display())]
    Backend {
        /// The file.
        file: PathBuf,
        /// The dataset, group or attribute involved (`(whole file)` if none).
        object: String,
        /// The backend's error.
        source: Source,
    },
}

impl H5Error {
    /// The file this error concerns; handy for callers that want to e.g.
    /// quarantine a bad output file.
    pub fn file(&self) -> &Path {
        match self {
            H5Error::Invalid { file, .. }
            | H5Error::NonFinite { file, .. }
            | H5Error::Io { file, .. }
            | H5Error::Open { file, .. }
            | H5Error::NotFound { file, .. }
            | H5Error::AttrNotFound { file, .. }
            | H5Error::TypeMismatch { file, .. }
            | H5Error::Backend { file, .. } => file,
        }
    }
}
