//! `linkbots reproduce`'s executor arguments; the stage kinds and executors are
//! `linkbots_study::kinds` and `linkbots_study::slurm::reproduce`.

use clap::{Args, ValueEnum};
use linkbots_study::slurm::reproduce as lib;
use std::path::PathBuf;

/// Where `reproduce` runs stages.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ExecutorArg {
    /// Here, in this process.
    Local,
    /// Queued on a Slurm cluster; call again to reconcile.
    Slurm,
}

/// The executor options of `linkbots reproduce`.
#[derive(Args)]
pub struct ClusterArgs {
    /// Where stages run: here (default), or queued on a Slurm cluster; a later call with
    /// --executor slurm reports progress, records finished stages and resubmits failed ones
    /// (docs/slurm.md).
    #[arg(long, value_enum, default_value = "local")]
    executor: ExecutorArg,
    /// Cluster settings for --executor slurm (default: slurm.toml beside the manifest when it
    /// exists, else the cluster's defaults).
    #[arg(long, value_name = "FILE")]
    cluster: Option<PathBuf>,
    /// Run one stage as a cluster job and write its completion record (used by the jobs that
    /// --executor slurm queues).
    #[arg(long, hide = true, value_name = "STAGE")]
    stage_job: Option<String>,
    /// With --stage-job: run shard I/N of the ensemble stage only.
    #[arg(long, hide = true, requires = "stage_job")]
    shard: Option<String>,
    /// With --stage-job: threads of the shard.
    #[arg(long, hide = true, requires = "stage_job")]
    threads: Option<usize>,
}

impl From<ClusterArgs> for lib::ClusterArgs {
    fn from(a: ClusterArgs) -> Self {
        lib::ClusterArgs {
            executor: match a.executor {
                ExecutorArg::Local => lib::Executor::Local,
                ExecutorArg::Slurm => lib::Executor::Slurm,
            },
            cluster: a.cluster,
            stage_job: a.stage_job,
            shard: a.shard,
            threads: a.threads,
        }
    }
}
