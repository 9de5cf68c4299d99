//! `linkbots ensemble`: its subcommands and arguments; the work is `linkbots_study::ensemble`
//! (run, merge, estimate) and `linkbots_study::slurm::ensemble` (slurm, status).

use clap::{Args, Subcommand};
use linkbots_study::ensemble;
use linkbots_study::slurm::ensemble as slurm;
use std::path::PathBuf;

/// `linkbots ensemble [run] SWEEP --out DIR ...`, `slurm`, `merge`.
#[derive(Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct EnsembleArgs {
    #[command(subcommand)]
    cmd: Option<EnsembleCmd>,
    /// Sweep file (TOML); same as `linkbots ensemble run SWEEP ...`.
    sweep: Option<PathBuf>,
    #[command(flatten)]
    opts: RunOpts,
}

#[derive(Subcommand)]
enum EnsembleCmd {
    /// Run every (point, seed) of a sweep (or one shard of them) into DIR; resumes where a
    /// previous run stopped.
    Run {
        /// Sweep file (TOML).
        sweep: PathBuf,
        #[command(flatten)]
        opts: RunOpts,
    },
    /// Write a Slurm job-array script (DIR/ensemble.sbatch) that runs the sweep as N shards;
    /// with --submit, also submit the shards that still have blocks to do and a merge job that
    /// waits for them (run it again to resubmit what failed).
    Slurm {
        /// Sweep file (TOML).
        sweep: PathBuf,
        /// Number of shards (array tasks).
        #[arg(long, default_value_t = 16)]
        shards: usize,
        /// Output directory of the ensemble.
        #[arg(long)]
        out: PathBuf,
        /// Threads (CPUs) per array task (default: `threads` of the cluster file, else 1).
        #[arg(long)]
        threads: Option<usize>,
        /// Seeds per point (overrides the sweep file).
        #[arg(long)]
        seeds: Option<u64>,
        /// Cluster settings (partition, account, time, threads; docs/slurm.md).
        #[arg(long, value_name = "FILE")]
        cluster: Option<PathBuf>,
        /// Submit with sbatch: the unfinished shards as arrays, then a merge job
        /// (--dependency=afterok); prints the job ids.
        #[arg(long)]
        submit: bool,
    },
    /// Merge the block files of finished shards in DIR into point files.
    Merge {
        /// Output directory of the ensemble.
        dir: PathBuf,
    },
    /// The disk a sweep's point files take, estimated before running it (the estimate `run`
    /// checks against the free space of its output directory).
    Estimate {
        /// Sweep file (TOML).
        sweep: PathBuf,
        /// Seeds per point (overrides the sweep file).
        #[arg(long)]
        seeds: Option<u64>,
    },
    /// Points and blocks done, being written and missing in DIR; with a submission, which
    /// array tasks are queued, running or failed, and the command that resubmits.
    Status {
        /// Output directory of the ensemble.
        dir: PathBuf,
    },
}

#[derive(Args, Clone)]
struct RunOpts {
    /// Output directory: one point-NNNN.h5 per sweep point.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Seeds per point (overrides the sweep file).
    #[arg(long)]
    seeds: Option<u64>,
    /// Run only shard I of N (I/N, 0-based): a deterministic slice of the (point, block) list.
    #[arg(long)]
    shard: Option<String>,
}

/// Dispatches the ensemble subcommands.
pub fn run(a: EnsembleArgs) -> Result<(), String> {
    match a.cmd {
        Some(EnsembleCmd::Run { sweep, opts }) => ensemble::run_sweep(&sweep, &opts.into()),
        Some(EnsembleCmd::Slurm {
            sweep,
            shards,
            out,
            threads,
            seeds,
            cluster,
            submit,
        }) => slurm::slurm(&slurm::SlurmArgs {
            sweep: &sweep,
            shards,
            out: &out,
            threads,
            seeds,
            cluster: cluster.as_deref(),
            submit,
        }),
        Some(EnsembleCmd::Status { dir }) => slurm::status(&dir),
        Some(EnsembleCmd::Estimate { sweep, seeds }) => {
            println!("{}", ensemble::estimate(&sweep, seeds)?);
            Ok(())
        }
        Some(EnsembleCmd::Merge { dir }) => ensemble::merge(&dir),
        None => match a.sweep {
            Some(sweep) => ensemble::run_sweep(&sweep, &a.opts.into()),
            None => Err(
                "ensemble: give a sweep file (linkbots ensemble [run] SWEEP.toml --out DIR), or one of: run, slurm, merge, status, estimate"
                    .into(),
            ),
        },
    }
}

impl From<RunOpts> for ensemble::RunOptions {
    fn from(o: RunOpts) -> Self {
        ensemble::RunOptions {
            out: o.out,
            threads: o.threads,
            seeds: o.seeds,
            shard: o.shard,
        }
    }
}
