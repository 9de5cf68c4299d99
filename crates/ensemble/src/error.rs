//! The one error type of this crate, [`Error`], and the problems it groups.
//!
//! Why typed: a caller (the CLI, analysis, baseline) may want to tell a sweep-file mistake
//! from a lock held by another sweep or a stale block file, without parsing a message. Every
//! variant carries the fields its message names, and the message is built only in `Display`,
//! one line naming the file and what is wrong (and what is allowed).

use crate::store::LOCK;
use crate::sweep::{EditError, MAX_SEEDS};
use linkbots_h5::H5Error;
use linkbots_message::one_line;
use linkbots_scene::SceneError;
use std::fmt;
use std::path::PathBuf;

/// An ensemble error: one line for the user, naming the file and what is wrong.
#[derive(Debug)]
pub enum Error {
    /// A field of a sweep file is missing, of the wrong type, out of range or inconsistent.
    Sweep {
        /// The sweep file, as shown.
        file: String,
        /// The field (`seeds`, `events.touch_distance`, `grid.linkbot.0.theta_c`, ...).
        field: String,
        /// What is wrong, with what is allowed.
        problem: String,
    },
    /// A sweep file is not TOML.
    SweepSyntax {
        /// The sweep file, as shown.
        file: String,
        /// The parser's reason (boxed to keep the error small).
        source: Box<toml::de::Error>,
    },
    /// A parameter path of a sweep file cannot be set in the scene document.
    Edit {
        /// The sweep file, as shown.
        file: String,
        /// The sweep key or `parameter PATH` whose edit failed.
        field: String,
        /// Why the document editor refused it (boxed: it is the largest payload, and every
        /// `Result` of this crate and its callers carries the error's size).
        source: Box<EditError>,
    },
    /// The scene file a sweep names cannot be read.
    SceneUnreadable {
        /// The sweep file, as shown.
        file: String,
        /// The scene file it names.
        scene_file: PathBuf,
        /// The I/O reason.
        source: std::io::Error,
    },
    /// The scene file a sweep names is not TOML.
    SceneSyntax {
        /// The scene file.
        scene_file: PathBuf,
        /// The parser's reason (boxed to keep the error small).
        source: Box<toml::de::Error>,
    },
    /// The scene, unedited, is rejected by the scene reader.
    Scene(SceneError),
    /// The scene with the sweep-wide integrator settings (`duration`, `dt`, `record_every`)
    /// is rejected by the scene reader.
    Settings {
        /// The sweep file, as shown.
        file: String,
        /// The settings given, comma-separated.
        keys: String,
        /// The scene reader's reason (boxed to keep the error small).
        source: Box<SceneError>,
    },
    /// The scene with a parameter value, or a whole point, applied is rejected by the scene
    /// reader.
    Rejected {
        /// The sweep file, as shown.
        file: String,
        /// `parameter PATH = VALUE` or `point I (PATH = VALUE, ...)`.
        field: String,
        /// The scene reader's reason (boxed to keep the error small).
        source: Box<SceneError>,
    },
    /// `--seeds` is out of range.
    Seeds {
        /// The count given.
        given: u64,
    },
    /// `--shard I/N` is not a shard.
    Shard {
        /// `I`.
        index: usize,
        /// `N`.
        count: usize,
    },
    /// The caller asked the run to stop ([`crate::Options::cancel`]) before every block was
    /// done; the blocks written stay on disk and the next run resumes after them.
    Cancelled {
        /// The output directory.
        dir: PathBuf,
        /// Blocks written before the stop.
        blocks_written: usize,
        /// Blocks of the run left to do.
        blocks_left: usize,
    },
    /// The rayon thread pool cannot be started.
    Threads {
        /// The thread count asked for (`None`: all cores).
        threads: Option<usize>,
        /// Rayon's reason.
        source: rayon::ThreadPoolBuildError,
    },
    /// A file or directory cannot be read or created.
    Io {
        /// The file or directory.
        path: PathBuf,
        /// What was attempted, as the message says it (`cannot read sweep file`).
        action: &'static str,
        /// The I/O reason.
        source: std::io::Error,
    },
    /// The sweep's outputs would not fit the free space of the output directory.
    Disk {
        /// The output directory.
        dir: PathBuf,
        /// Estimated bytes the pending runs write ([`crate::exec::estimate_bytes`]).
        need: u64,
        /// Free bytes there.
        free: u64,
    },
    /// Another process writes this output directory: it holds `dir/.writer.lock`.
    Busy {
        /// The output directory.
        dir: PathBuf,
    },
    /// The lock of an output directory is unreadable, corrupt or belongs to another sweep.
    Lock {
        /// The output directory (the lock is `dir/sweep.lock`).
        dir: PathBuf,
        /// What is wrong with it (boxed, like [`Error::File`]'s, so that every `Result` of
        /// this crate and of the crates wrapping its error stays small).
        problem: Box<LockProblem>,
    },
    /// A block or point file cannot be read back, or does not match its sweep or the schema.
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong with it (boxed to keep the error small).
        problem: Box<FileProblem>,
    },
    /// A block or point file already on disk is unusable, so the run stops rather than
    /// overwrite or ignore it; the message says which file to delete.
    Stale {
        /// The point.
        point: usize,
        /// Which file of the point, and what deleting it does.
        which: StaleFile,
        /// Why the file is unusable.
        source: Box<Error>,
    },
    /// A point cannot be merged because block files are missing (shards not yet run).
    MissingBlocks {
        /// The point.
        point: usize,
        /// Blocks per point.
        blocks: usize,
        /// The missing block files.
        missing: Vec<PathBuf>,
    },
    /// A point has no blocks to merge.
    NoBlocks {
        /// The point.
        point: usize,
    },
    /// Writing a block or point file failed.
    Write(Box<H5Error>),
}

/// What is wrong with the lock `sweep.lock` of an output directory.
#[derive(Debug)]
pub enum LockProblem {
    /// The lock exists but cannot be read.
    Read(std::io::Error),
    /// There is no readable lock where `merge` needs one: probably not an output directory.
    NotOutputDir(std::io::Error),
    /// The lock cannot be written.
    Write(std::io::Error),
    /// The lock is not TOML.
    NotToml,
    /// The lock has no `fingerprint`.
    NoFingerprint,
    /// The lock lacks `sweep_path` or `seeds` (needed by `merge`).
    NoSweep,
    /// The directory holds the results of another sweep.
    OtherSweep {
        /// The fingerprint in the lock.
        found: String,
        /// The fingerprint of this sweep.
        this: String,
        /// This sweep's file.
        sweep_file: PathBuf,
    },
    /// The sweep file named in the lock (or its scene) changed since the runs were made.
    Changed {
        /// The sweep file named in the lock.
        sweep_file: String,
        /// Its fingerprint now.
        now: String,
        /// The fingerprint in the lock.
        locked: String,
    },
}

/// What is wrong with a block or point file being read back.
#[derive(Debug)]
pub enum FileProblem {
    /// The file cannot be opened (while resuming or merging a sweep).
    Open(Box<H5Error>),
    /// The file is not readable as HDF5 (reading a point file on its own).
    NotHdf5(Box<H5Error>),
    /// The file was written by another sweep.
    OtherSweep {
        /// The fingerprint in the file.
        found: String,
        /// The fingerprint of this sweep.
        expected: String,
    },
    /// The file has no `sweep_fingerprint` attribute.
    NoFingerprint,
    /// A point file lacks a root attribute every point file has.
    NoAttribute {
        /// The attribute.
        name: String,
    },
    /// The file is not a merged point file (`kind` is not `"point"`).
    Kind {
        /// The `kind` found.
        found: String,
    },
    /// A dataset cannot be read.
    Dataset {
        /// The dataset path, without the leading `/`.
        dataset: String,
        /// The reader's reason.
        source: Box<H5Error>,
    },
    /// The `point` group (the point's swept values) cannot be read.
    Swept(Box<H5Error>),
    /// A dataset's shape differs from the schema's for the sizes of the sweep or file.
    Shape {
        /// The dataset path, without the leading `/`.
        dataset: String,
        /// The shape found.
        found: Vec<usize>,
        /// The schema's shape.
        expected: Vec<usize>,
    },
    /// A dataset that gives a point file's sizes has an impossible shape.
    Layout {
        /// The dataset path, without the leading `/`.
        dataset: String,
        /// The shape found.
        found: Vec<usize>,
        /// The shape allowed, with its free sizes named (`[runs, chains, walls]`).
        expected: String,
    },
    /// `/centre/value` does not fit `/time`.
    CentreShape {
        /// The shape of `/centre/value`.
        found: Vec<usize>,
        /// The frames in `/time`.
        frames: usize,
    },
    /// `/centre/value` has no chains.
    NoChains,
}

/// Which already-written file of a point is unusable, which says what deleting it does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StaleFile {
    /// The point file (found while starting a run or merge).
    Point,
    /// A block file found while starting a run: deleting it reruns the block.
    Block(usize),
    /// A block file found while merging: deleting it and rerunning recomputes the block.
    MergedBlock(usize),
}

/// A scene error without its line number: the line would refer to the re-serialised document,
/// not to anything the user wrote.
fn scene_msg(e: &SceneError) -> String {
    format!("{}: {}: {}", e.file, e.field, e.message)
}

/// One line per message, whatever the sweep quoted: a control character in a key, a value or a
/// path (a newline in `scene = "..."`) is shown escaped.
impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", one_line(Raw(self)))
    }
}

/// An [`Error`]'s message as written, before [`one_line`].
struct Raw<'a>(&'a Error);

impl fmt::Display for Raw<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Error::Sweep {
                file,
                field,
                problem,
            } => write!(f, "{file}: {field}: {problem}"),
            Error::SweepSyntax { file, source } => {
                write!(f, "{file}: (syntax): {}", source.message())
            }
            Error::Edit {
                file,
                field,
                source,
            } => write!(f, "{file}: {field}: {source}"),
            Error::SceneUnreadable {
                file,
                scene_file,
                source,
            } => write!(
                f,
                "{file}: scene: cannot read scene file {}: {source}",
                scene_file.display()
            ),
            Error::SceneSyntax { scene_file, source } => write!(
                f,
                "{}: (syntax): {}",
                scene_file.display(),
                source.message()
            ),
            Error::Scene(e) => write!(f, "{e}"),
            Error::Settings { file, keys, source } => {
                write!(f, "{file}: {keys}: {}", scene_msg(source))
            }
            Error::Rejected {
                file,
                field,
                source,
            } => write!(
                f,
                "{file}: {field}: rejected by the scene: {}",
                scene_msg(source)
            ),
            Error::Seeds { given } => write!(
                f,
                "--seeds {given} is out of range; allowed: integers in [1, {MAX_SEEDS}]"
            ),
            Error::Shard { index, count } => write!(
                f,
                "--shard {index}/{count}: allowed: I/N with N >= 1 and 0 <= I < N"
            ),
            Error::Cancelled {
                dir,
                blocks_written,
                blocks_left,
            } => write!(
                f,
                "{}: stopped on request after {blocks_written} block(s), {blocks_left} left; run again to resume (finished blocks are kept)",
                dir.display()
            ),
            Error::Threads { threads, source } => {
                write!(f, "cannot start {threads:?} threads: {source}")
            }
            Error::Io {
                path,
                action,
                source,
            } => write!(f, "{}: {action}: {source}", path.display()),
            Error::Disk { dir, need, free } => write!(
                f,
                "{}: the runs still to do write about {:.1} MiB of point and block files, but only {:.1} MiB is free there; free space or choose another --out (nothing was run; finished points are kept)",
                dir.display(),
                *need as f64 / 1048576.0,
                *free as f64 / 1048576.0
            ),
            Error::Busy { dir } => write!(
                f,
                "{}: another linkbots process is writing this directory (it holds {}): wait for it to finish or stop it, then run again; finished blocks are kept",
                dir.display(),
                dir.join(crate::store::WRITER).display()
            ),
            Error::Lock { dir, problem } => {
                let lock = dir.join(LOCK);
                let lock = lock.display();
                match problem.as_ref() {
                    LockProblem::Read(e) => write!(f, "{lock}: cannot read: {e}"),
                    LockProblem::NotOutputDir(e) => write!(
                        f,
                        "{lock}: cannot read ({e}); is {} an ensemble output directory?",
                        dir.display()
                    ),
                    LockProblem::Write(e) => write!(f, "{lock}: cannot write the lock file: {e}"),
                    LockProblem::NotToml => write!(
                        f,
                        "{lock}: corrupt lock file (not TOML); delete it and run again (every finished block and point file is checked against the sweep's own fingerprint)"
                    ),
                    LockProblem::NoFingerprint => write!(
                        f,
                        "{lock}: corrupt lock file (no fingerprint); delete it and run again (every finished block and point file is checked against the sweep's own fingerprint)"
                    ),
                    LockProblem::NoSweep => {
                        write!(f, "{lock}: corrupt lock file (needs sweep_path and seeds)")
                    }
                    LockProblem::OtherSweep {
                        found,
                        this,
                        sweep_file,
                    } => write!(
                        f,
                        "{}: refusing to mix results: the directory holds sweep {found} ({lock}), this is sweep {this} ({}); use another --out or delete the directory",
                        dir.display(),
                        sweep_file.display()
                    ),
                    LockProblem::Changed {
                        sweep_file,
                        now,
                        locked,
                    } => write!(
                        f,
                        "{lock}: the sweep file {sweep_file} (or its scene) changed since the runs were made (fingerprint {now} now, {locked} in the lock); restore it to merge"
                    ),
                }
            }
            Error::File { path, problem } => {
                write!(f, "{}: ", path.display())?;
                match problem.as_ref() {
                    FileProblem::Open(e) => write!(f, "cannot open ({e})"),
                    FileProblem::NotHdf5(e) => write!(f, "cannot read as HDF5 ({e})"),
                    FileProblem::OtherSweep { found, expected } => write!(
                        f,
                        "written by a different sweep (fingerprint {found}, this sweep {expected})"
                    ),
                    FileProblem::NoFingerprint => {
                        write!(f, "no sweep_fingerprint attribute: not an ensemble file")
                    }
                    FileProblem::NoAttribute { name } => write!(
                        f,
                        "no `{name}` attribute: not an ensemble point file (written by `linkbots ensemble`)"
                    ),
                    FileProblem::Kind { found } => write!(
                        f,
                        "kind = {found:?}: expected a merged point file (\"point\")"
                    ),
                    FileProblem::Dataset { dataset, source } => {
                        write!(f, "dataset /{dataset}: {source}")
                    }
                    FileProblem::Swept(source) => {
                        write!(f, "group /point (the swept values): {source}")
                    }
                    FileProblem::Shape {
                        dataset,
                        found,
                        expected,
                    } => write!(
                        f,
                        "dataset /{dataset} has shape {found:?}, expected {expected:?} (truncated or inconsistent file)"
                    ),
                    FileProblem::Layout {
                        dataset,
                        found,
                        expected,
                    } => write!(
                        f,
                        "dataset /{dataset} has shape {found:?}, expected {expected}"
                    ),
                    FileProblem::CentreShape { found, frames } => write!(
                        f,
                        "dataset /centre/value has shape {found:?} with {frames} frames in /time; expected [runs, frames, chains, 3]"
                    ),
                    FileProblem::NoChains => {
                        write!(f, "dataset /centre/value has no chains: nothing to analyse")
                    }
                }
            }
            Error::Stale {
                point,
                which,
                source,
            } => match which {
                StaleFile::Point => write!(
                    f,
                    "{source}; the point file is not used: delete it to recompute point {point}"
                ),
                StaleFile::Block(b) => write!(
                    f,
                    "{source}; the block file is not used: delete it to rerun block {b} of point {point}"
                ),
                StaleFile::MergedBlock(b) => write!(
                    f,
                    "{source}; the block file is not used: delete it and rerun to recompute block {b} of point {point}"
                ),
            },
            Error::MissingBlocks {
                point,
                blocks,
                missing,
            } => {
                let shown: Vec<String> = missing.iter().map(|m| m.display().to_string()).collect();
                write!(
                    f,
                    "point {point}: {} of {blocks} block files missing (run the remaining shards first): {}",
                    missing.len(),
                    shown.join(", ")
                )
            }
            Error::NoBlocks { point } => write!(f, "point {point}: no blocks"),
            // A write that failed (a full disk, a read-only directory) left nothing under its
            // name: say so, and what to do.
            Error::Write(e) => write!(
                f,
                "{e}; nothing half-written was kept: free space (or make the directory writable) and run again, finished blocks are kept"
            ),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::SweepSyntax { source, .. } | Error::SceneSyntax { source, .. } => {
                Some(source.as_ref())
            }
            Error::Edit { source, .. } => Some(source.as_ref()),
            Error::SceneUnreadable { source, .. } | Error::Io { source, .. } => Some(source),
            Error::Scene(source) => Some(source),
            Error::Settings { source, .. } | Error::Rejected { source, .. } => {
                Some(source.as_ref())
            }
            Error::Threads { source, .. } => Some(source),
            Error::Lock { problem, .. } => match problem.as_ref() {
                LockProblem::Read(e) | LockProblem::NotOutputDir(e) | LockProblem::Write(e) => {
                    Some(e)
                }
                _ => None,
            },
            Error::File { problem, .. } => match problem.as_ref() {
                FileProblem::Open(e)
                | FileProblem::NotHdf5(e)
                | FileProblem::Swept(e)
                | FileProblem::Dataset { source: e, .. } => Some(e.as_ref()),
                _ => None,
            },
            Error::Stale { source, .. } => Some(source.as_ref()),
            Error::Write(e) => Some(e.as_ref()),
            Error::Sweep { .. }
            | Error::Seeds { .. }
            | Error::Shard { .. }
            | Error::Cancelled { .. }
            | Error::MissingBlocks { .. }
            | Error::Busy { .. }
            | Error::Disk { .. }
            | Error::NoBlocks { .. } => None,
        }
    }
}
