//! Validation and atomic writing of a [`FileSpec`].

use std::collections::BTreeMap;
use std::collections::HashSet;
use std::ffi::OsString;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use hdf5_pure::{AttrValue, DatasetBuilder, FileBuilder, GroupBuilder};

use crate::{ALLOW_NONFINITE, Attr, Data, Dataset, FileSpec, H5Error};

/// Deflate level used with `compress: true`. 4 is h5py's default gzip level:
/// most of the size win at a fraction of level 9's CPU cost.
const DEFLATE_LEVEL: u32 = 4;

/// Writes `spec` to `path` atomically.
///
/// The whole spec is validated first (shape product == data length, chunk
/// rank == shape rank and each chunk dimension in `1..=dim`, no NaN/inf in F64
/// data unless the dataset has the attribute `("allow_nonfinite", I64(1))`,
/// well-formed unique paths and attribute names); an invalid spec returns an
/// error naming the object and touches nothing on disk.
///
/// Then the file is written to `<path>.partial`, flushed and fsynced, renamed
/// over `path`, and the parent directory is fsynced. Why: a simulation can be
/// killed at any moment, and downstream tools must never find a half-written
/// file under the final name. On failure the `.partial` file is removed (best
/// effort) and any previous file at `path` is left untouched.
///
/// Two processes writing the same `path` at once would share the `.partial`
/// name; the pipeline gives each output its own path, so that is not guarded.
pub fn write_atomic(path: &Path, spec: &FileSpec) -> Result<(), H5Error> {
    let builder = build(path, spec)?;
    let partial = partial_path(path);
    let result = write_partial(path, &partial, builder).and_then(|()| {
        std::fs::rename(&partial, path).map_err(|source| H5Error::Io {
            file: path.to_path_buf(),
            op: "rename .partial into place",
            source,
        })
    });
    if result.is_err() {
        // Best effort: the original error is what matters to the caller.
        let _ = std::fs::remove_file(&partial);
        return result;
    }
    sync_parent_dir(path)
}

/// `<path>.partial`, appended to the full file name (not replacing the
/// extension) so `run.h5` becomes `run.h5.partial`, which `.gitignore` and
/// cleanup scripts can match.
fn partial_path(path: &Path) -> PathBuf {
    let mut name: OsString = path.as_os_str().to_owned();
    name.push(".partial");
    PathBuf::from(name)
}

fn write_partial(path: &Path, partial: &Path, builder: FileBuilder) -> Result<(), H5Error> {
    let io_err = |op: &'static str| {
        move |source: std::io::Error| H5Error::Io {
            file: path.to_path_buf(),
            op,
            source,
        }
    };
    let mut file = File::create(partial).map_err(io_err("create .partial"))?;
    builder.finish_to(&mut file).map_err(|e| match e {
        hdf5_pure::Error::Io(source) => H5Error::Io {
            file: path.to_path_buf(),
            op: "write .partial",
            source,
        },
        other => H5Error::Backend {
            file: path.to_path_buf(),
            object: "(whole file)".to_string(),
            source: Box::new(other),
        },
    })?;
    file.flush().map_err(io_err("flush .partial"))?;
    file.sync_all().map_err(io_err("fsync .partial"))?;
    Ok(())
}

/// Makes the rename itself durable. Without this a power loss right after
/// `write_atomic` returns could lose the directory entry on some filesystems.
fn sync_parent_dir(path: &Path) -> Result<(), H5Error> {
    #[cfg(unix)]
    {
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        File::open(dir)
            .and_then(|d| d.sync_all())
            .map_err(|source| H5Error::Io {
                file: path.to_path_buf(),
                op: "fsync parent directory",
                source,
            })?;
    }
    #[cfg(not(unix))]
    let _ = path;
    Ok(())
}

/// One group in the tree assembled from the flat spec.
#[derive(Default)]
struct Node<'a> {
    /// Attributes if the group was listed in `FileSpec::groups`.
    attrs: Option<&'a [(String, Attr)]>,
    groups: BTreeMap<&'a str, Node<'a>>,
    datasets: Vec<(&'a str, &'a Dataset)>,
}

/// Validates `spec` and turns it into a backend builder. Nothing is written.
fn build(file: &Path, spec: &FileSpec) -> Result<FileBuilder, H5Error> {
    let invalid = |object: &str, reason: String| H5Error::Invalid {
        file: file.to_path_buf(),
        object: object.to_string(),
        reason,
    };

    let mut root = Node {
        attrs: Some(&spec.root_attrs),
        ..Node::default()
    };
    check_attrs(file, "/", &spec.root_attrs)?;

    for (gpath, attrs) in &spec.groups {
        let comps = split_path(gpath).map_err(|r| invalid(gpath, r))?;
        if comps.is_empty() {
            return Err(invalid(
                gpath,
                "the root group cannot be listed in `groups`; use `root_attrs`".into(),
            ));
        }
        check_attrs(file, gpath, attrs)?;
        let node = comps
            .iter()
            .fold(&mut root, |n, c| n.groups.entry(c).or_default());
        if node.attrs.is_some() {
            return Err(invalid(gpath, "group listed twice".into()));
        }
        node.attrs = Some(attrs);
    }

    for ds in &spec.datasets {
        validate_dataset(file, ds)?;
        let comps = split_path(&ds.path).map_err(|r| invalid(&ds.path, r))?;
        let Some((name, parents)) = comps.split_last() else {
            return Err(invalid(&ds.path, "dataset path is empty".into()));
        };
        let node = parents
            .iter()
            .fold(&mut root, |n, c| n.groups.entry(c).or_default());
        node.datasets.push((name, ds));
    }

    check_names(file, "", &root)?;

    let mut fb = FileBuilder::new();
    for (name, value) in &spec.root_attrs {
        fb.set_attr(name, to_attr_value(value));
    }
    for (name, ds) in &root.datasets {
        configure(fb.create_dataset(name), ds);
    }
    for (name, child) in &root.groups {
        let mut gb = fb.create_group(name);
        fill_group(&mut gb, child);
        fb.add_group(gb.finish());
    }
    Ok(fb)
}

/// Splits an object path into components, rejecting anything HDF5 link names
/// cannot be (or that would be ambiguous): empty components, `.`, `..`.
fn split_path(path: &str) -> Result<Vec<&str>, String> {
    let trimmed = path.strip_prefix('/').unwrap_or(path);
    if trimmed.is_empty() {
        return Ok(Vec::new());
    }
    let comps: Vec<&str> = trimmed.split('/').collect();
    for c in &comps {
        if c.is_empty() || *c == "." || *c == ".." {
            return Err(format!(
                "path component {c:?} is not allowed (empty, `.` and `..` are rejected)"
            ));
        }
    }
    Ok(comps)
}

/// A group name used both as a group and a dataset, or a dataset defined
/// twice, would make the backend fail (or silently shadow) late; catch it here
/// with the full path in the message.
fn check_names(file: &Path, prefix: &str, node: &Node<'_>) -> Result<(), H5Error> {
    let mut seen: HashSet<&str> = node.groups.keys().copied().collect();
    for (name, _) in &node.datasets {
        if !seen.insert(name) {
            return Err(H5Error::Invalid {
                file: file.to_path_buf(),
                object: format!("{prefix}/{name}"),
                reason: "defined more than once (as datasets, or as both a dataset and a group)"
                    .into(),
            });
        }
    }
    for (name, child) in &node.groups {
        check_names(file, &format!("{prefix}/{name}"), child)?;
    }
    Ok(())
}

fn check_attrs(file: &Path, object: &str, attrs: &[(String, Attr)]) -> Result<(), H5Error> {
    let mut seen = HashSet::new();
    for (name, value) in attrs {
        let reason = if name.is_empty() {
            Some("attribute name is empty")
        } else if !seen.insert(name.as_str()) {
            Some("attribute set more than once")
        } else if matches!(value, Attr::Str(s) if s.contains('\0'))
            || matches!(value, Attr::Strs(v) if v.iter().any(|s| s.contains('\0')))
        {
            // HDF5 strings are NUL-terminated for C readers: h5py and h5dump
            // would silently cut the value at the NUL.
            Some("string attribute contains a NUL byte, which C-based readers truncate at")
        } else {
            None
        };
        if let Some(reason) = reason {
            return Err(H5Error::Invalid {
                file: file.to_path_buf(),
                object: format!("{object}@{name}"),
                reason: reason.into(),
            });
        }
    }
    Ok(())
}

fn validate_dataset(file: &Path, ds: &Dataset) -> Result<(), H5Error> {
    let invalid = |reason: String| H5Error::Invalid {
        file: file.to_path_buf(),
        object: ds.path.clone(),
        reason,
    };
    check_attrs(file, &ds.path, &ds.attrs)?;

    let expected = ds
        .shape
        .iter()
        .try_fold(1usize, |acc, &d| acc.checked_mul(d))
        .ok_or_else(|| invalid(format!("shape {:?} overflows usize", ds.shape)))?;
    if expected != ds.data.len() {
        return Err(invalid(format!(
            "shape {:?} holds {expected} elements but data has {}",
            ds.shape,
            ds.data.len()
        )));
    }

    match &ds.chunk {
        Some(chunk) => {
            if chunk.len() != ds.shape.len() {
                return Err(invalid(format!(
                    "chunk {chunk:?} has rank {} but shape {:?} has rank {}",
                    chunk.len(),
                    ds.shape,
                    ds.shape.len()
                )));
            }
            if chunk.is_empty() {
                return Err(invalid(
                    "a scalar (rank-0) dataset cannot be chunked".into(),
                ));
            }
            if let Some(i) = (0..chunk.len()).find(|&i| chunk[i] == 0 || chunk[i] > ds.shape[i]) {
                return Err(invalid(format!(
                    "chunk {chunk:?} dimension {i} must be in 1..={} (HDF5 requires chunks no \
                     larger than a fixed-size dataset)",
                    ds.shape[i]
                )));
            }
        }
        None if ds.compress => {
            return Err(invalid(
                "compress needs a chunked layout (HDF5 filters work per chunk); set `chunk`".into(),
            ));
        }
        None => {}
    }

    if let Data::F64(values) = &ds.data {
        let allowed = ds
            .attrs
            .iter()
            .any(|(n, v)| n == ALLOW_NONFINITE && *v == Attr::I64(1));
        if !allowed
            && let Some((index, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite())
        {
            return Err(H5Error::NonFinite {
                file: file.to_path_buf(),
                dataset: ds.path.clone(),
                index,
                value,
            });
        }
    }
    Ok(())
}

fn fill_group(gb: &mut GroupBuilder, node: &Node<'_>) {
    for (name, value) in node.attrs.unwrap_or_default() {
        gb.set_attr(name, to_attr_value(value));
    }
    for (name, ds) in &node.datasets {
        configure(gb.create_dataset(name), ds);
    }
    for (name, child) in &node.groups {
        let mut sub = gb.create_group(name);
        fill_group(&mut sub, child);
        gb.add_group(sub.finish());
    }
}

fn configure(b: &mut DatasetBuilder, ds: &Dataset) {
    match &ds.data {
        Data::F64(v) => b.with_f64_data(v),
        Data::I64(v) => b.with_i64_data(v),
    };
    b.with_shape(&to_u64s(&ds.shape));
    if let Some(chunk) = &ds.chunk {
        b.with_chunks(&to_u64s(chunk));
        if ds.compress {
            b.with_shuffle().with_deflate(DEFLATE_LEVEL);
        }
    }
    for (name, value) in &ds.attrs {
        b.set_attr(name, to_attr_value(value));
    }
}

fn to_u64s(v: &[usize]) -> Vec<u64> {
    // usize is at most 64 bits on every supported target, so this is lossless.
    v.iter().map(|&x| x as u64).collect()
}

fn to_attr_value(a: &Attr) -> AttrValue {
    match a {
        Attr::F64(x) => AttrValue::F64(*x),
        Attr::I64(x) => AttrValue::I64(*x),
        Attr::Str(s) => AttrValue::VarLenString(s.clone()),
        Attr::F64s(v) => AttrValue::F64Array(v.clone()),
        Attr::I64s(v) => AttrValue::I64Array(v.clone()),
        Attr::Strs(v) => AttrValue::VarLenStringArray(v.clone()),
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn partial_path_appends_to_full_name() {
        assert_eq!(
            partial_path(Path::new("/runs/a.h5")),
            PathBuf::from("/runs/a.h5.partial")
        );
        assert_eq!(partial_path(Path::new("out")), PathBuf::from("out.partial"));
    }

    #[test]
    fn split_path_accepts_leading_slash_and_rejects_bad_components() {
        assert_eq!(split_path("/a/b").unwrap(), vec!["a", "b"]);
        assert_eq!(split_path("a/b").unwrap(), vec!["a", "b"]);
        assert!(split_path("/").unwrap().is_empty());
        assert!(split_path("").unwrap().is_empty());
        for bad in ["a//b", "a/", "./a", "a/../b", "//a"] {
            assert!(split_path(bad).is_err(), "{bad}");
        }
    }
}
