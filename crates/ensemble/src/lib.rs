//! linkbots-ensemble: thousand-seed sweeps of a scene, in SIMD lanes and rayon threads, written
//! as one self-describing HDF5 file per sweep point; safe to kill, resumable, shardable.
//!
//! - [`sweep`]: the sweep file (scene, parameter grid or point list, seeds, what to record) and
//!   its resolution into validated scenes, one per point.
//! - [`record`]: running one block of seeds of a point and recording centre tracks, object
//!   tracks, full tracks of the first seeds, run status and events.
//! - [`pointfile`]: the schema of block and point files, their writer and their readers.
//! - [`store`]: where files live in an ensemble directory, and the lock.
//! - [`exec`]: the work list, threads, shards, resume and merge.
//! - [`slurm`]: cluster settings, the job-array script, splitting shards into arrays.
//! - [`probe`]: the code version of ensemble results, from the engine's output on a fixed
//!   probe set of scenes rather than from source bytes.
//! - [`status`]: which points and blocks of a directory are done, being written or missing.
//!
//! The crate prints nothing: progress goes to a callback, errors come back as [`Error`] with a
//! message naming the file, the field and what is allowed.

mod error;
pub mod exec;
pub mod pointfile;
pub mod probe;
pub mod record;
pub mod slurm;
pub mod status;
pub mod store;
pub mod sweep;

pub use error::{Error, FileProblem, LockProblem, StaleFile};
pub use exec::{FailedRun, Options, Progress, Summary, merge, run};
pub use sweep::{BLOCK, Sweep, load};
