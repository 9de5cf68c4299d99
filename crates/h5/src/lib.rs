//! `linkbots-h5`: the only crate in the workspace that talks to an HDF5 backend.
//!
//! Why this crate exists: the HDF5 backend (today the pure-Rust `hdf5-pure`,
//! possibly `hdf5-metno` later) is a risky, fast-moving dependency. Keeping
//! every call to it behind this small, declarative API means a backend swap,
//! a workaround for a backend bug, or a backend upgrade touches one crate and
//! nothing else. See `docs/hdf5-choice.md`.
//!
//! The API is deliberately declarative: callers describe a whole file as a
//! [`FileSpec`] and hand it to [`write_atomic`], which validates everything
//! before a byte hits the disk and then writes the file atomically. Reading is
//! done through [`H5Reader`], which exists for tests and analysis code and
//! never panics on bad input.

mod error;
mod read;
mod time;
mod write;

pub use error::H5Error;
pub use read::H5Reader;
pub use time::{iso_utc, now_iso8601};
pub use write::write_atomic;

/// An attribute value.
///
/// Why only these six kinds: they cover everything the simulation records
/// (parameters, seeds, units, version strings, small vectors, H5MD's
/// `box@boundary` string array) and each maps to one unambiguous HDF5 type
/// that h5py, h5dump and MATLAB read natively. Strings are stored as
/// variable-length UTF-8 strings, which h5py returns as `str` (fixed-length
/// ones would come back as `bytes`, which MDAnalysis's unit lookup and
/// `== "none"` comparisons do not match).
#[derive(Debug, Clone, PartialEq)]
pub enum Attr {
    /// A scalar IEEE 754 double.
    F64(f64),
    /// A scalar signed 64-bit integer (also used for flags such as
    /// `allow_nonfinite`).
    I64(i64),
    /// A UTF-8 string, stored variable-length so h5py reads it as `str`.
    Str(String),
    /// A one-dimensional array of doubles (e.g. a box size vector).
    F64s(Vec<f64>),
    /// A one-dimensional array of signed 64-bit integers (e.g. a shape).
    I64s(Vec<i64>),
    /// A one-dimensional array of UTF-8 strings, each variable-length (e.g.
    /// H5MD's `boundary = ["none", "none"]`); h5py reads it as an array of `str`.
    Strs(Vec<String>),
}

/// Dataset payload, stored row-major (C order), the layout HDF5 and numpy use.
///
/// Why only f64 and i64: simulation state is double precision and indices /
/// counts are 64-bit; narrower types would only invite silent truncation.
#[derive(Debug, Clone, PartialEq)]
pub enum Data {
    /// 64-bit floats, stored as little-endian IEEE doubles.
    F64(Vec<f64>),
    /// 64-bit signed integers, stored little-endian.
    I64(Vec<i64>),
}

impl Data {
    /// Number of elements, so validation can compare it with the shape.
    pub fn len(&self) -> usize {
        match self {
            Data::F64(v) => v.len(),
            Data::I64(v) => v.len(),
        }
    }

    /// Whether there are no elements (a zero-sized dataset is legal).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One dataset to write, addressed by its full path from the root group.
///
/// Why a full path instead of nested builders: the simulation naturally knows
/// `particles/chain0/position/value` and should not have to build a tree;
/// [`write_atomic`] creates the intermediate groups.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    /// Slash-separated path from the root, e.g. `"particles/chain0/position/value"`.
    /// A leading `/` is accepted; empty components, `.` and `..` are not.
    pub path: String,
    /// Extent of each dimension; the product must equal the data length.
    /// An empty shape is a scalar dataset holding one element.
    pub shape: Vec<usize>,
    /// The elements, row-major.
    pub data: Data,
    /// Chunk dimensions (same rank as `shape`, each in `1..=shape[i]`), or
    /// `None` for contiguous storage. Chunk time series along the time axis so
    /// readers can fetch a few frames without decompressing everything.
    pub chunk: Option<Vec<usize>>,
    /// Apply shuffle + deflate. Only valid together with `chunk`, because HDF5
    /// filters operate per chunk; requesting it on a contiguous dataset is an
    /// error rather than being silently ignored.
    pub compress: bool,
    /// Attributes attached to the dataset (units, descriptions, flags).
    pub attrs: Vec<(String, Attr)>,
}

/// A complete description of one HDF5 file.
///
/// Why a whole-file description: the backend writes a file in one pass, and
/// validating the complete spec up front is what lets [`write_atomic`]
/// guarantee that an invalid spec never leaves a file behind.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FileSpec {
    /// Attributes on the root group (run metadata, format version, ...).
    pub root_attrs: Vec<(String, Attr)>,
    /// Groups that carry attributes, by path. Groups that are only needed as
    /// parents of datasets need not be listed: they are created implicitly.
    /// Listing a group without attributes creates an empty group.
    pub groups: Vec<(String, Vec<(String, Attr)>)>,
    /// The datasets.
    pub datasets: Vec<Dataset>,
}

/// The attribute that lets a dataset contain NaN or infinities.
///
/// Exposed so callers set it by name instead of retyping the string; the
/// value must be `Attr::I64(1)`.
pub const ALLOW_NONFINITE: &str = "allow_nonfinite";
