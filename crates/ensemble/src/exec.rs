//! Running a sweep: the (point, block) work list, shards, rayon, resume, merge.
//!
//! Run identity: seed index k of every point uses the engine stream `(base_seed, k)`, so
//! points share their random numbers (common random numbers: differences between points are
//! not blurred by different noise). Block b of a point holds seed indices `8b..8b+8`; blocks
//! are the unit of parallelism (rayon), of sharding and of kill-safety.

use crate::pointfile::{Dims, Records, STATUS_OK, file_spec, read_records};
use crate::record::{BlockJob, CrossLine, plan_point, run_block};
use crate::store::{
    LOCK, block_path, claim, parts_dir, point_path, remove_lock_partials, remove_partial,
};
use crate::sweep::Sweep;
use crate::{Error, sweep};
use linkbots_sim::Plan;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// How to run.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// Run only shard `I` of `N`: the work items whose global index is `I mod N`.
    pub shard: Option<(usize, usize)>,
}

/// Where a run is, for progress displays.
#[derive(Debug, Clone)]
pub struct Progress {
    /// Runs finished by this invocation.
    pub runs_done: u64,
    /// Runs this invocation has to do.
    pub runs_total: u64,
    /// Bot-steps simulated by this invocation.
    pub bot_steps: u64,
    /// Time since the runs started.
    pub elapsed: Duration,
}

/// A run that did not finish cleanly.
#[derive(Debug, Clone, PartialEq)]
pub struct FailedRun {
    /// Sweep point.
    pub point: usize,
    /// Seed index.
    pub seed_index: i64,
    /// Status code (see [`crate::record`]).
    pub status: i64,
    /// Step of the first non-finite value (0 for an initial-condition failure).
    pub step: i64,
    /// First offending bot (-1 when unknown).
    pub bot: i64,
}

/// What an invocation did.
#[derive(Debug, Clone)]
pub struct Summary {
    /// Runs found finished on disk and skipped.
    pub runs_skipped: u64,
    /// Runs done now.
    pub runs_done: u64,
    /// Bot-steps simulated now.
    pub bot_steps: u64,
    /// Wall time of the runs.
    pub elapsed: Duration,
    /// Failed runs among those done now.
    pub failed: Vec<FailedRun>,
    /// Point files written now.
    pub points_written: Vec<PathBuf>,
    /// `.partial` leftovers of killed writers that were removed.
    pub partials_removed: usize,
}

/// A point compiled for running.
struct PointJob {
    plan: Plan,
    lines: Vec<CrossLine>,
    dims: Dims,
}

fn jobs(sweep: &Sweep) -> Vec<PointJob> {
    sweep
        .points
        .iter()
        .map(|p| {
            let (plan, lines) = plan_point(p);
            let dims = Dims::of(&plan, lines.len());
            PointJob { plan, lines, dims }
        })
        .collect()
}

/// Full-track rows in a file holding `seeds`.
fn full_rows(sweep: &Sweep, seeds: &[u64]) -> usize {
    seeds.iter().filter(|&&k| k < sweep.full_tracks).count()
}

/// Checks a finished point file; `Ok(true)` if it exists and is valid.
fn point_done(sweep: &Sweep, dir: &Path, p: usize, job: &PointJob) -> Result<bool, Error> {
    let path = point_path(dir, p);
    if !path.exists() {
        return Ok(false);
    }
    let all: Vec<u64> = (0..sweep.seeds).collect();
    read_records(
        &path,
        &sweep.fingerprint(),
        &job.dims,
        all.len(),
        full_rows(sweep, &all),
    )
    .map(|_| true)
    .map_err(|e| {
        Error::new(format!(
            "{e}; the point file is not used: delete it to recompute point {p}"
        ))
    })
}

/// Runs a sweep into `dir` (or the shard `opts.shard` of it), skipping everything already on
/// disk. Without a shard, complete points are merged into their point files at the end.
pub fn run(
    sweep: &Sweep,
    dir: &Path,
    opts: &Options,
    on_progress: &(dyn Fn(&Progress) + Sync),
) -> Result<Summary, Error> {
    if let Some((i, n)) = opts.shard
        && (n == 0 || i >= n)
    {
        return Err(Error::new(format!(
            "--shard {i}/{n}: allowed: I/N with N >= 1 and 0 <= I < N"
        )));
    }
    claim(dir, sweep)?;
    let fp = sweep.fingerprint();
    let jobs = jobs(sweep);
    let nb = sweep.blocks_per_point();
    let mut partials = 0usize;
    if opts.shard.is_none() {
        remove_lock_partials(dir);
    }
    let mut pending: Vec<(usize, usize)> = Vec::new();
    let mut skipped = 0u64;
    for (p, job) in jobs.iter().enumerate() {
        if opts.shard.is_none() && remove_partial(&point_path(dir, p)) {
            partials += 1;
        }
        if point_done(sweep, dir, p, job)? {
            skipped += sweep.seeds;
            continue;
        }
        for b in 0..nb {
            let global = p * nb + b;
            if let Some((i, n)) = opts.shard
                && global % n != i
            {
                continue;
            }
            let path = block_path(dir, p, b);
            if remove_partial(&path) {
                partials += 1;
            }
            let seeds = sweep.block_seeds(b);
            if path.exists() {
                read_records(&path, &fp, &job.dims, seeds.len(), full_rows(sweep, &seeds))
                    .map_err(|e| {
                        Error::new(format!(
                            "{e}; the block file is not used: delete it to rerun block {b} of point {p}"
                        ))
                    })?;
                skipped += seeds.len() as u64;
            } else {
                pending.push((p, b));
            }
        }
    }
    let runs_total: u64 = pending
        .iter()
        .map(|&(_, b)| sweep.block_seeds(b).len() as u64)
        .sum();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads.unwrap_or(0))
        .build()
        .map_err(|e| Error::new(format!("cannot start {:?} threads: {e}", opts.threads)))?;
    let done = AtomicU64::new(0);
    let work = AtomicU64::new(0);
    let t0 = Instant::now();
    let failed = std::sync::Mutex::new(Vec::new());
    let result: Result<(), Error> = pool.install(|| {
        pending.par_iter().try_for_each(|&(p, b)| {
            let job = &jobs[p];
            let point = &sweep.points[p];
            let seeds = sweep.block_seeds(b);
            let bj = BlockJob {
                plan: &job.plan,
                lines: &job.lines,
                events: &sweep.events,
                dims: &job.dims,
                full_tracks: sweep.full_tracks,
            };
            let (rec, w) = run_block(&bj, sweep.base_seed, &seeds);
            let path = block_path(dir, p, b);
            let pd = parts_dir(dir, p);
            std::fs::create_dir_all(&pd)
                .map_err(|e| Error::new(format!("{}: cannot create: {e}", pd.display())))?;
            let spec = file_spec(sweep, point, &job.plan, &job.dims, &rec, Some(b));
            linkbots_h5::write_atomic(&path, &spec).map_err(|e| Error::new(e.to_string()))?;
            let fails: Vec<FailedRun> = (0..rec.status.len())
                .filter(|&l| rec.status[l] != STATUS_OK)
                .map(|l| FailedRun {
                    point: p,
                    seed_index: rec.seed_index[l],
                    status: rec.status[l],
                    step: rec.failure_step[l],
                    bot: rec.failure_bot[l],
                })
                .collect();
            if !fails.is_empty()
                && let Ok(mut f) = failed.lock()
            {
                f.extend(fails);
            }
            let d = done.fetch_add(seeds.len() as u64, Ordering::Relaxed) + seeds.len() as u64;
            let w = work.fetch_add(w, Ordering::Relaxed) + w;
            on_progress(&Progress {
                runs_done: d,
                runs_total,
                bot_steps: w,
                elapsed: t0.elapsed(),
            });
            Ok(())
        })
    });
    let elapsed = t0.elapsed();
    result?;
    let mut failed = failed.into_inner().unwrap_or_default();
    failed.sort_by_key(|f| (f.point, f.seed_index));
    let mut points_written = Vec::new();
    if opts.shard.is_none() {
        for (p, job) in jobs.iter().enumerate() {
            if !point_path(dir, p).exists() {
                points_written.push(merge_point(sweep, dir, p, job)?);
            }
        }
        let _ = std::fs::remove_dir(dir.join("parts"));
    }
    Ok(Summary {
        runs_skipped: skipped,
        runs_done: done.load(Ordering::Relaxed),
        bot_steps: work.load(Ordering::Relaxed),
        elapsed,
        failed,
        points_written,
        partials_removed: partials,
    })
}

/// Merges the block files of point `p` into its point file and removes them.
fn merge_point(sweep: &Sweep, dir: &Path, p: usize, job: &PointJob) -> Result<PathBuf, Error> {
    let fp = sweep.fingerprint();
    let nb = sweep.blocks_per_point();
    let missing: Vec<String> = (0..nb)
        .map(|b| block_path(dir, p, b))
        .filter(|f| !f.exists())
        .map(|f| f.display().to_string())
        .collect();
    if !missing.is_empty() {
        return Err(Error::new(format!(
            "point {p}: {} of {nb} block files missing (run the remaining shards first): {}",
            missing.len(),
            missing.join(", ")
        )));
    }
    let mut all: Option<Records> = None;
    for b in 0..nb {
        let seeds = sweep.block_seeds(b);
        let rec = read_records(
            &block_path(dir, p, b),
            &fp,
            &job.dims,
            seeds.len(),
            full_rows(sweep, &seeds),
        )
        .map_err(|e| {
            Error::new(format!(
                "{e}; the block file is not used: delete it and rerun to recompute block {b} of point {p}"
            ))
        })?;
        match &mut all {
            None => all = Some(rec),
            Some(a) => a.append(rec),
        }
    }
    let Some(rec) = all else {
        return Err(Error::new(format!("point {p}: no blocks")));
    };
    let out = point_path(dir, p);
    let spec = file_spec(sweep, &sweep.points[p], &job.plan, &job.dims, &rec, None);
    linkbots_h5::write_atomic(&out, &spec).map_err(|e| Error::new(e.to_string()))?;
    let _ = std::fs::remove_dir_all(parts_dir(dir, p));
    Ok(out)
}

/// `linkbots ensemble merge DIR`: reloads the sweep named in `DIR/sweep.lock` (with its seed
/// count), checks it is still the same sweep, and merges every point whose point file is
/// missing. Returns the point files written.
pub fn merge(dir: &Path) -> Result<Vec<PathBuf>, Error> {
    let lock = dir.join(LOCK);
    let text = std::fs::read_to_string(&lock).map_err(|e| {
        Error::new(format!(
            "{}: cannot read ({e}); is {} an ensemble output directory?",
            lock.display(),
            dir.display()
        ))
    })?;
    let t: toml::Table = text
        .parse()
        .map_err(|_| Error::new(format!("{}: corrupt lock file (not TOML)", lock.display())))?;
    let (Some(toml::Value::String(path)), Some(toml::Value::Integer(seeds))) =
        (t.get("sweep_path"), t.get("seeds"))
    else {
        return Err(Error::new(format!(
            "{}: corrupt lock file (needs sweep_path and seeds)",
            lock.display()
        )));
    };
    let sweep = sweep::load(Path::new(path), Some(*seeds as u64))?;
    let want = crate::store::lock_fingerprint(dir)?.unwrap_or_default();
    if sweep.fingerprint() != want {
        return Err(Error::new(format!(
            "{}: the sweep file {path} (or its scene) changed since the runs were made (fingerprint {} now, {want} in the lock); restore it to merge",
            lock.display(),
            sweep.fingerprint()
        )));
    }
    let jobs = jobs(&sweep);
    remove_lock_partials(dir);
    let mut written = Vec::new();
    for (p, job) in jobs.iter().enumerate() {
        remove_partial(&point_path(dir, p));
        if point_done(&sweep, dir, p, job)? {
            continue;
        }
        written.push(merge_point(&sweep, dir, p, job)?);
    }
    let _ = std::fs::remove_dir(dir.join("parts"));
    Ok(written)
}
