//! `linkbots-tables`: the analysis tables' one schema and their one reader.
//!
//! - [`schema`]: every column of every analysis table, defined once with its type, unit and
//!   meaning; the docs' tables are generated from it and claims, figures and design goals check
//!   the names they use against it when they are loaded.
//! - [`table`]: a table file (CSV or its Parquet twin) read by polars into typed columns,
//!   checked against the schema: no reader parses a cell again.
//!
//! A small crate on purpose: the claims, the figures and the design goals read tables without
//! pulling in the engine, the HDF5 layer or the linear algebra the analysis needs to write them.

pub mod schema;
pub mod table;

pub use table::{Cell, Error, Table};
