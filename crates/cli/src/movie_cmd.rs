//! `linkbots movie` and `linkbots view`: their arguments; the work is `linkbots_study::movie`.

use linkbots_study::movie as lib;
use std::path::PathBuf;

/// Which runs to show: a run file, or seeds of a point of an ensemble directory.
#[derive(clap::Args, Clone)]
pub struct Runs {
    /// A run file (`linkbots simulate`) or an ensemble directory (point-NNNN.h5 files).
    pub input: PathBuf,
    /// Point index (ensemble directories).
    #[arg(long)]
    pub point: Option<usize>,
    /// Seed index within the point; repeat for several runs side by side (default 0).
    #[arg(long = "seed")]
    pub seeds: Vec<u64>,
    /// Simulate the runs again even where the file has their full tracks.
    #[arg(long)]
    pub resimulate: bool,
}

/// How bots are coloured.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum ColourArg {
    /// One colour per chain.
    Chain,
    /// Hue from the heading.
    Heading,
}

impl From<ColourArg> for linkbots_movie::Colour {
    fn from(c: ColourArg) -> linkbots_movie::Colour {
        match c {
            ColourArg::Chain => linkbots_movie::Colour::ByChain,
            ColourArg::Heading => linkbots_movie::Colour::ByHeading,
        }
    }
}

/// Arguments of `linkbots movie`.
#[derive(clap::Args)]
pub struct MovieArgs {
    #[command(flatten)]
    pub runs: Runs,
    /// Output file: `.mp4` (H.264) or `.gif`.
    #[arg(long)]
    pub out: PathBuf,
    /// Video frames per second.
    #[arg(long, default_value_t = 25)]
    pub fps: u32,
    /// Simulated seconds per video second.
    #[arg(long, default_value_t = 2.0)]
    pub speed: f64,
    /// First simulated second shown.
    #[arg(long, default_value_t = 0.0)]
    pub start: f64,
    /// Simulated seconds shown (default: to the end).
    #[arg(long)]
    pub length: Option<f64>,
    /// Picture width in pixels (even).
    #[arg(long, default_value_t = 960)]
    pub width: u32,
    /// Picture height in pixels (even; default: from the tile grid at 4:3 tiles).
    #[arg(long)]
    pub height: Option<u32>,
    /// Leave out the centre bots' trails.
    #[arg(long)]
    pub no_trails: bool,
    /// Bot colours.
    #[arg(long, value_enum, default_value_t = ColourArg::Chain)]
    pub colour: ColourArg,
    /// Camera: follow the chains with a window this wide (cm); 0 shows the whole run. Default:
    /// follow only a run that wanders beyond four times its chains' size.
    #[arg(long)]
    pub window: Option<f64>,
}

/// Arguments of `linkbots view`.
#[derive(clap::Args)]
pub struct ViewArgs {
    #[command(flatten)]
    pub runs: Runs,
    /// Output HTML file.
    #[arg(long)]
    pub out: PathBuf,
    /// Canvas width of each run (pixels).
    #[arg(long, default_value_t = 480)]
    pub width: u32,
    /// Canvas height of each run (pixels).
    #[arg(long, default_value_t = 360)]
    pub height: u32,
    /// Most frames kept per run (every k-th frame beyond it).
    #[arg(long, default_value_t = 2000)]
    pub max_frames: usize,
}

impl From<Runs> for lib::Runs {
    fn from(a: Runs) -> Self {
        lib::Runs {
            input: a.input,
            point: a.point,
            seeds: a.seeds,
            resimulate: a.resimulate,
        }
    }
}

impl From<MovieArgs> for lib::MovieArgs {
    fn from(a: MovieArgs) -> Self {
        lib::MovieArgs {
            runs: a.runs.into(),
            out: a.out,
            fps: a.fps,
            speed: a.speed,
            start: a.start,
            length: a.length,
            width: a.width,
            height: a.height,
            no_trails: a.no_trails,
            colour: a.colour.into(),
            window: a.window,
        }
    }
}

impl From<ViewArgs> for lib::ViewArgs {
    fn from(a: ViewArgs) -> Self {
        lib::ViewArgs {
            runs: a.runs.into(),
            out: a.out,
            width: a.width,
            height: a.height,
            max_frames: a.max_frames,
        }
    }
}

/// Runs `linkbots movie`.
pub fn movie(a: MovieArgs) -> Result<(), String> {
    lib::movie(&a.into())
}

/// Runs `linkbots view`.
pub fn view(a: ViewArgs) -> Result<(), String> {
    lib::view(&a.into())
}
