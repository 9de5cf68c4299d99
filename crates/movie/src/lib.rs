//! Runs in time. A [`Clip`] holds one run as frames to draw (bots, links, walls, objects, in cm
//! and s), built by the command line from a recorded or re-simulated run; this crate turns clips
//! into pixels ([`raster`]), movies ([`movie`]: H.264 in MP4 through [`mp4`], or GIF through
//! [`gif`]) and a self-contained HTML page that plays them in a browser ([`viewer`]). It knows
//! nothing of the engine or the files, so a movie and the viewer show the same thing
//! (`docs/movies.md`).

pub mod clip;
pub mod gif;
pub mod movie;
pub mod mp4;
pub mod raster;
#[cfg(test)]
mod test_clip;
pub mod viewer;

pub use clip::{Bounds, Chain, Clip, Object};
pub use movie::{Format, Timeline, Written};
pub use raster::{Colour, Follow, Look};
pub use viewer::Page;
