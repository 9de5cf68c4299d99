//! linkbots-sim: the link-bot engine.
//!
//! A [`Scene`] (validated, internal units) compiles into a [`Plan`]: the list of effect kernels
//! the scene needs, in the order the step runs them, and every derived constant. A [`Batch`]
//! holds the structure-of-arrays state of several replicas of one plan, which step together in
//! SIMD lanes. [`run_batch`] runs a batch to the end and records decimated [`Track`]s. The crate
//! does no I/O: scene files, HDF5 and the command line live in other crates.
//!
//! The engine is layered, each module using only those below it:
//!
//! - the scene and its parameters (`params`, `scene`), geometry, chain topology, the plan;
//! - `state`: positions, headings, object poses, failures; `forces`: what force kernels write;
//!   `noise`, `neighbours`: this step's normals and the steric pair list;
//! - kernels: force kernels (`forces`) take the state read-only and write forces; the motion
//!   kernels (`motion`) and the projections (`rigid`, `contacts`, `objects`, `walls`, `crest`)
//!   are the only ones handed the state mutably;
//! - `step`: the step sequence over the plan's kernels; `dispatch`: its loop compiled per SIMD
//!   instruction set; `init`: initial conditions; `batch`, `run`: the public faces.
//!
//! The model is specified in `docs/model.md`; every parameter, unit, default and range is in
//! [`params::PARAMS`].

// SoA kernels index several parallel arrays with one loop variable; iterator chains over four
// zipped slices would hide the lane structure the vectoriser needs.
#![allow(clippy::needless_range_loop)]

pub mod batch;
pub(crate) mod contacts;
pub(crate) mod crest;
pub mod dispatch;
pub(crate) mod forces;
pub mod geometry;
pub(crate) mod init;
pub(crate) mod math;
pub(crate) mod motion;
pub(crate) mod neighbours;
pub(crate) mod noise;
pub(crate) mod objects;
pub mod params;
pub mod plan;
pub(crate) mod rigid;
pub(crate) mod rng;
pub(crate) mod run;
pub mod scene;
pub mod standard;
pub(crate) mod state;
pub(crate) mod step;
#[cfg(test)]
mod testing;
pub mod topology;
pub(crate) mod walls;

pub use batch::{Batch, Failure};
pub use init::{InitError, check_initial_overlap};
pub use plan::{Kernel, KernelKind, Plan, StabilityLimit};
pub use rng::LANES;
pub use run::{Track, run_batch, run_one};
pub use scene::{ClosingWalls, Increments, LinkbotSpec, Scene, Scheme};

/// The engine's version, recorded in every output file.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
