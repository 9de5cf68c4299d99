//! linkbots-study: everything a `linkbots` command does beyond parsing its arguments, for the
//! commands that run the study rather than one library call.
//!
//! - [`kinds`]: the pipeline's stage kinds (ensemble, accuracy, analyze, figure, index, claims,
//!   movie, design): what each runs, and the code version each records in the lock (build.rs
//!   hashes the crates behind each kind; ensembles take the engine probe's version), and
//!   `linkbots reproduce` on the local executor (`linkbots_pipeline`).
//! - [`slurm`]: the Slurm executor of `reproduce` and `ensemble slurm`/`status`.
//! - [`ensemble`]: `ensemble run` and `merge`, and the runner every ensemble stage uses.
//! - [`claims`], [`design`], [`movie`], [`accuracy`]: those stages and their commands.
//! - [`inspect`]: the contact sheet of one run; [`audit`]: solid bodies checked on recorded
//!   tracks; [`labels`]: the labelled set against the classifiers; [`bench`]: the engine's rate
//!   on the standard scenes.
//!
//! The functions take plain option structs (no command-line types), so they are called the same
//! way from the binary, from a stage and from tests. They print the progress and summary lines
//! the commands have always printed (stderr and stdout).

pub mod accuracy;
pub mod audit;
pub mod bench;
pub mod claims;
pub mod design;
pub mod ensemble;
pub mod inspect;
pub mod kinds;
pub mod labels;
pub mod movie;
pub mod slurm;
