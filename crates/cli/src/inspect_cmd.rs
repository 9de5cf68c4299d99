//! `linkbots inspect DIR --point P --seed K`: its arguments; the sheet is
//! `linkbots_study::inspect`.

use linkbots_study::inspect as lib;
use std::path::PathBuf;

/// Arguments of `linkbots inspect`.
#[derive(clap::Args)]
pub struct InspectArgs {
    /// Ensemble directory (point-NNNN.h5 files).
    pub dir: PathBuf,
    /// Point index.
    #[arg(long)]
    pub point: usize,
    /// Seed index within the point (0-based).
    #[arg(long)]
    pub seed: u64,
    /// Output PNG (an SVG is written beside it); default DIR/inspect/point-P-seed-K.png.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Chain snapshots drawn in the plane.
    #[arg(long, default_value_t = 6)]
    pub snapshots: usize,
    /// Simulate the run again even where the file has its full tracks.
    #[arg(long)]
    pub resimulate: bool,
    /// Also write every bot at every frame as CSV (frame, time_s, bot, chain, x_cm, y_cm,
    /// heading_rad).
    #[arg(long)]
    pub csv: Option<PathBuf>,
}

impl From<InspectArgs> for lib::InspectArgs {
    fn from(a: InspectArgs) -> Self {
        lib::InspectArgs {
            dir: a.dir,
            point: a.point,
            seed: a.seed,
            out: a.out,
            snapshots: a.snapshots,
            resimulate: a.resimulate,
            csv: a.csv,
        }
    }
}

/// Runs the command.
pub fn run(a: InspectArgs) -> Result<(), String> {
    lib::run(&a.into())
}
