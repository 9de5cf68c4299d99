//! Talking to Slurm: `sbatch`, `squeue`, `scancel`, `scontrol`, and the small record of what was
//! submitted. The only module that runs Slurm's commands; it decides nothing about ensembles or
//! stages (`super::ensemble`, `super::reproduce` do).
//!
//! What is known about a job comes from the scheduler (is it queued or running?) and from files
//! (did it write its results?); a job the scheduler no longer lists and whose results are not
//! on disk has failed, whatever the reason (cancelled, time limit, node failure, purged).

use linkbots_ensemble::slurm::Cluster;
use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

/// Runs a Slurm command and returns its standard output, or a one-line error naming it.
fn slurm(cmd: &str, args: &[String]) -> Result<String, String> {
    let o = Command::new(cmd).args(args).output().map_err(|e| {
        format!("cannot run {cmd} ({e}): is Slurm installed and on PATH? (a one-node test cluster: bash scripts/slurm-local.sh start)")
    })?;
    if !o.status.success() {
        return Err(format!(
            "{cmd} {} failed: {}",
            args.join(" "),
            String::from_utf8_lossy(&o.stderr).trim()
        ));
    }
    Ok(String::from_utf8_lossy(&o.stdout).into_owned())
}

/// `sbatch --parsable ARGS`: the new job's id.
pub fn sbatch(args: &[String]) -> Result<String, String> {
    let mut a = vec!["--parsable".to_string()];
    a.extend(args.iter().cloned());
    let out = slurm("sbatch", &a)?;
    // `--parsable` prints `jobid[;cluster]`.
    let id = out.trim().split(';').next().unwrap_or("").to_string();
    if id.is_empty() || !id.bytes().all(|b| b.is_ascii_digit()) {
        return Err(format!("sbatch printed no job id: {out:?}"));
    }
    Ok(id)
}

/// A queued or running job (or array task) as `squeue` shows it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Queued {
    /// `PENDING`, `RUNNING`, ...
    pub state: String,
    /// Why it is pending (`Dependency`, `DependencyNeverSatisfied`, `Resources`, ...).
    pub reason: String,
}

impl Queued {
    /// Waiting on a dependency that can no longer be met (an upstream job failed): it will
    /// never run, so it counts as failed and is cancelled on resubmission.
    pub fn stuck(&self) -> bool {
        self.reason.contains("DependencyNeverSatisfied")
    }
}

/// The jobs among `ids` (`123`, `123_4`) that are still queued or running, one entry per array
/// task (`123_4`) or job (`125`). Finished, cancelled and purged jobs are absent.
pub fn queued(ids: &[String]) -> Result<BTreeMap<String, Queued>, String> {
    let mut out = BTreeMap::new();
    if ids.is_empty() {
        return Ok(out);
    }
    // Job ids only: squeue refuses the whole list when one id is unknown (purged), so ask per
    // job, and an unknown job is simply not queued.
    let mut jobs: Vec<&str> = ids
        .iter()
        .map(|i| i.split('_').next().unwrap_or(i))
        .collect();
    jobs.sort_unstable();
    jobs.dedup();
    for j in jobs {
        let args: Vec<String> = ["-h", "-r", "-j", j, "-o", "%i|%T|%r"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let Ok(text) = slurm("squeue", &args) else {
            continue;
        };
        for l in text.lines() {
            let f: Vec<&str> = l.trim().split('|').collect();
            if let [id, state, reason] = f[..]
                && matches!(
                    state,
                    "PENDING"
                        | "RUNNING"
                        | "CONFIGURING"
                        | "COMPLETING"
                        | "REQUEUED"
                        | "RESIZING"
                        | "SUSPENDED"
                )
            {
                out.insert(
                    id.to_string(),
                    Queued {
                        state: state.to_string(),
                        reason: reason.to_string(),
                    },
                );
            }
        }
    }
    Ok(out)
}

/// `true` when job or task `id` is in `q` (a whole array `123` counts when any task is).
pub fn is_queued(q: &BTreeMap<String, Queued>, id: &str) -> Option<Queued> {
    if let Some(x) = q.get(id) {
        return Some(x.clone());
    }
    let prefix = format!("{id}_");
    q.iter()
        .find(|(k, _)| k.starts_with(&prefix))
        .map(|(_, v)| v.clone())
}

/// `scancel IDS` (already finished jobs are not an error).
pub fn cancel(ids: &[String]) -> Result<(), String> {
    if ids.is_empty() {
        return Ok(());
    }
    slurm("scancel", ids).map(|_| ())
}

/// The cluster's `MaxArraySize`: the settings file's `max_array_size`, else `scontrol show
/// config`, else Slurm's default (1001).
pub fn max_array_size(c: &Cluster) -> usize {
    if let Some(m) = c.max_array_size {
        return m;
    }
    slurm("scontrol", &["show".into(), "config".into()])
        .ok()
        .and_then(|t| {
            t.lines()
                .find_map(|l| l.trim().strip_prefix("MaxArraySize"))
                .and_then(|r| r.trim().trim_start_matches('=').trim().parse().ok())
        })
        .unwrap_or(1001)
}

/// A `--dependency=afterok:...` option for `ids`, or nothing.
pub fn after_ok(ids: &[String]) -> Option<String> {
    (!ids.is_empty()).then(|| format!("--dependency=afterok:{}", ids.join(":")))
}

/// Writes `text` to `path` atomically (the record is read by other calls, maybe concurrently).
pub fn write_record(path: &Path, text: &str) -> Result<(), String> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".partial");
    std::fs::write(&tmp, text)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            format!("{}: cannot write: {e}", path.display())
        })
}
