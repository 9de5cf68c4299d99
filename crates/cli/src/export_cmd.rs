//! `linkbots export RUN.h5|DIR [--point P --seed K] --format gsd|xyz|csv --out FILE`: its
//! arguments and what it prints; the formats are `linkbots_formats::export`.

use linkbots_formats::export::{Format, export};
use std::path::PathBuf;

/// Arguments of `linkbots export`.
#[derive(clap::Args)]
pub struct ExportArgs {
    /// A `linkbots simulate` run file, or an ensemble directory (then --point and --seed).
    pub input: PathBuf,
    /// Point index (ensemble directory only).
    #[arg(long)]
    pub point: Option<usize>,
    /// Seed index within the point, 0-based (ensemble directory only); a seed beyond the
    /// point's full tracks is simulated again, bit-identically.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Simulate the run again even where the point file has its full tracks.
    #[arg(long)]
    pub resimulate: bool,
    /// Output format: gsd (HOOMD schema), xyz (extended XYZ) or csv.
    #[arg(long, value_enum)]
    pub format: FormatArg,
    /// Output file (written atomically).
    #[arg(long)]
    pub out: PathBuf,
}

/// An export format.
#[derive(Clone, Copy, PartialEq, Eq, Debug, clap::ValueEnum)]
pub enum FormatArg {
    /// GSD 2.1 file layer, `hoomd` schema 1.4 (HOOMD-blue's format; MDAnalysis reads it too).
    Gsd,
    /// Extended XYZ (ASE's reference reader, and most others).
    Xyz,
    /// One row per particle and frame, the columns of `inspect --csv`.
    Csv,
}

/// Runs the command.
pub fn run(a: ExportArgs) -> Result<(), String> {
    let format = match a.format {
        FormatArg::Gsd => Format::Gsd,
        FormatArg::Xyz => Format::Xyz,
        FormatArg::Csv => Format::Csv,
    };
    let e = export(&a.input, a.point, a.seed, a.resimulate, format, &a.out)?;
    println!(
        "wrote {} ({} frames, {} bots, {} objects)",
        a.out.display(),
        e.frames,
        e.bots,
        e.objects
    );
    if e.frames < e.run_frames {
        println!(
            "note: the run failed: its last {} of {} frames are not finite and were not written",
            e.run_frames - e.frames,
            e.run_frames
        );
    }
    Ok(())
}
