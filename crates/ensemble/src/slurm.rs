//! Slurm job arrays for the shards of a sweep: the cluster settings file, the array script, and
//! how shards are split into arrays the cluster accepts.
//!
//! Shards are independent processes writing disjoint block files into one directory, so the
//! array needs no coordination; `linkbots ensemble merge DIR` afterwards turns the block files
//! into point files, bit-identical to a single-machine run. This module only writes text and
//! plans; submitting (running `sbatch`) is the command line's job.

use linkbots_message::one_line;
use std::fmt;
use std::path::{Path, PathBuf};

/// Quotes a string for a POSIX shell (single quotes, with embedded ones escaped).
pub fn sh_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// Where and how jobs run on a cluster: a small TOML file (`pipelines/slurm.toml`), so pointing
/// linkbots at another cluster is an edit of settings, not of code.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Cluster {
    /// `partition`: `#SBATCH --partition` (empty: the cluster's default).
    pub partition: String,
    /// `account`: `#SBATCH --account` (empty: the user's default).
    pub account: String,
    /// `time`: `#SBATCH --time`, the limit of each array task and job (empty: the partition's).
    pub time: String,
    /// `threads`: CPUs per array task (`--cpus-per-task`) and the threads of each shard.
    pub threads: usize,
    /// `max_array_size`: the cluster's `MaxArraySize` (array indices must be below it); `None`:
    /// asked from `scontrol show config` when submitting.
    pub max_array_size: Option<usize>,
    /// `sbatch_args`: further `#SBATCH` options, verbatim (e.g. `"--qos=long"`).
    pub sbatch_args: Vec<String>,
    /// `shards`: array tasks per ensemble stage of `linkbots reproduce --executor slurm` (at
    /// most one per block).
    pub shards: usize,
}

impl Default for Cluster {
    fn default() -> Self {
        Cluster {
            partition: String::new(),
            account: String::new(),
            time: String::new(),
            threads: 1,
            max_array_size: None,
            sbatch_args: Vec::new(),
            shards: 64,
        }
    }
}

/// A cluster settings file that cannot be used: the file, the field and what is allowed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ClusterError {
    /// The settings file.
    pub file: PathBuf,
    /// The field (empty for the file as a whole).
    pub field: String,
    /// What is wrong, with what is allowed.
    pub problem: String,
}

/// One line, whatever the settings quoted (a key or value holding a newline is shown escaped).
impl fmt::Display for ClusterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let file = one_line(self.file.display());
        let problem = one_line(&self.problem);
        if self.field.is_empty() {
            write!(f, "{file}: {problem}")
        } else {
            write!(f, "{file}: {}: {problem}", one_line(&self.field))
        }
    }
}

/// `true` for a Slurm time limit: `MM`, `MM:SS`, `HH:MM:SS`, `D-HH`, `D-HH:MM`, `D-HH:MM:SS`.
fn is_time(s: &str) -> bool {
    let (days, rest) = match s.split_once('-') {
        Some((d, r)) => (Some(d), r),
        None => (None, s),
    };
    let num = |x: &str| !x.is_empty() && x.len() <= 4 && x.bytes().all(|b| b.is_ascii_digit());
    let parts: Vec<&str> = rest.split(':').collect();
    days.is_none_or(num) && parts.len() <= 3 && parts.iter().all(|p| num(p))
}

/// Parses cluster settings text (`file` names errors). Unknown keys are refused, so a typo
/// (`partiton`) is not silently ignored.
pub fn parse_cluster(text: &str, file: &Path) -> Result<Cluster, ClusterError> {
    let err = |field: &str, problem: String| ClusterError {
        file: file.to_path_buf(),
        field: field.to_string(),
        problem,
    };
    let t: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| err("", format!("not valid TOML: {}", e.message())))?;
    let mut c = Cluster::default();
    for (k, v) in &t {
        let string = |v: &toml::Value| -> Result<String, ClusterError> {
            match v {
                toml::Value::String(s) if !s.contains(['\n', '\r']) => Ok(s.clone()),
                _ => Err(err(k, "expected a one-line string".into())),
            }
        };
        match k.as_str() {
            "partition" => c.partition = string(v)?,
            "account" => c.account = string(v)?,
            "time" => {
                c.time = string(v)?;
                if !c.time.is_empty() && !is_time(&c.time) {
                    return Err(err(
                        k,
                        format!(
                            "\"{}\" is not a Slurm time limit; allowed: MM, MM:SS, HH:MM:SS or D-HH:MM:SS",
                            c.time
                        ),
                    ));
                }
            }
            "threads" => match v.as_integer() {
                Some(n) if (1..=1024).contains(&n) => c.threads = n as usize,
                _ => return Err(err(k, format!("{v}: allowed: an integer in 1..=1024"))),
            },
            "shards" => match v.as_integer() {
                Some(n) if (1..=1_000_000).contains(&n) => c.shards = n as usize,
                _ => return Err(err(k, format!("{v}: allowed: an integer in 1..=1000000"))),
            },
            "max_array_size" => match v.as_integer() {
                Some(n) if (1..=4_000_001).contains(&n) => c.max_array_size = Some(n as usize),
                _ => return Err(err(k, format!("{v}: allowed: an integer in 1..=4000001"))),
            },
            "sbatch_args" => {
                let Some(a) = v.as_array() else {
                    return Err(err(k, "expected a list of strings".into()));
                };
                c.sbatch_args = a.iter().map(string).collect::<Result<_, _>>()?;
                if let Some(bad) = c.sbatch_args.iter().find(|s| !s.starts_with('-')) {
                    return Err(err(
                        k,
                        format!("\"{bad}\": each entry is one sbatch option, starting with -"),
                    ));
                }
            }
            _ => {
                return Err(err(
                    k,
                    "unknown key; allowed: partition, account, time, threads, shards, max_array_size, sbatch_args".into(),
                ));
            }
        }
    }
    Ok(c)
}

/// Reads a cluster settings file.
pub fn load_cluster(file: &Path) -> Result<Cluster, ClusterError> {
    let text = std::fs::read_to_string(file).map_err(|e| ClusterError {
        file: file.to_path_buf(),
        field: String::new(),
        problem: format!("cannot read: {e}"),
    })?;
    parse_cluster(&text, file)
}

impl Cluster {
    /// The `#SBATCH` lines these settings add to every script.
    pub fn sbatch_lines(&self) -> String {
        let mut s = String::new();
        for (opt, v) in [
            ("partition", &self.partition),
            ("account", &self.account),
            ("time", &self.time),
        ] {
            if !v.is_empty() {
                s.push_str(&format!("#SBATCH --{opt}={v}\n"));
            }
        }
        for a in &self.sbatch_args {
            s.push_str(&format!("#SBATCH {a}\n"));
        }
        s
    }

    /// The same settings as `sbatch` command-line options, with `--cpus-per-task` (for the
    /// `--wrap` jobs: merges and pipeline stages).
    pub fn sbatch_options(&self) -> Vec<String> {
        let mut v = vec![format!("--cpus-per-task={}", self.threads)];
        for (opt, x) in [
            ("partition", &self.partition),
            ("account", &self.account),
            ("time", &self.time),
        ] {
            if !x.is_empty() {
                v.push(format!("--{opt}={x}"));
            }
        }
        v.extend(self.sbatch_args.iter().cloned());
        v
    }
}

/// What an array script runs.
#[derive(Debug, Clone)]
pub struct ArrayScript<'a> {
    /// Job name.
    pub name: &'a str,
    /// Number of shards (the script's array covers `0..shards`; larger counts are submitted in
    /// pieces, see [`split_arrays`]).
    pub shards: usize,
    /// Cluster settings (partition, account, time, CPUs per task).
    pub cluster: &'a Cluster,
    /// Directory of the task logs (`slurm-%A_%a.log`).
    pub log_dir: &'a Path,
    /// The shell command of one task; `$SHARD` is its shard index, `$THREADS` its CPU count.
    pub command: String,
    /// How to queue the step after the array (a comment for a user reading the script).
    pub then: String,
}

/// The script text. The task's shard is `${1:-0} + SLURM_ARRAY_TASK_ID`: the first argument is
/// the offset of an array that holds shards `offset..` (clusters cap array indices at
/// `MaxArraySize`, so a sweep with more shards is submitted as several arrays of one script).
/// It reads nothing else from Slurm but `SLURM_CPUS_PER_TASK`, so a task can be run by hand:
/// `SLURM_ARRAY_TASK_ID=i bash SCRIPT`.
pub fn array_script(j: &ArrayScript) -> String {
    format!(
        "#!/bin/bash
# Generated by linkbots: one array task per shard ({shards} shards).
# Submit:  sbatch --array=0-{last} SCRIPT [OFFSET]   (task i runs shard OFFSET + i)
# Then:    {then}
# A killed or failed task is rerun with the same command; finished blocks are skipped.
#SBATCH --job-name={name}
#SBATCH --array=0-{last}
#SBATCH --cpus-per-task={cpus}
#SBATCH --output={logs}/slurm-%A_%a.log
{cluster}set -euo pipefail
SHARD=$(( ${{1:-0}} + SLURM_ARRAY_TASK_ID ))
THREADS=\"${{SLURM_CPUS_PER_TASK:-{cpus}}}\"
{command}
",
        shards = j.shards,
        last = j.shards.saturating_sub(1),
        then = j.then,
        name = j.name,
        cpus = j.cluster.threads,
        logs = j.log_dir.display(),
        cluster = j.cluster.sbatch_lines(),
        command = j.command,
    )
}

/// The task command of `linkbots ensemble slurm`: one shard of the sweep.
pub fn ensemble_command(
    exe: &Path,
    sweep: &Path,
    out: &Path,
    shards: usize,
    seeds: Option<u64>,
) -> String {
    let q = |p: &Path| sh_quote(&p.display().to_string());
    let seeds = seeds.map(|s| format!(" --seeds {s}")).unwrap_or_default();
    format!(
        "{} ensemble run {} --out {} --threads \"$THREADS\" --shard \"$SHARD/{shards}\"{seeds}",
        q(exe),
        q(sweep),
        q(out)
    )
}

/// One `sbatch --array` submission: array indices `tasks` run shards `offset + task`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ArrayPart {
    /// The script argument: shard of index 0.
    pub offset: usize,
    /// Array indices (each below the cluster's `MaxArraySize`).
    pub tasks: Vec<usize>,
}

/// Splits shards (sorted or not) into arrays whose indices are all below `max_array_size`:
/// shard `s` goes to the array of offset `s - s % max` as index `s % max`. Offsets are
/// multiples of `max`, so the same shard always gets the same (offset, index), which keeps a
/// resubmitted shard's log name predictable.
pub fn split_arrays(shards: &[usize], max_array_size: usize) -> Vec<ArrayPart> {
    let m = max_array_size.max(1);
    let mut parts: Vec<ArrayPart> = Vec::new();
    let mut sorted = shards.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    for s in sorted {
        let offset = s - s % m;
        match parts.last_mut() {
            Some(p) if p.offset == offset => p.tasks.push(s % m),
            _ => parts.push(ArrayPart {
                offset,
                tasks: vec![s % m],
            }),
        }
    }
    parts
}

/// Array indices in `sbatch --array` syntax: runs of consecutive indices as ranges (`0-3,5`).
pub fn array_spec(tasks: &[usize]) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < tasks.len() {
        let mut j = i;
        while j + 1 < tasks.len() && tasks[j + 1] == tasks[j] + 1 {
            j += 1;
        }
        out.push(if i == j {
            tasks[i].to_string()
        } else {
            format!("{}-{}", tasks[i], tasks[j])
        });
        i = j + 1;
    }
    out.join(",")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_beyond_max_array_size_go_to_further_arrays() {
        let all: Vec<usize> = (0..10).collect();
        let parts = split_arrays(&all, 8);
        assert_eq!(
            parts,
            [
                ArrayPart {
                    offset: 0,
                    tasks: (0..8).collect()
                },
                ArrayPart {
                    offset: 8,
                    tasks: vec![0, 1]
                }
            ]
        );
        assert_eq!(array_spec(&parts[0].tasks), "0-7");
        // A resubmission of shards 3, 5, 6 and 9 keeps each shard's (offset, index).
        let parts = split_arrays(&[9, 3, 5, 6], 8);
        assert_eq!(array_spec(&parts[0].tasks), "3,5-6");
        assert_eq!((parts[1].offset, parts[1].tasks.clone()), (8, vec![1]));
    }

    #[test]
    fn cluster_settings_are_checked_field_by_field() {
        let f = Path::new("slurm.toml");
        let c = parse_cluster(
            "partition = \"short\"\naccount = \"lab\"\ntime = \"0-02:00:00\"\nthreads = 4\nsbatch_args = [\"--qos=long\"]\n",
            f,
        )
        .unwrap_or_default();
        assert_eq!(c.threads, 4);
        assert_eq!(
            c.sbatch_lines(),
            "#SBATCH --partition=short\n#SBATCH --account=lab\n#SBATCH --time=0-02:00:00\n#SBATCH --qos=long\n"
        );
        for (text, field, needle) in [
            ("threads = 0", "threads", "1..=1024"),
            ("time = \"2 hours\"", "time", "HH:MM:SS"),
            ("partiton = \"x\"", "partiton", "unknown key"),
            ("sbatch_args = [\"qos\"]", "sbatch_args", "starting with -"),
            ("account = 3", "account", "string"),
        ] {
            let e = parse_cluster(text, f).err().map(|e| e.to_string());
            let want = format!("slurm.toml: {field}: ");
            assert!(
                e.as_ref()
                    .is_some_and(|e| e.starts_with(&want) && e.contains(needle)),
                "{text}: {e:?}"
            );
        }
        for ok in ["30", "10:00", "01:00:00", "2-00", "1-12:30:00"] {
            assert!(is_time(ok), "{ok}");
        }
    }
}
