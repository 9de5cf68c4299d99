//! `linkbots ensemble run` and `merge`, and the runner every ensemble stage uses
//! ([`run_loaded`]): the sweep run with progress on stderr and a summary; the Slurm subcommands
//! (`slurm`, `status`) are in [`crate::slurm::ensemble`].

use linkbots_ensemble::{Options, Progress, Sweep};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Options of `linkbots ensemble run`.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Output directory: one point-NNNN.h5 per sweep point.
    pub out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    pub threads: Option<usize>,
    /// Seeds per point (overrides the sweep file).
    pub seeds: Option<u64>,
    /// Run only shard I of N ("I/N", 0-based): a deterministic slice of the (point, block) list.
    pub shard: Option<String>,
}

/// `linkbots ensemble merge DIR`: merges the block files of finished shards into point files.
pub fn merge(dir: &Path) -> Result<(), String> {
    let written = linkbots_ensemble::merge(dir).map_err(|e| e.to_string())?;
    println!(
        "merged {} point file(s) in {}",
        written.len(),
        dir.display()
    );
    Ok(())
}

/// `linkbots ensemble estimate SWEEP [--seeds N]`: the disk its point files take, the
/// estimate `run` checks against the free space before it starts (the datasets' raw bytes;
/// `docs/performance.md`, "Resource limits", compares it with files written).
pub fn estimate(sweep: &Path, seeds: Option<u64>) -> Result<String, String> {
    let s = load(sweep, seeds)?;
    let bytes = linkbots_ensemble::exec::estimate_sweep(&s);
    Ok(format!(
        "{}: {} point(s) x {} seed(s): about {:.1} MiB of point files (the datasets' raw size; the largest point's blocks counted twice, as they wait beside its point file until the merge)",
        sweep.display(),
        s.points.len(),
        s.seeds,
        bytes as f64 / 1048576.0
    ))
}

/// Parses `--shard I/N`.
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("--shard {s}: expected I/N with N >= 1 and 0 <= I < N, e.g. 0/4");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

/// Loads a sweep file, with `seeds` per point when given.
pub fn load(sweep: &Path, seeds: Option<u64>) -> Result<Sweep, String> {
    linkbots_ensemble::load(sweep, seeds).map_err(|e| e.to_string())
}

fn fmt_eta(secs: f64) -> String {
    if !secs.is_finite() {
        return "?".into();
    }
    let s = secs.round() as u64;
    if s >= 3600 {
        format!("{}h{:02}m", s / 3600, s % 3600 / 60)
    } else {
        format!("{}m{:02}s", s / 60, s % 60)
    }
}

/// Progress on stderr: one rewritten line on a terminal, a log line every 10 % otherwise.
struct Reporter {
    tty: bool,
    state: Mutex<(Instant, u64)>,
}

impl Reporter {
    fn line(p: &Progress) -> String {
        let secs = p.elapsed.as_secs_f64().max(1e-9);
        let rps = p.runs_done as f64 / secs;
        let eta = (p.runs_total - p.runs_done) as f64 / rps.max(1e-12);
        format!(
            "{}/{} runs  {:.1} runs/s  {:.3e} bot-steps/s  ETA {}",
            p.runs_done,
            p.runs_total,
            rps,
            p.bot_steps as f64 / secs,
            fmt_eta(eta)
        )
    }

    fn report(&self, p: &Progress) {
        let Ok(mut st) = self.state.lock() else {
            return;
        };
        let mut err = std::io::stderr().lock();
        if self.tty {
            if st.0.elapsed() >= Duration::from_millis(200) || p.runs_done == p.runs_total {
                st.0 = Instant::now();
                let _ = write!(err, "\r\x1b[K{}", Self::line(p));
                let _ = err.flush();
            }
        } else {
            let decile = p.runs_done * 10 / p.runs_total.max(1);
            if decile > st.1 {
                st.1 = decile;
                let _ = writeln!(err, "ensemble: {}", Self::line(p));
            }
        }
    }
}

/// `linkbots ensemble run SWEEP`: loads the sweep and runs it ([`run_loaded`]).
pub fn run_sweep(sweep_path: &Path, o: &RunOptions) -> Result<(), String> {
    let out = o
        .out
        .as_ref()
        .ok_or("ensemble: --out DIR is required (the directory for the point files)")?;
    let shard = o.shard.as_deref().map(parse_shard).transpose()?;
    if o.threads == Some(0) {
        return Err("--threads 0: allowed: 1 or more (leave it out for all cores)".into());
    }
    let sweep = load(sweep_path, o.seeds)?;
    run_loaded(&sweep, out, o.threads, shard)
}

/// Runs a loaded sweep into `out` (also used by `linkbots reproduce`), with progress and a
/// summary on stderr.
pub fn run_loaded(
    sweep: &linkbots_ensemble::Sweep,
    out: &Path,
    threads_opt: Option<usize>,
    shard: Option<(usize, usize)>,
) -> Result<(), String> {
    let threads = threads_opt.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let rep = Reporter {
        tty: std::io::stderr().is_terminal(),
        state: Mutex::new((Instant::now(), 0)),
    };
    eprintln!(
        "ensemble: {} point(s) x {} seed(s) of {} into {}{}, {threads} thread(s)",
        sweep.points.len(),
        sweep.seeds,
        sweep.scene_file.display(),
        out.display(),
        shard
            .map(|(i, n)| format!(" (shard {i}/{n})"))
            .unwrap_or_default()
    );
    let opts = Options {
        threads: threads_opt,
        shard,
        created: None,
        cancel: None,
    };
    let sum = linkbots_ensemble::run(sweep, out, &opts, &|p| rep.report(p));
    if rep.tty {
        eprintln!();
    }
    let sum = sum.map_err(|e| e.to_string())?;
    if sum.partials_removed > 0 {
        eprintln!(
            "ensemble: removed {} half-written .partial file(s) left by an interrupted run",
            sum.partials_removed
        );
    }
    for f in sum.failed.iter().take(20) {
        let point = &sweep.points[f.point];
        let vals: Vec<String> = point
            .values
            .iter()
            .map(|(k, v)| format!("{k} = {v}"))
            .collect();
        let what = if f.status == linkbots_ensemble::pointfile::STATUS_INIT_FAILED {
            "no non-overlapping initial condition".to_string()
        } else {
            format!("non-finite at step {}, first bot {}", f.step, f.bot)
        };
        eprintln!(
            "ensemble: warning: run failed (recorded as failed, the ensemble went on): scene {}, point {} ({}), seed index {} (engine seed {}, replica {}): {what}",
            sweep.scene_file.display(),
            f.point,
            vals.join(", "),
            f.seed_index,
            sweep.base_seed,
            f.seed_index
        );
    }
    if sum.failed.len() > 20 {
        eprintln!(
            "ensemble: warning: {} more failed runs (see runs/status in the point files)",
            sum.failed.len() - 20
        );
    }
    let secs = sum.elapsed.as_secs_f64().max(1e-9);
    // Counted, so a resubmitted shard's log shows that no finished block was recomputed.
    eprintln!(
        "ensemble: {} block(s) computed, {} block(s) already on disk",
        sum.blocks_run, sum.blocks_skipped
    );
    eprintln!(
        "ensemble: {} runs done, {} already on disk; {:.4e} bot-steps in {:.2} s = {:.4e} bot-steps/s on {threads} thread(s); {} failed",
        sum.runs_done,
        sum.runs_skipped,
        sum.bot_steps as f64,
        secs,
        sum.bot_steps as f64 / secs,
        sum.failed.len()
    );
    match shard {
        Some((i, n)) => println!(
            "shard {i}/{n} done in {}; when every shard is done: linkbots ensemble merge {}",
            out.display(),
            out.display()
        ),
        None => println!(
            "wrote {} point file(s) to {} ({} points in all)",
            sum.points_written.len(),
            out.display(),
            sweep.points.len()
        ),
    }
    Ok(())
}

/// `p` made absolute against the working directory.
pub fn absolute(p: &Path) -> Result<PathBuf, String> {
    if p.is_absolute() {
        return Ok(p.to_path_buf());
    }
    std::env::current_dir()
        .map(|d| d.join(p))
        .map_err(|e| format!("cannot resolve {}: {e}", p.display()))
}
