//! `linkbots ensemble`: run a sweep, write (and submit) a Slurm job array for it, merge shards,
//! report where a directory stands.

use crate::slurm_jobs;
use clap::{Args, Subcommand};
use linkbots_ensemble::slurm::{ArrayScript, Cluster, array_script, ensemble_command};
use linkbots_ensemble::{Options, Progress, Sweep};
use std::collections::{BTreeMap, BTreeSet};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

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
        Some(EnsembleCmd::Run { sweep, opts }) => run_sweep(&sweep, &opts),
        Some(EnsembleCmd::Slurm {
            sweep,
            shards,
            out,
            threads,
            seeds,
            cluster,
            submit,
        }) => slurm(&SlurmArgs {
            sweep: &sweep,
            shards,
            out: &out,
            threads,
            seeds,
            cluster: cluster.as_deref(),
            submit,
        }),
        Some(EnsembleCmd::Status { dir }) => status(&dir),
        Some(EnsembleCmd::Merge { dir }) => {
            let written = linkbots_ensemble::merge(&dir).map_err(|e| e.to_string())?;
            println!(
                "merged {} point file(s) in {}",
                written.len(),
                dir.display()
            );
            Ok(())
        }
        None => match a.sweep {
            Some(sweep) => run_sweep(&sweep, &a.opts),
            None => Err(
                "ensemble: give a sweep file (linkbots ensemble [run] SWEEP.toml --out DIR), or one of: run, slurm, merge, status"
                    .into(),
            ),
        },
    }
}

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

fn load(sweep: &Path, seeds: Option<u64>) -> Result<Sweep, String> {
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

fn run_sweep(sweep_path: &Path, o: &RunOpts) -> Result<(), String> {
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

fn absolute(p: &Path) -> Result<PathBuf, String> {
    if p.is_absolute() {
        return Ok(p.to_path_buf());
    }
    std::env::current_dir()
        .map(|d| d.join(p))
        .map_err(|e| format!("cannot resolve {}: {e}", p.display()))
}

/// `linkbots ensemble slurm`'s arguments.
struct SlurmArgs<'a> {
    sweep: &'a Path,
    shards: usize,
    out: &'a Path,
    threads: Option<usize>,
    seeds: Option<u64>,
    cluster: Option<&'a Path>,
    submit: bool,
}

/// The record of what `--submit` queued for a directory: `DIR/slurm-jobs.toml`.
const JOBS: &str = "slurm-jobs.toml";

/// The submissions of one ensemble directory, oldest first.
#[derive(Default)]
struct Jobs {
    /// The command that submits again (what `status` tells the user to run).
    resubmit: String,
    shards: usize,
    /// (job id, offset, array indices).
    arrays: Vec<(String, usize, Vec<usize>)>,
    merges: Vec<String>,
}

impl Jobs {
    fn read(path: &Path) -> Result<Option<Jobs>, String> {
        let Ok(text) = std::fs::read_to_string(path) else {
            return Ok(None);
        };
        let bad = |what: &str| {
            format!(
                "{}: {what} (written by --submit; delete it to forget the submissions)",
                path.display()
            )
        };
        let t: toml::Table = text.parse().map_err(|_| bad("not valid TOML"))?;
        let str_of = |v: Option<&toml::Value>| v.and_then(|x| x.as_str()).map(str::to_string);
        let mut j = Jobs {
            resubmit: str_of(t.get("resubmit")).ok_or_else(|| bad("no resubmit"))?,
            shards: t
                .get("shards")
                .and_then(toml::Value::as_integer)
                .ok_or_else(|| bad("no shards"))? as usize,
            ..Jobs::default()
        };
        for a in t
            .get("array")
            .and_then(|v| v.as_array())
            .into_iter()
            .flatten()
        {
            let id = str_of(a.get("job")).ok_or_else(|| bad("array without job"))?;
            let off = a
                .get("offset")
                .and_then(toml::Value::as_integer)
                .unwrap_or(0) as usize;
            let tasks = a
                .get("tasks")
                .and_then(|v| v.as_array())
                .map(|v| {
                    v.iter()
                        .filter_map(|x| x.as_integer())
                        .map(|x| x as usize)
                        .collect()
                })
                .unwrap_or_default();
            j.arrays.push((id, off, tasks));
        }
        for m in t
            .get("merge")
            .and_then(|v| v.as_array())
            .into_iter()
            .flatten()
        {
            j.merges.extend(str_of(m.get("job")));
        }
        Ok(Some(j))
    }

    fn write(&self, path: &Path) -> Result<(), String> {
        let mut t = String::from(
            "# Written by `linkbots ensemble slurm --submit`: what was queued, oldest first.\n",
        );
        t.push_str(&format!(
            "resubmit = {}\nshards = {}\n",
            toml::Value::String(self.resubmit.clone()),
            self.shards
        ));
        for (id, off, tasks) in &self.arrays {
            let list: Vec<String> = tasks.iter().map(|x| x.to_string()).collect();
            t.push_str(&format!(
                "\n[[array]]\njob = \"{id}\"\noffset = {off}\ntasks = [{}]\n",
                list.join(", ")
            ));
        }
        for m in &self.merges {
            t.push_str(&format!("\n[[merge]]\njob = \"{m}\"\n"));
        }
        slurm_jobs::write_record(path, &t)
    }

    /// The latest array task of each shard: shard -> `JOB_TASK`.
    fn task_of_shard(&self) -> BTreeMap<usize, String> {
        let mut m = BTreeMap::new();
        for (id, off, tasks) in &self.arrays {
            for t in tasks {
                m.insert(off + t, format!("{id}_{t}"));
            }
        }
        m
    }

    fn all_ids(&self) -> Vec<String> {
        let mut v: Vec<String> = self.arrays.iter().map(|a| a.0.clone()).collect();
        v.extend(self.merges.iter().cloned());
        v
    }
}

fn slurm(a: &SlurmArgs) -> Result<(), String> {
    if a.shards == 0 {
        return Err("--shards 0: allowed: 1 or more".into());
    }
    if a.threads == Some(0) {
        return Err("--threads 0: allowed: 1 or more".into());
    }
    let mut cluster = match a.cluster {
        Some(f) => linkbots_ensemble::slurm::load_cluster(f).map_err(|e| e.to_string())?,
        None => Cluster::default(),
    };
    if let Some(t) = a.threads {
        cluster.threads = t;
    }
    let sweep = load(a.sweep, a.seeds)?;
    // Claim the directory now, so a conflicting sweep is refused before anything is queued.
    linkbots_ensemble::store::claim(a.out, &sweep).map_err(|e| e.to_string())?;
    let exe =
        std::env::current_exe().map_err(|e| format!("cannot find the linkbots executable: {e}"))?;
    let sweep_abs =
        std::fs::canonicalize(a.sweep).map_err(|e| format!("{}: {e}", a.sweep.display()))?;
    let out_abs = std::fs::canonicalize(a.out).or_else(|_| absolute(a.out))?;
    let stem = a
        .sweep
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "sweep".into());
    let name = job_name(&format!("linkbots-{stem}"));
    // Refused before the script is rewritten: queued tasks belong to the old count.
    same_shards(&out_abs.join(JOBS), &out_abs, a.shards)?;
    let path = out_abs.join("ensemble.sbatch");
    let merge_cmd = format!(
        "{} ensemble merge {}",
        linkbots_ensemble::slurm::sh_quote(&exe.display().to_string()),
        linkbots_ensemble::slurm::sh_quote(&out_abs.display().to_string())
    );
    let text = array_script(&ArrayScript {
        name: &name,
        shards: a.shards,
        cluster: &cluster,
        log_dir: &out_abs,
        command: ensemble_command(&exe, &sweep_abs, &out_abs, a.shards, a.seeds),
        then: format!("sbatch --dependency=afterok:<jobid> --wrap \"{merge_cmd}\""),
    });
    std::fs::write(&path, text).map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    let blocks = sweep.points.len() * sweep.blocks_per_point();
    println!(
        "wrote {} ({} array tasks over {blocks} blocks of {} seeds)",
        path.display(),
        a.shards,
        linkbots_ensemble::BLOCK,
    );
    if !a.submit {
        println!(
            "submit with: sbatch {}; then: linkbots ensemble merge {} (or use --submit)",
            path.display(),
            out_abs.display()
        );
        return Ok(());
    }
    let mut resubmit = format!(
        "{} ensemble slurm {} --shards {} --out {} --threads {}",
        exe.display(),
        sweep_abs.display(),
        a.shards,
        out_abs.display(),
        cluster.threads
    );
    if let Some(s) = a.seeds {
        resubmit.push_str(&format!(" --seeds {s}"));
    }
    if let Some(c) = a.cluster {
        let c = std::fs::canonicalize(c).unwrap_or_else(|_| c.to_path_buf());
        resubmit.push_str(&format!(" --cluster {}", c.display()));
    }
    resubmit.push_str(" --submit");
    let st = linkbots_ensemble::status::status(&out_abs).map_err(|e| e.to_string())?;
    if st.points_done == st.points {
        println!(
            "nothing to submit: all {} point files of {} exist",
            st.points,
            out_abs.display()
        );
        return Ok(());
    }
    submit_array(&ArraySubmit {
        dir: &out_abs,
        record: &out_abs.join(JOBS),
        script: &path,
        name: &name,
        cluster: &cluster,
        shards: a.shards,
        final_cmd: &merge_cmd,
        final_log: out_abs.join("slurm-merge-%j.log"),
        resubmit,
        after: &[],
    })
    .map(|_| ())
}

/// One ensemble's submission: its array script, the shards, and the job that runs after them
/// (the merge, or for `reproduce` the stage job that merges and records the stage).
pub struct ArraySubmit<'a> {
    /// The ensemble directory (its files say which blocks are done).
    pub dir: &'a Path,
    /// The record of this ensemble's submissions.
    pub record: &'a Path,
    /// The array script.
    pub script: &'a Path,
    /// Job name.
    pub name: &'a str,
    /// Cluster settings.
    pub cluster: &'a Cluster,
    /// Shards of the work list.
    pub shards: usize,
    /// The shell command of the job after the array.
    pub final_cmd: &'a str,
    /// Its log (`%j`: job id).
    pub final_log: PathBuf,
    /// The command that submits again (shown by `status`).
    pub resubmit: String,
    /// Jobs that must finish first (upstream stages).
    pub after: &'a [String],
}

/// The record of earlier submissions, refused when it was made with another shard count (a
/// shard is a slice of the work list that depends on the count).
fn same_shards(record: &Path, dir: &Path, shards: usize) -> Result<Option<Jobs>, String> {
    match Jobs::read(record)? {
        Some(j) if j.shards != shards => Err(format!(
            "{}: submitted earlier with --shards {}; use the same count (a shard is a slice of the work list that depends on it), or delete {} once no job of it is queued",
            dir.display(),
            j.shards,
            record.display()
        )),
        j => Ok(j),
    }
}

/// A Slurm job name from `s` (letters, digits, `-`, `_`).
pub fn job_name(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Submits the shards of `dir` that have blocks to do and whose task is not queued, in arrays
/// below the cluster's `MaxArraySize`, and the final job after them and after the tasks still
/// queued; returns the final job's id. A final job left waiting on a task that failed is
/// cancelled and replaced. Calling it again after a failure is the resubmission: finished
/// blocks are never queued again, and neither is a task that is still queued or running.
pub fn submit_array(a: &ArraySubmit) -> Result<String, String> {
    let st = linkbots_ensemble::status::status(a.dir).map_err(|e| e.to_string())?;
    let mut jobs = same_shards(a.record, a.dir, a.shards)?.unwrap_or_default();
    jobs.shards = a.shards;
    jobs.resubmit = a.resubmit.clone();
    let q = slurm_jobs::queued(&jobs.all_ids())?;
    let tasks = jobs.task_of_shard();
    let mut waiting_on = Vec::new();
    let mut todo = Vec::new();
    for s in st.shards_missing(a.shards) {
        match tasks.get(&s).filter(|t| q.contains_key(t.as_str())) {
            Some(t) => waiting_on.push(t.clone()),
            None => todo.push(s),
        }
    }
    let max = slurm_jobs::max_array_size(a.cluster);
    let mut new_ids = Vec::new();
    for part in linkbots_ensemble::slurm::split_arrays(&todo, max) {
        let spec = linkbots_ensemble::slurm::array_spec(&part.tasks);
        let mut args = vec![format!("--array={spec}")];
        args.extend(slurm_jobs::after_ok(a.after));
        args.push(a.script.display().to_string());
        args.push(part.offset.to_string());
        let id = slurm_jobs::sbatch(&args)?;
        println!(
            "submitted array job {id}: shards {} of {} (array {spec}, offset {}; MaxArraySize {max})",
            shard_list(&part.tasks, part.offset),
            a.shards,
            part.offset
        );
        new_ids.push(id.clone());
        jobs.arrays.push((id, part.offset, part.tasks));
    }
    let live: Vec<String> = jobs
        .merges
        .iter()
        .filter(|m| slurm_jobs::is_queued(&q, m).is_some_and(|x| !x.stuck()))
        .cloned()
        .collect();
    if let (true, Some(id)) = (new_ids.is_empty(), live.last()) {
        println!(
            "nothing to submit: {} shard(s) still queued or running, job {id} waits for them",
            waiting_on.len(),
        );
        jobs.write(a.record)?;
        return Ok(id.clone());
    }
    // The old final jobs wait on tasks that were replaced (or failed): cancel them.
    let old: Vec<String> = jobs
        .merges
        .iter()
        .filter(|m| slurm_jobs::is_queued(&q, m).is_some())
        .cloned()
        .collect();
    slurm_jobs::cancel(&old)?;
    let mut deps = new_ids;
    deps.extend(waiting_on);
    deps.extend(a.after.iter().cloned());
    let mut args = vec![
        format!("--job-name={}-merge", a.name),
        format!("--output={}", a.final_log.display()),
    ];
    args.extend(a.cluster.sbatch_options());
    args.extend(slurm_jobs::after_ok(&deps));
    args.push(format!("--wrap={}", a.final_cmd));
    let id = slurm_jobs::sbatch(&args)?;
    println!(
        "submitted job {id}: {}{}",
        a.final_cmd,
        if deps.is_empty() {
            String::new()
        } else {
            format!(" (after {})", deps.join(", "))
        }
    );
    jobs.merges.push(id.clone());
    jobs.write(a.record)?;
    Ok(id)
}

/// `0-7` style list of shards `offset + task`.
fn shard_list(tasks: &[usize], offset: usize) -> String {
    let s: Vec<usize> = tasks.iter().map(|t| t + offset).collect();
    linkbots_ensemble::slurm::array_spec(&s)
}

/// `linkbots ensemble status DIR`.
fn status(dir: &Path) -> Result<(), String> {
    let st = linkbots_ensemble::status::status(dir).map_err(|e| e.to_string())?;
    println!(
        "{}: {} of {} point(s) done; blocks: {} of {} done, {} being written, {} missing",
        dir.display(),
        st.points_done,
        st.points,
        st.blocks_done,
        st.blocks(),
        st.blocks_writing.len(),
        st.missing.len()
    );
    let Some(jobs) = Jobs::read(&dir.join(JOBS))? else {
        if !st.missing.is_empty() {
            println!(
                "no submission recorded here ({JOBS}): run the missing blocks with `linkbots ensemble run` (same sweep, --out {}) or `linkbots ensemble slurm ... --submit` (for an ensemble of `reproduce --executor slurm`, that command reports and resubmits it)",
                dir.display()
            );
        } else if st.points_done < st.points {
            println!(
                "every block is done: merge with `linkbots ensemble merge {}`",
                dir.display()
            );
        }
        return Ok(());
    };
    let q = slurm_jobs::queued(&jobs.all_ids())?;
    let tasks = jobs.task_of_shard();
    let nb = st.blocks_per_point;
    let (mut running, mut pending, mut failed) = (0usize, 0usize, 0usize);
    let mut failed_shards = BTreeSet::new();
    for &(p, b) in &st.missing {
        let shard = (p * nb + b) % jobs.shards.max(1);
        match tasks.get(&shard).and_then(|t| q.get(t)) {
            Some(x) if x.state == "PENDING" => pending += 1,
            Some(_) => running += 1,
            None => {
                failed += 1;
                failed_shards.insert(shard);
            }
        }
    }
    println!(
        "blocks not done: {running} in running task(s), {pending} in pending task(s), {failed} failed (their task ended without writing them)"
    );
    for m in &jobs.merges {
        match slurm_jobs::is_queued(&q, m) {
            Some(x) => println!("merge job {m}: {} ({})", x.state, x.reason),
            None => println!("merge job {m}: not queued (finished, failed or cancelled)"),
        }
    }
    if !failed_shards.is_empty() || (st.missing.is_empty() && st.points_done < st.points) {
        let list: Vec<usize> = failed_shards.into_iter().collect();
        if !list.is_empty() {
            println!(
                "failed shards: {} of {}",
                linkbots_ensemble::slurm::array_spec(&list),
                jobs.shards
            );
        }
        let live = jobs
            .merges
            .iter()
            .any(|m| slurm_jobs::is_queued(&q, m).is_some_and(|x| !x.stuck()));
        if !list.is_empty() || !live {
            println!(
                "resubmit (only unfinished shards are queued; finished blocks are kept): {}",
                jobs.resubmit
            );
        }
    } else if st.points_done == st.points {
        println!("complete: every point file exists");
    }
    Ok(())
}
