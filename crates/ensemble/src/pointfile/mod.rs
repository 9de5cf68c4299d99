//! The point-file schema, in one place: the record layout and dataset table ([`layout`]), the
//! writer ([`write`]) and the readers ([`read`]) of block and point files. The ensemble runner
//! writes through it, and the analysis and figures read through it; `docs/data-format.md`
//! ("Ensembles") describes the same table for people.

pub mod layout;
pub mod read;
pub mod write;

pub use layout::{
    DatasetSpec, Dims, Kind, NEVER, Records, STATUS_INIT_FAILED, STATUS_LINK_BROKEN,
    STATUS_NONFINITE, STATUS_OK, datasets,
};
pub use read::{PointFile, read_point, read_records};
pub use write::{FORMAT_VERSION, file_spec};
