//! Reading files back, for tests and for analysis code.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use hdf5_pure::{AttrValue, DType, File};

use crate::{Attr, H5Error};

/// A read-only handle on an HDF5 file.
///
/// Why a wrapper instead of handing out the backend's `File`: analysis code
/// must keep working when the backend is swapped, and every error it sees
/// must name the file. The whole file is loaded into memory on `open`
/// (simulation outputs are small enough), so later reads do no I/O.
///
/// The backend is young; as a belt-and-braces measure every backend call is
/// run under `catch_unwind`, so even a backend panic on a corrupt file comes
/// back as an [`H5Error`] naming the file instead of aborting the caller.
pub struct H5Reader {
    path: PathBuf,
    file: File,
}

impl std::fmt::Debug for H5Reader {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("H5Reader")
            .field("path", &self.path)
            .finish()
    }
}

/// Runs a backend call, turning a panic into an error (see [`H5Reader`]).
fn guarded<T>(
    f: impl FnOnce() -> Result<T, H5Error>,
    on_panic: impl FnOnce() -> H5Error,
) -> Result<T, H5Error> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|_| Err(on_panic()))
}

/// A message-only error used when the backend panicked.
#[derive(Debug)]
struct BackendPanic;

impl std::fmt::Display for BackendPanic {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("the HDF5 backend panicked (file is probably corrupt)")
    }
}

impl std::error::Error for BackendPanic {}

/// Normalizes `""`, `"/"`, `"/a/b"` and `"a/b"` to the backend's relative form.
fn normalize(object_path: &str) -> &str {
    object_path.trim_start_matches('/')
}

/// The display form of an object path (always absolute, root is `/`).
fn display_path(object_path: &str) -> String {
    format!("/{}", normalize(object_path))
}

enum Object {
    Group(hdf5_pure::Group),
    Dataset(hdf5_pure::Dataset),
}

impl H5Reader {
    /// Opens and loads `path`.
    ///
    /// A missing file is an [`H5Error::Io`]; a file that is not HDF5, is
    /// truncated or has corrupt metadata is an [`H5Error::Open`]. Both name
    /// the file. Corruption inside a dataset's data may only surface when that
    /// dataset is read.
    pub fn open(path: &Path) -> Result<Self, H5Error> {
        let file_err = |source| H5Error::Open {
            file: path.to_path_buf(),
            source,
        };
        // Read the bytes ourselves so "no such file" is reported as I/O, not
        // as "not HDF5".
        let bytes = std::fs::read(path).map_err(|source| H5Error::Io {
            file: path.to_path_buf(),
            op: "read",
            source,
        })?;
        let len = bytes.len() as u64;
        let file = guarded(
            || File::from_bytes(bytes).map_err(|e| file_err(Box::new(e))),
            || file_err(Box::new(BackendPanic)),
        )?;
        // The superblock records where the file ends. A file shorter than that
        // was cut off (crash mid-copy, full disk); the C library refuses such
        // files too, and catching it here means a truncated file fails at
        // open instead of on some later dataset read.
        let sb = file.superblock();
        let stored_end = sb.base_address.get().saturating_add(sb.eof_address);
        if stored_end > len {
            return Err(file_err(
                format!("file is truncated: superblock says {stored_end} bytes, file has {len}")
                    .into(),
            ));
        }
        // Touch the root group so that a file with a valid signature but a
        // truncated or corrupt root fails here, at open, where callers expect it.
        let reader = H5Reader {
            path: path.to_path_buf(),
            file,
        };
        guarded(
            || {
                reader
                    .file
                    .root()
                    .attrs()
                    .map(|_| ())
                    .map_err(|e| file_err(Box::new(e)))
            },
            || file_err(Box::new(BackendPanic)),
        )?;
        Ok(reader)
    }

    /// The path this reader was opened from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn backend(&self, object: &str, e: hdf5_pure::Error) -> H5Error {
        H5Error::Backend {
            file: self.path.clone(),
            object: object.to_string(),
            source: Box::new(e),
        }
    }

    fn panicked(&self, object: &str) -> H5Error {
        H5Error::Backend {
            file: self.path.clone(),
            object: object.to_string(),
            source: Box::new(BackendPanic),
        }
    }

    /// Resolves a path to a group or dataset. A missing object is
    /// [`H5Error::NotFound`]; any other failure (corrupt header) is kept as a
    /// backend error so corruption is not misreported as absence.
    fn object(&self, object_path: &str) -> Result<Object, H5Error> {
        let rel = normalize(object_path);
        let shown = display_path(object_path);
        if rel.is_empty() {
            return Ok(Object::Group(self.file.root()));
        }
        guarded(
            || match self.file.group(rel) {
                Ok(g) => Ok(Object::Group(g)),
                Err(hdf5_pure::Error::NotAGroup(_)) => match self.file.dataset(rel) {
                    Ok(d) => Ok(Object::Dataset(d)),
                    Err(e) => Err(self.backend(&shown, e)),
                },
                Err(hdf5_pure::Error::Format(hdf5_pure::FormatError::PathNotFound(_))) => {
                    Err(H5Error::NotFound {
                        file: self.path.clone(),
                        object: shown.clone(),
                    })
                }
                Err(e) => Err(self.backend(&shown, e)),
            },
            || self.panicked(&shown),
        )
    }

    fn dataset(&self, dataset_path: &str) -> Result<hdf5_pure::Dataset, H5Error> {
        match self.object(dataset_path)? {
            Object::Dataset(d) => Ok(d),
            Object::Group(_) => Err(H5Error::TypeMismatch {
                file: self.path.clone(),
                object: display_path(dataset_path),
                expected: "a dataset",
                found: "a group".into(),
            }),
        }
    }

    /// Reads a whole dataset, checking its stored type first so the values
    /// come back losslessly (`accept` lists the types that convert exactly).
    fn read_typed<T>(
        &self,
        dataset_path: &str,
        expected: &'static str,
        accept: &[DType],
        read: impl Fn(&hdf5_pure::Dataset) -> Result<Vec<T>, hdf5_pure::Error>,
    ) -> Result<(Vec<usize>, Vec<T>), H5Error> {
        let shown = display_path(dataset_path);
        let ds = self.dataset(dataset_path)?;
        guarded(
            || {
                let dtype = ds.dtype().map_err(|e| self.backend(&shown, e))?;
                if !accept.contains(&dtype) {
                    return Err(H5Error::TypeMismatch {
                        file: self.path.clone(),
                        object: shown.clone(),
                        expected,
                        found: format!("{dtype} data"),
                    });
                }
                let shape = self.shape_of(&ds, &shown)?;
                let values = read(&ds).map_err(|e| self.backend(&shown, e))?;
                let n: usize = shape.iter().product();
                if n != values.len() {
                    return Err(self.backend_msg(
                        &shown,
                        format!("shape {shape:?} but {} values were read", values.len()),
                    ));
                }
                Ok((shape, values))
            },
            || self.panicked(&shown),
        )
    }

    fn shape_of(&self, ds: &hdf5_pure::Dataset, shown: &str) -> Result<Vec<usize>, H5Error> {
        let shape = ds.shape().map_err(|e| self.backend(shown, e))?;
        shape
            .into_iter()
            .map(usize::try_from)
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| self.backend_msg(shown, format!("shape overflows usize: {e}")))
    }

    fn backend_msg(&self, object: &str, msg: String) -> H5Error {
        H5Error::Backend {
            file: self.path.clone(),
            object: object.to_string(),
            source: msg.into(),
        }
    }

    /// Reads a floating-point dataset: its shape and row-major values.
    ///
    /// f64 data comes back bit-identical; f32 data (from other writers) is
    /// widened, which is exact. Integer data is refused with
    /// [`H5Error::TypeMismatch`] rather than converted, so a caller never
    /// mistakes an index array for coordinates.
    pub fn f64s(&self, dataset_path: &str) -> Result<(Vec<usize>, Vec<f64>), H5Error> {
        self.read_typed(
            dataset_path,
            "floating-point data",
            &[DType::F64, DType::F32],
            hdf5_pure::Dataset::read_f64,
        )
    }

    /// The shape of a dataset, without reading (or decompressing) its values: for readers that
    /// size themselves from the file before reading what they need.
    pub fn shape(&self, dataset_path: &str) -> Result<Vec<usize>, H5Error> {
        let shown = display_path(dataset_path);
        let ds = self.dataset(dataset_path)?;
        guarded(|| self.shape_of(&ds, &shown), || self.panicked(&shown))
    }

    /// Reads a signed-integer dataset: its shape and row-major values.
    ///
    /// Any integer type that fits `i64` exactly (i8..i64, u8..u32) is
    /// accepted; u64 and floats are refused with [`H5Error::TypeMismatch`].
    pub fn i64s(&self, dataset_path: &str) -> Result<(Vec<usize>, Vec<i64>), H5Error> {
        self.read_typed(
            dataset_path,
            "integer data that fits i64",
            &[
                DType::I64,
                DType::I32,
                DType::I16,
                DType::I8,
                DType::U32,
                DType::U16,
                DType::U8,
            ],
            hdf5_pure::Dataset::read_i64,
        )
    }

    /// Reads attribute `name` of the group or dataset at `object_path`
    /// (`""` or `"/"` for the root group).
    ///
    /// Narrower numeric types written by other tools are widened exactly
    /// (integers to `I64`, f32 to `F64`); fixed- and variable-length strings
    /// of either charset both come back as `Str`, and string arrays of any
    /// length as `Strs`. Anything else (u64 above `i64::MAX`, compound types)
    /// is a [`H5Error::TypeMismatch`].
    pub fn attr(&self, object_path: &str, name: &str) -> Result<Attr, H5Error> {
        let shown = display_path(object_path);
        let at = format!("{shown}@{name}");
        let obj = self.object(object_path)?;
        let value = guarded(
            || {
                let attrs = match &obj {
                    Object::Group(g) => g.attrs(),
                    Object::Dataset(d) => d.attrs(),
                }
                .map_err(|e| self.backend(&at, e))?;
                attrs
                    .get(name)
                    .cloned()
                    .ok_or_else(|| H5Error::AttrNotFound {
                        file: self.path.clone(),
                        object: shown.clone(),
                        name: name.to_string(),
                    })
            },
            || self.panicked(&at),
        )?;
        from_attr_value(&value).ok_or_else(|| H5Error::TypeMismatch {
            file: self.path.clone(),
            object: at,
            expected: "f64, i64, string, f64 array, i64 array or string array",
            found: value.type_name().to_string(),
        })
    }

    /// The names of every attribute of the group or dataset at `object_path`, sorted (HDF5
    /// keeps no order a reader can rely on).
    pub fn attr_names(&self, object_path: &str) -> Result<Vec<String>, H5Error> {
        let shown = display_path(object_path);
        let at = format!("{shown}@");
        let obj = self.object(object_path)?;
        guarded(
            || {
                let attrs = match &obj {
                    Object::Group(g) => g.attrs(),
                    Object::Dataset(d) => d.attrs(),
                }
                .map_err(|e| self.backend(&at, e))?;
                let mut names: Vec<String> = attrs.into_keys().collect();
                names.sort();
                Ok(names)
            },
            || self.panicked(&at),
        )
    }

    /// Whether a group or dataset exists at `object_path` (`""`/`"/"` is the
    /// root and always exists). Corrupt objects count as absent; use
    /// [`attr`](Self::attr) or the dataset readers to see why.
    pub fn has(&self, object_path: &str) -> bool {
        self.object(object_path).is_ok()
    }
}

fn from_attr_value(v: &AttrValue) -> Option<Attr> {
    let array = matches!(
        v,
        AttrValue::F64Array(_)
            | AttrValue::F32Array(_)
            | AttrValue::I8Array(_)
            | AttrValue::I16Array(_)
            | AttrValue::I32Array(_)
            | AttrValue::I64Array(_)
            | AttrValue::U8Array(_)
            | AttrValue::U16Array(_)
            | AttrValue::U32Array(_)
            | AttrValue::U64Array(_)
    );
    let is_float = matches!(
        v,
        AttrValue::F64(_) | AttrValue::F32(_) | AttrValue::F64Array(_) | AttrValue::F32Array(_)
    );
    if is_float {
        return if array {
            v.to_f64s().map(Attr::F64s)
        } else {
            v.as_f64().map(Attr::F64)
        };
    }
    if array {
        return v.to_i64s().map(Attr::I64s);
    }
    if let Some(i) = v.as_i64() {
        return Some(Attr::I64(i));
    }
    // A string array stays an array whatever its length, so `Strs` round-trips.
    let string_array = matches!(
        v,
        AttrValue::StringArray(_)
            | AttrValue::AsciiStringArray(_)
            | AttrValue::VarLenStringArray(_)
            | AttrValue::VarLenAsciiStringArray(_)
            | AttrValue::VarLenAsciiCharArray(_)
            | AttrValue::StringArraySized { .. }
            | AttrValue::AsciiStringArraySized { .. }
    );
    if string_array {
        return v.as_strings().map(|s| Attr::Strs(s.to_vec()));
    }
    v.as_str().map(|s| Attr::Str(s.to_string()))
}
