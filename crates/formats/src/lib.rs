//! linkbots-formats: the files the field's tools read, written in one place.
//!
//! - [`run_file`]: one run's trajectory as an HDF5 file in H5MD 1.1 layout (what `linkbots
//!   simulate --out` writes).
//! - [`replay`]: one run in full, read back from a run file or from an ensemble's point file
//!   (recorded tracks, or simulated again from the file's scene and seed): the writer and the
//!   reader of the run file side by side.
//! - [`export`]: one run, from a run file or an ensemble's point file, as GSD (HOOMD schema),
//!   extended XYZ or CSV; [`export::load_input`] resolves `RUN.h5|DIR --point P --seed K` for
//!   every command that shows or exports a run.
//! - [`gsd`]: the GSD 2.1 file layer the export writes.
//! - [`write_atomic`]: the write-then-rename every output here goes through.

pub mod error;
pub mod export;
pub mod gsd;
pub mod replay;
pub mod run_file;

use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` through `path.partial` and a rename, so a reader never finds half a
/// file under the final name; on failure the partial file is removed and the error names `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let mut partial = path.as_os_str().to_owned();
    partial.push(".partial");
    let partial = PathBuf::from(partial);
    std::fs::write(&partial, bytes)
        .and_then(|()| std::fs::rename(&partial, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&partial);
            format!("{}: cannot write: {e}", path.display())
        })
}
