//! Slurm: [`reproduce`] queues the stale stage graph and reconciles it, [`ensemble`] writes and
//! submits one sweep's job array, [`jobs`] talks to `sbatch`, `squeue`, `sacct` and `scancel`.

pub mod ensemble;
pub mod jobs;
pub mod reproduce;
