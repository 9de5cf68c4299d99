//! The on-disk layout of an ensemble directory: where block and point files live, and the lock
//! (see `docs/data-format.md`, "Ensembles"; what is inside a file is [`crate::pointfile`]).
//!
//! `hdf5-pure` writes whole files only, so kill-safety comes from granularity: every finished
//! block is its own small atomic file, and a point file is written (atomically) only by merging
//! the complete set of its block files. A point file is therefore always the same function of
//! the same block files, whichever process, thread count or shard produced them: that is what
//! makes outputs bit-identical across `--threads`, resumes and shards.

use crate::pointfile::{Dims, datasets};
use crate::sweep::Sweep;
use crate::{Error, LockProblem};
use std::path::{Path, PathBuf};
use toml::Value;

/// The lock file that ties a directory to one sweep.
pub const LOCK: &str = "sweep.lock";

/// `DIR/point-NNNN.h5`.
pub fn point_path(dir: &Path, p: usize) -> PathBuf {
    dir.join(format!("point-{p:04}.h5"))
}

/// `DIR/parts/point-NNNN`.
pub fn parts_dir(dir: &Path, p: usize) -> PathBuf {
    dir.join("parts").join(format!("point-{p:04}"))
}

/// `DIR/parts/point-NNNN/block-BBBB.h5`.
pub fn block_path(dir: &Path, p: usize, b: usize) -> PathBuf {
    parts_dir(dir, p).join(format!("block-{b:04}.h5"))
}

/// Every dataset path of a point file (for tests and tools that compare files).
pub fn dataset_paths(sweep: &Sweep, p: usize) -> Vec<String> {
    let Some(point) = sweep.points.get(p) else {
        return Vec::new();
    };
    let (plan, lines) = crate::record::plan_point(point);
    let d = Dims::of(&plan, lines.len());
    let full = sweep.full_tracks.min(sweep.seeds) as usize;
    datasets(&d, sweep.seeds as usize, full)
        .into_iter()
        .map(|s| s.path)
        .collect()
}

/// The lock text: the fingerprint and a readable list of the resolved points.
pub fn lock_text(sweep: &Sweep) -> String {
    let mut t = String::new();
    t.push_str("# linkbots ensemble: this directory belongs to one sweep (do not edit).\n");
    t.push_str(&format!("fingerprint = \"{}\"\n", sweep.fingerprint()));
    t.push_str(&format!(
        "sweep_file = {}\n",
        Value::String(sweep.file.display().to_string())
    ));
    // Absolute, so `linkbots ensemble merge DIR` finds the sweep from any working directory.
    let abs = std::fs::canonicalize(&sweep.file).unwrap_or_else(|_| sweep.file.clone());
    t.push_str(&format!(
        "sweep_path = {}\n",
        Value::String(abs.display().to_string())
    ));
    t.push_str(&format!(
        "seeds = {}\nbase_seed = {}\n",
        sweep.seeds, sweep.base_seed
    ));
    t.push_str(&format!(
        "points = {}\nblocks_per_point = {}\n",
        sweep.points.len(),
        sweep.blocks_per_point()
    ));
    for p in &sweep.points {
        let vals: Vec<String> = p.values.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        t.push_str(&format!("# point {:04}: {}\n", p.index, vals.join(", ")));
    }
    t
}

/// A problem with the lock of `dir`.
pub(crate) fn lock_err(dir: &Path, problem: LockProblem) -> Error {
    Error::Lock {
        dir: dir.to_path_buf(),
        problem: Box::new(problem),
    }
}

/// The fingerprint recorded in an existing lock, if any.
pub fn lock_fingerprint(dir: &Path) -> Result<Option<String>, Error> {
    let path = dir.join(LOCK);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(lock_err(dir, LockProblem::Read(e))),
    };
    let t: toml::Table = text
        .parse()
        .map_err(|_| lock_err(dir, LockProblem::NotToml))?;
    match t.get("fingerprint") {
        Some(Value::String(f)) => Ok(Some(f.clone())),
        _ => Err(lock_err(dir, LockProblem::NoFingerprint)),
    }
}

/// The file a writer of an output directory holds a lock (flock) on while it writes.
pub const WRITER: &str = ".writer.lock";

/// Takes the writer lock of `dir` (creating `dir`): shared for a shard (the tasks of one Slurm
/// array write disjoint blocks side by side), exclusive for a whole run or a merge, which
/// remove leftovers and merge blocks that another writer could be writing. Held for as long as
/// the returned file lives; the kernel releases it when the process ends, however it ends
/// (SIGKILL included), so it never goes stale. `None` where no lock can be had and none is
/// needed: a file system without `flock` (Lustre mounted without it), or a directory this
/// process cannot write at all (then any write fails on its own, naming its file).
pub fn hold(dir: &Path, shared: bool) -> Result<Option<std::fs::File>, Error> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.to_path_buf(),
        action: "cannot create output directory",
        source,
    })?;
    let path = dir.join(WRITER);
    // Read and write: on NFS, Linux emulates flock with byte-range locks, whose shared kind
    // needs a descriptor open for reading.
    let file = match std::fs::OpenOptions::new()
        .create(true)
        .read(true)
        .write(true)
        .truncate(false)
        .open(&path)
    {
        Ok(f) => f,
        Err(e)
            if matches!(
                e.kind(),
                std::io::ErrorKind::PermissionDenied | std::io::ErrorKind::ReadOnlyFilesystem
            ) =>
        {
            return Ok(None);
        }
        Err(source) => {
            return Err(Error::Io {
                path,
                action: "cannot open the writer lock",
                source,
            });
        }
    };
    let got = if shared {
        file.try_lock_shared()
    } else {
        file.try_lock()
    };
    match got {
        Ok(()) => Ok(Some(file)),
        Err(std::fs::TryLockError::WouldBlock) => Err(Error::Busy {
            dir: dir.to_path_buf(),
        }),
        Err(std::fs::TryLockError::Error(e)) if no_locks(&e) => Ok(None),
        Err(std::fs::TryLockError::Error(source)) => Err(Error::Io {
            path,
            action: "cannot take the writer lock",
            source,
        }),
    }
}

/// Whether a lock error means "this file system has no locks" (Lustre without its `flock`
/// mount option, NFSv3 without a reachable lock daemon): then the run goes on unlocked, as
/// before locks existed, rather than being refused.
pub fn no_locks(e: &std::io::Error) -> bool {
    // ENOLCK 37, ENOSYS 38, EOPNOTSUPP 95 on Linux.
    e.kind() == std::io::ErrorKind::Unsupported || matches!(e.raw_os_error(), Some(37 | 38 | 95))
}

/// Creates `dir` and its lock, or checks that an existing lock belongs to this sweep.
pub fn claim(dir: &Path, sweep: &Sweep) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.to_path_buf(),
        action: "cannot create output directory",
        source,
    })?;
    let fp = sweep.fingerprint();
    match lock_fingerprint(dir)? {
        Some(f) if f == fp => return Ok(()),
        Some(f) => {
            return Err(lock_err(
                dir,
                LockProblem::OtherSweep {
                    found: f,
                    this: fp,
                    sweep_file: sweep.file.clone(),
                },
            ));
        }
        None => {}
    }
    // Written under a per-process name and renamed, so concurrent shards never see half a lock.
    let tmp = dir.join(format!("{LOCK}.{}.partial", std::process::id()));
    let path = dir.join(LOCK);
    std::fs::write(&tmp, lock_text(sweep))
        .and_then(|()| std::fs::rename(&tmp, &path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            lock_err(dir, LockProblem::Write(e))
        })
}

/// Removes the `.partial` leftover of a killed writer of `path`; returns whether there was one.
///
/// Only a file's own writer could be writing it, and each block belongs to exactly one shard,
/// so a shard removes only the leftovers of its own files (never those of a concurrent shard).
pub fn remove_partial(path: &Path) -> bool {
    let mut name = path.as_os_str().to_owned();
    name.push(".partial");
    std::fs::remove_file(PathBuf::from(name)).is_ok()
}

/// Removes stale `sweep.lock.<pid>.partial` files (a killed process between write and rename).
pub fn remove_lock_partials(dir: &Path) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let n = e.file_name();
        let n = n.to_string_lossy();
        if n.starts_with(LOCK) && n.ends_with(".partial") {
            let _ = std::fs::remove_file(e.path());
        }
    }
}
