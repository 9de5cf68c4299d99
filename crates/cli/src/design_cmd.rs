//! `linkbots design`: its arguments; the work is `linkbots_study::design`.

use clap::Args;
use std::path::PathBuf;

/// `linkbots design`.
#[derive(Args)]
pub struct DesignArgs {
    /// Goal file (pipelines/designs/*.toml).
    goal: PathBuf,
    /// Bot-steps the search and the certification may spend together (e.g. 2e10).
    #[arg(long)]
    budget: f64,
    /// Output directory: design.md, designs.csv, certified.csv, design.png/svg, batches/.
    #[arg(long)]
    out: PathBuf,
    /// Worker threads (default: all cores); the result does not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// The classifiers' error model, for certifying corrected class probabilities (default
    /// data/labels/error-model.csv when it exists).
    #[arg(long)]
    error_model: Option<PathBuf>,
    /// Also run every design at this many seeds (the reference grid) and compare.
    #[arg(long)]
    grid: Option<u64>,
}

/// `linkbots design GOAL --budget N --out DIR`.
pub fn run(a: DesignArgs) -> Result<(), String> {
    linkbots_study::design::run(
        &a.goal,
        a.budget,
        &a.out,
        a.threads,
        a.error_model.as_deref(),
        a.grid,
    )
}
