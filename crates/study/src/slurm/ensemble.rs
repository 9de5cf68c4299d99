//! `linkbots ensemble slurm` and `ensemble status`: the array script of a sweep, its
//! submission (arrays below `MaxArraySize`, an `afterok` merge, resubmission of what failed) and
//! where a directory stands. `reproduce --executor slurm` submits its ensembles through
//! [`submit_array`] too.

use crate::ensemble::{absolute, load};
use crate::slurm::jobs as slurm_jobs;
use linkbots_ensemble::slurm::{ArrayScript, Cluster, array_script, ensemble_command};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// `linkbots ensemble slurm`'s arguments.
pub struct SlurmArgs<'a> {
    /// Sweep file (TOML).
    pub sweep: &'a Path,
    /// Number of shards (array tasks).
    pub shards: usize,
    /// Output directory of the ensemble.
    pub out: &'a Path,
    /// Threads (CPUs) per array task (default: `threads` of the cluster file, else 1).
    pub threads: Option<usize>,
    /// Seeds per point (overrides the sweep file).
    pub seeds: Option<u64>,
    /// Cluster settings (partition, account, time, threads; docs/slurm.md).
    pub cluster: Option<&'a Path>,
    /// Submit with sbatch: the unfinished shards as arrays, then a merge job.
    pub submit: bool,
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

/// `linkbots ensemble slurm`: writes DIR/ensemble.sbatch and, with `submit`, queues the
/// unfinished shards and a merge job that waits for them.
pub fn slurm(a: &SlurmArgs) -> Result<(), String> {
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
pub fn status(dir: &Path) -> Result<(), String> {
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
