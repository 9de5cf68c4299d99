//! Running a sweep: the (point, block) work list, shards, rayon, resume, merge.
//!
//! Run identity: seed index k of every point uses the engine stream `(base_seed, k)`, so
//! points share their random numbers (common random numbers: differences between points are
//! not blurred by different noise). Block b of a point holds seed indices `8b..8b+8`; blocks
//! are the unit of parallelism (rayon), of sharding and of kill-safety.

use crate::pointfile::{Dims, Records, STATUS_OK, datasets, file_spec, read_records};
use crate::record::{BlockJob, CrossLine, plan_point, run_block};
use crate::store::{
    LOCK, block_path, claim, lock_err, parts_dir, point_path, remove_lock_partials, remove_partial,
};
use crate::sweep::Sweep;
use crate::{Error, LockProblem, StaleFile, sweep};
use linkbots_sim::Plan;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// How to run.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// Run only shard `I` of `N`: the work items whose global index is `I mod N`.
    pub shard: Option<(usize, usize)>,
    /// The `created` attribute of every file written, instead of the time of writing: the
    /// engine probe ([`crate::probe`]) fixes it so its files' bytes depend on the code alone.
    pub created: Option<String>,
    /// Set to `true` (from any thread) to stop: blocks not yet started are skipped, blocks in
    /// flight finish and are written, and the run returns [`Error::Cancelled`]. The Python
    /// bindings set it on Ctrl-C; what was written resumes like a killed run's.
    pub cancel: Option<Arc<AtomicBool>>,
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
    /// Blocks computed and written now (with `blocks_skipped`, how a resumed or resubmitted
    /// shard proves it recomputed nothing that was finished).
    pub blocks_run: usize,
    /// Blocks of this invocation's work list found finished on disk (in block or point files).
    pub blocks_skipped: usize,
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

/// `e` (reading a file of point `p` back) as the reason that file is not used.
fn stale(point: usize, which: StaleFile, e: Error) -> Error {
    Error::Stale {
        point,
        which,
        source: Box::new(e),
    }
}

/// The bytes the pending blocks will write, estimated as their datasets' raw size (8 bytes a
/// value). A whole run: each point with a pending block once (its point file), plus the blocks
/// of the largest point (they are on disk beside its point file until the merge removes them);
/// a shard (`shard`): its own blocks only (the merge job writes the point files). Metadata (about 100 KB a file, mostly the scene and sweep
/// text) is left out and deflate takes some back, so it is an estimate, not a bound
/// (`docs/performance.md`, "Resource limits", compares it with the files written).
pub fn estimate_bytes(
    sweep: &Sweep,
    dims: &[Dims],
    pending: &[(usize, usize)],
    shard: bool,
) -> u64 {
    let raw = |d: &Dims, runs: usize, full: usize| -> u64 {
        datasets(d, runs, full)
            .iter()
            .map(|s| 8 * s.shape.iter().product::<usize>() as u64)
            .sum()
    };
    if shard {
        // A shard writes only its own blocks; the merge job writes the point files later.
        return pending
            .iter()
            .map(|&(p, b)| {
                let seeds = sweep.block_seeds(b);
                raw(&dims[p], seeds.len(), full_rows(sweep, &seeds))
            })
            .sum();
    }
    let mut points: Vec<usize> = pending.iter().map(|&(p, _)| p).collect();
    points.dedup();
    let all: Vec<u64> = (0..sweep.seeds).collect();
    let per_point: Vec<u64> = points
        .iter()
        .map(|&p| raw(&dims[p], sweep.seeds as usize, full_rows(sweep, &all)))
        .collect();
    per_point.iter().sum::<u64>() + per_point.iter().copied().max().unwrap_or(0)
}

/// [`estimate_bytes`] of a whole sweep from nothing: every point's file, plus the largest
/// point's blocks.
pub fn estimate_sweep(sweep: &Sweep) -> u64 {
    let dims: Vec<Dims> = jobs(sweep).into_iter().map(|j| j.dims).collect();
    let all: Vec<(usize, usize)> = (0..sweep.points.len())
        .flat_map(|p| (0..sweep.blocks_per_point()).map(move |b| (p, b)))
        .collect();
    estimate_bytes(sweep, &dims, &all, false)
}

/// Free bytes on the file system of `dir`, from `df` (std has no `statvfs`, and the compiled
/// `rustix` lacks its `fs` feature, which would rebuild polars' dependents); `None` where `df`
/// cannot say.
fn free_bytes(dir: &Path) -> Option<u64> {
    let o = std::process::Command::new("df")
        .args(["-Pk", "--"])
        .arg(dir)
        .output()
        .ok()?;
    let text = String::from_utf8_lossy(&o.stdout);
    // Read from the right: a file system's name may hold spaces; "Available" is the field
    // before the capacity ("NN%").
    let fields: Vec<&str> = text.lines().nth(1)?.split_whitespace().collect();
    let cap = fields.iter().rposition(|f| f.ends_with('%'))?;
    let kib: u64 = fields.get(cap.checked_sub(1)?)?.parse().ok()?;
    Some(kib * 1024)
}

/// Refuses a run whose outputs would not fit the free space of `dir`, before any run starts.
fn check_disk(
    sweep: &Sweep,
    dir: &Path,
    jobs: &[PointJob],
    pending: &[(usize, usize)],
    shard: bool,
) -> Result<(), Error> {
    if pending.is_empty() {
        return Ok(());
    }
    let dims: Vec<Dims> = jobs.iter().map(|j| j.dims.clone()).collect();
    let need = estimate_bytes(sweep, &dims, pending, shard);
    match free_bytes(dir) {
        Some(free) if free < need => Err(Error::Disk {
            dir: dir.to_path_buf(),
            need,
            free,
        }),
        _ => Ok(()),
    }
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
    .map_err(|e| stale(p, StaleFile::Point, e))
}

/// Runs a sweep into `dir` (or the shard `opts.shard` of it), skipping everything already on
/// disk. Without a shard, every point is merged into its point file once its blocks are written.
pub fn run(
    sweep: &Sweep,
    dir: &Path,
    opts: &Options,
    on_progress: &(dyn Fn(&Progress) + Sync),
) -> Result<Summary, Error> {
    if let Some((i, n)) = opts.shard
        && (n == 0 || i >= n)
    {
        return Err(Error::Shard { index: i, count: n });
    }
    let _writer = crate::store::hold(dir, opts.shard.is_some())?;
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
    let mut blocks_skipped = 0usize;
    for (p, job) in jobs.iter().enumerate() {
        if opts.shard.is_none() && remove_partial(&point_path(dir, p)) {
            partials += 1;
        }
        if point_done(sweep, dir, p, job)? {
            skipped += sweep.seeds;
            blocks_skipped += match opts.shard {
                Some((i, n)) => (0..nb).filter(|b| (p * nb + b) % n == i).count(),
                None => nb,
            };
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
                    .map_err(|e| stale(p, StaleFile::Block(b), e))?;
                skipped += seeds.len() as u64;
                blocks_skipped += 1;
            } else {
                pending.push((p, b));
            }
        }
    }
    let runs_total: u64 = pending
        .iter()
        .map(|&(_, b)| sweep.block_seeds(b).len() as u64)
        .sum();
    // Without a shard a point is merged as soon as its last block is written, by the thread
    // that wrote it: the merges run on every thread while other points still run, and the
    // block files on disk at any time are those of the points in flight, which is why a local
    // run writes its blocks uncompressed (a shard's blocks wait for the merge job and stay
    // compressed). Merging reads the blocks back in order, so the point file is the same
    // bytes whichever thread merges it, whenever.
    let local = opts.shard.is_none();
    check_disk(sweep, dir, &jobs, &pending, !local)?;
    let left: Vec<AtomicUsize> = (0..jobs.len()).map(|_| AtomicUsize::new(0)).collect();
    for &(p, _) in &pending {
        left[p].fetch_add(1, Ordering::Relaxed);
    }
    let merged = std::sync::Mutex::new(Vec::new());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads.unwrap_or(0))
        .build()
        .map_err(|source| Error::Threads {
            threads: opts.threads,
            source,
        })?;
    let done = AtomicU64::new(0);
    let work = AtomicU64::new(0);
    let written = AtomicUsize::new(0);
    let t0 = Instant::now();
    let failed = std::sync::Mutex::new(Vec::new());
    let result: Result<(), Error> = pool.install(|| {
        pending.par_iter().try_for_each(|&(p, b)| {
            if opts
                .cancel
                .as_ref()
                .is_some_and(|c| c.load(Ordering::Relaxed))
            {
                return Err(Error::Cancelled {
                    dir: dir.to_path_buf(),
                    blocks_written: written.load(Ordering::Relaxed),
                    blocks_left: pending.len() - written.load(Ordering::Relaxed),
                });
            }
            let job = &jobs[p];
            let point = &sweep.points[p];
            let seeds = sweep.block_seeds(b);
            let bj = BlockJob {
                plan: &job.plan,
                lines: &job.lines,
                events: &sweep.events,
                dims: &job.dims,
                full_tracks: sweep.full_tracks,
                inject: sweep
                    .inject_failure
                    .map(|i| (i.seed_index, i.frame(job.plan.dt, job.dims.every))),
            };
            let (rec, w) = run_block(&bj, sweep.base_seed, &seeds);
            let path = block_path(dir, p, b);
            let pd = parts_dir(dir, p);
            std::fs::create_dir_all(&pd).map_err(|source| Error::Io {
                path: pd.clone(),
                action: "cannot create",
                source,
            })?;
            let mut spec = file_spec(sweep, point, &job.plan, &job.dims, &rec, Some(b));
            stamp(&mut spec, opts);
            if local {
                for d in &mut spec.datasets {
                    d.compress = false;
                }
            }
            linkbots_h5::write_atomic(&path, &spec).map_err(|e| Error::Write(Box::new(e)))?;
            written.fetch_add(1, Ordering::Relaxed);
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
            if local && left[p].fetch_sub(1, Ordering::AcqRel) == 1 {
                let out = merge_point(sweep, dir, p, job, opts)?;
                if let Ok(mut m) = merged.lock() {
                    m.push(out);
                }
            }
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
    let mut points_written = merged.into_inner().unwrap_or_default();
    if local {
        // Points whose blocks were all on disk already (an interrupted run's).
        for (p, job) in jobs.iter().enumerate() {
            if !point_path(dir, p).exists() {
                points_written.push(merge_point(sweep, dir, p, job, opts)?);
            }
        }
        points_written.sort();
        let _ = std::fs::remove_dir(dir.join("parts"));
    }
    Ok(Summary {
        runs_skipped: skipped,
        runs_done: done.load(Ordering::Relaxed),
        blocks_run: pending.len(),
        blocks_skipped,
        bot_steps: work.load(Ordering::Relaxed),
        elapsed,
        failed,
        points_written,
        partials_removed: partials,
    })
}

/// Sets the `created` attribute of `spec` to `opts.created`, where given.
fn stamp(spec: &mut linkbots_h5::FileSpec, opts: &Options) {
    if let Some(c) = &opts.created {
        for (k, v) in &mut spec.root_attrs {
            if k == "created" {
                *v = linkbots_h5::Attr::Str(c.clone());
            }
        }
    }
}

/// Merges the block files of point `p` into its point file and removes them.
fn merge_point(
    sweep: &Sweep,
    dir: &Path,
    p: usize,
    job: &PointJob,
    opts: &Options,
) -> Result<PathBuf, Error> {
    let fp = sweep.fingerprint();
    let nb = sweep.blocks_per_point();
    let missing: Vec<PathBuf> = (0..nb)
        .map(|b| block_path(dir, p, b))
        .filter(|f| !f.exists())
        .collect();
    if !missing.is_empty() {
        return Err(Error::MissingBlocks {
            point: p,
            blocks: nb,
            missing,
        });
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
        .map_err(|e| stale(p, StaleFile::MergedBlock(b), e))?;
        match &mut all {
            None => all = Some(rec),
            Some(a) => a.append(rec),
        }
    }
    let Some(rec) = all else {
        return Err(Error::NoBlocks { point: p });
    };
    let out = point_path(dir, p);
    let mut spec = file_spec(sweep, &sweep.points[p], &job.plan, &job.dims, &rec, None);
    stamp(&mut spec, opts);
    linkbots_h5::write_atomic(&out, &spec).map_err(|e| Error::Write(Box::new(e)))?;
    let _ = std::fs::remove_dir_all(parts_dir(dir, p));
    Ok(out)
}

/// `linkbots ensemble merge DIR`: reloads the sweep named in `DIR/sweep.lock` (with its seed
/// count), checks it is still the same sweep, and merges every point whose point file is
/// missing. Returns the point files written.
pub fn merge(dir: &Path) -> Result<Vec<PathBuf>, Error> {
    let lock = dir.join(LOCK);
    let text =
        std::fs::read_to_string(&lock).map_err(|e| lock_err(dir, LockProblem::NotOutputDir(e)))?;
    let _writer = crate::store::hold(dir, false)?;
    let t: toml::Table = text
        .parse()
        .map_err(|_| lock_err(dir, LockProblem::NotToml))?;
    let (Some(toml::Value::String(path)), Some(toml::Value::Integer(seeds))) =
        (t.get("sweep_path"), t.get("seeds"))
    else {
        return Err(lock_err(dir, LockProblem::NoSweep));
    };
    let sweep = sweep::load(Path::new(path), Some(*seeds as u64))?;
    let want = crate::store::lock_fingerprint(dir)?.unwrap_or_default();
    if sweep.fingerprint() != want {
        return Err(lock_err(
            dir,
            LockProblem::Changed {
                sweep_file: path.clone(),
                now: sweep.fingerprint(),
                locked: want,
            },
        ));
    }
    let jobs = jobs(&sweep);
    remove_lock_partials(dir);
    let mut written = Vec::new();
    for (p, job) in jobs.iter().enumerate() {
        remove_partial(&point_path(dir, p));
        if point_done(&sweep, dir, p, job)? {
            continue;
        }
        written.push(merge_point(&sweep, dir, p, job, &Options::default())?);
    }
    let _ = std::fs::remove_dir(dir.join("parts"));
    Ok(written)
}
