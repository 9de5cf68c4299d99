//! linkbots-sim: the link-bot engine.
//!
//! A [`Scene`] (validated, internal units) compiles into a [`Plan`]: the list of effect kernels
//! the scene needs and every derived constant. A [`Batch`] holds the structure-of-arrays state of
//! several replicas of one plan, which step together in SIMD lanes. [`run_batch`] runs a batch to
//! the end and records decimated [`Track`]s. The crate does no I/O: scene files, HDF5 and the
//! command line live in other crates.
//!
//! The model is specified in `docs/model.md`; every parameter, unit, default and range is in
//! [`params::PARAMS`].

// SoA kernels index several parallel arrays with one loop variable; iterator chains over four
// zipped slices would hide the lane structure the vectoriser needs.
#![allow(clippy::needless_range_loop)]

pub mod batch;
pub mod contacts;
pub mod dispatch;
pub mod geometry;
pub mod kernels;
pub mod math;
pub mod params;
pub mod plan;
pub mod rng;
pub mod run;
pub mod scene;
pub mod standard;
pub mod topology;

pub use batch::{Batch, Failure, InitError, check_initial_overlap};
pub use plan::{Kernel, Plan, StabilityLimit};
pub use rng::LANES;
pub use run::{Track, run_batch, run_one};
pub use scene::{LinkbotSpec, Scene, Scheme};

/// The engine's version, recorded in every output file.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
