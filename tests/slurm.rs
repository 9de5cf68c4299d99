//! Ensembles and the pipeline through a real Slurm scheduler (a one-node cluster on this machine,
//! `scripts/slurm-local.sh`): `sbatch` arrays and `afterok` merges give point files bit-identical
//! to a local run; a sweep with more shards than `MaxArraySize` is split into several arrays; an
//! array task cancelled mid-run (`scancel`) or killed at its time limit is resubmitted and
//! recomputes none of its finished blocks; `ensemble status` reports it; `reproduce --executor
//! slurm` queues the stale graph, and a later call records it in the lock (a local run then
//! runs nothing) and resubmits a stage whose job was cancelled.
//!
//! Run by `bash scripts/slurm-test.sh` (the `slurm` phase of `.ci/run`), which starts the
//! cluster, sets `LINKBOTS_SLURM_REQUIRED=1` and stops the daemons afterwards, also when a test
//! fails. Without a cluster answering `sinfo` and without that variable, each test prints why it
//! is skipped and passes (so `cargo test --workspace` works on a machine without Slurm).
#![allow(clippy::unwrap_used)]

mod common;

use common::{bin, ok, repo};
use linkbots_h5::H5Reader;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// `true` when a cluster answers; `false` (with a printed reason) when the test is skipped.
/// Asked once per test process: with Slurm installed but no controller, `sinfo` retries for
/// about 9 s before it fails.
fn cluster() -> bool {
    static UP: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let up = *UP.get_or_init(|| {
        Command::new("sinfo")
            .args(["-h", "-o", "%T"])
            .output()
            .is_ok_and(|o| o.status.success() && !o.stdout.is_empty())
    });
    if up {
        return true;
    }
    assert!(
        std::env::var_os("LINKBOTS_SLURM_REQUIRED").is_none(),
        "LINKBOTS_SLURM_REQUIRED is set but no Slurm cluster answers sinfo (start one: bash scripts/slurm-local.sh start)"
    );
    eprintln!(
        "skipped: no Slurm cluster answers sinfo; run bash scripts/slurm-test.sh (starts a one-node cluster; CI's slurm phase)"
    );
    false
}

fn tmp(name: &str) -> PathBuf {
    common::fresh_dir("slurm", name)
}

/// A sweep of the wall scene: 2 points x `seeds` seeds x `duration` s.
fn write_sweep(dir: &Path, seeds: u64, duration: f64, record_every: u64) -> PathBuf {
    let p = dir.join("sweep.toml");
    std::fs::write(
        &p,
        format!(
            "scene = {:?}\nseeds = {seeds}\nbase_seed = 3\nduration = {duration}\nrecord_every = {record_every}\nfull_tracks = 2\n\n[grid]\nlinkbot.0.theta_c = [40, 50]\n",
            repo("pipelines/scenes/wall.toml").display().to_string()
        ),
    )
    .unwrap();
    p
}

/// Every dataset of a point file as bit patterns, and the attributes that do not depend on how
/// the file was made (everything but `created` and the sweep path as typed).
fn contents(path: &Path, datasets: &[String]) -> Vec<(String, Vec<u64>)> {
    let r = H5Reader::open(path).unwrap();
    let mut v = Vec::new();
    for d in datasets {
        if let Ok((_, x)) = r.f64s(d) {
            v.push((d.clone(), x.iter().map(|f| f.to_bits()).collect()));
        } else {
            let (_, x) = r.i64s(d).unwrap();
            v.push((d.clone(), x.iter().map(|&i| i as u64).collect()));
        }
    }
    for a in ["scene_text", "sweep_fingerprint", "seeds", "dt", "kind"] {
        v.push((format!("@{a} = {:?}", r.attr("", a).unwrap()), vec![]));
    }
    v
}

/// Both directories hold the same point files of `sweep`, bit for bit (every dataset of the
/// schema).
fn assert_same_points(sweep: &Path, a: &Path, b: &Path) {
    let sw = linkbots_ensemble::load(sweep, None).unwrap();
    for p in 0..2 {
        let d = linkbots_ensemble::store::dataset_paths(&sw, p);
        let f = format!("point-{p:04}.h5");
        assert_eq!(contents(&a.join(&f), &d), contents(&b.join(&f), &d), "{f}");
    }
}

/// The local reference, started in the background (it runs while the cluster works).
fn spawn_reference(sweep: &Path, out: &Path) -> std::process::Child {
    bin()
        .args(["ensemble", "run"])
        .arg(sweep)
        .arg("--out")
        .arg(out)
        .args(["--threads", "1"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap()
}

fn text(o: &std::process::Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// Job ids from our `submitted array job N` / `submitted job N` lines.
fn job_ids(out: &str, what: &str) -> Vec<String> {
    out.lines()
        .filter_map(|l| l.split(what).nth(1))
        .filter_map(|r| r.split([':', ' ']).next())
        .map(str::to_string)
        .collect()
}

/// Waits until none of `ids` (jobs or `JOB_TASK`) is queued or running.
fn wait_gone(ids: &[String], limit: Duration) {
    let t0 = Instant::now();
    loop {
        let o = Command::new("squeue")
            .args(["-h", "-r", "-o", "%i"])
            .output()
            .unwrap();
        let q = String::from_utf8_lossy(&o.stdout).into_owned();
        let busy = q.lines().any(|l| {
            let l = l.trim();
            ids.iter()
                .any(|id| l == id || l.starts_with(&format!("{id}_")))
        });
        if !busy {
            return;
        }
        assert!(
            t0.elapsed() < limit,
            "jobs {ids:?} still queued after {limit:?}:\n{q}"
        );
        std::thread::sleep(Duration::from_millis(300));
    }
}

fn slurm_cmd(sweep: &Path, out: &Path, shards: usize, extra: &[&str]) -> Command {
    let mut c = bin();
    c.args(["ensemble", "slurm"])
        .arg(sweep)
        .args(["--shards", &shards.to_string(), "--out"])
        .arg(out)
        .args(extra);
    c
}

/// The job state of `id` as `scontrol` reports it (finished jobs stay known for MinJobAge).
fn job_state(id: &str) -> String {
    let o = Command::new("scontrol")
        .args(["show", "job", id])
        .output()
        .unwrap();
    String::from_utf8_lossy(&o.stdout)
        .split_whitespace()
        .find_map(|w| w.strip_prefix("JobState="))
        .unwrap_or("?")
        .to_string()
}

/// `(computed, already on disk)` from a shard's log.
fn block_counts(log: &Path) -> (usize, usize) {
    let t = std::fs::read_to_string(log).unwrap();
    let l = t
        .lines()
        .find(|l| l.contains("block(s) computed"))
        .unwrap_or_else(|| panic!("{}: no block count line:\n{t}", log.display()));
    let n: Vec<usize> = l
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    (n[0], n[1])
}

/// Block files of shard `s` of `n` that exist now (2 points, `nb` blocks per point).
fn shard_blocks(out: &Path, s: usize, n: usize, nb: usize) -> usize {
    (0..2 * nb)
        .filter(|g| g % n == s)
        .filter(|g| {
            out.join(format!("parts/point-{:04}/block-{:04}.h5", g / nb, g % nb))
                .exists()
        })
        .count()
}

#[test]
fn sbatch_arrays_and_an_afterok_merge_equal_a_local_run_split_below_max_array_size() {
    if !cluster() {
        return;
    }
    let dir = tmp("array");
    // 2 points x 5 blocks; 10 shards > MaxArraySize 8 of the test cluster: two arrays.
    let sweep = write_sweep(&dir, 40, 4.0, 50);
    let refdir = dir.join("ref");
    let mut reference = spawn_reference(&sweep, &refdir);
    let out = dir.join("cluster");
    let o = ok(&mut slurm_cmd(&sweep, &out, 10, &["--submit"]));
    let said = text(&o);
    let arrays = job_ids(&said, "submitted array job ");
    assert_eq!(arrays.len(), 2, "{said}");
    assert!(
        said.contains("shards 0-7 of 10 (array 0-7, offset 0"),
        "{said}"
    );
    assert!(
        said.contains("shards 8-9 of 10 (array 0-1, offset 8"),
        "{said}"
    );
    let merge = job_ids(&said, "submitted job ");
    assert!(
        said.contains(&format!("(after {}, {})", arrays[0], arrays[1])),
        "{said}"
    );
    wait_gone(&merge, Duration::from_secs(120));
    assert_eq!(job_state(&merge[0]), "COMPLETED");
    assert!(reference.wait().unwrap().success());
    assert_same_points(&sweep, &refdir, &out);
    // Each shard ran exactly its block (10 blocks, 10 shards); the array tasks' logs say so.
    for (id, off, n) in [(&arrays[0], 0, 8), (&arrays[1], 8, 2)] {
        for t in 0..n {
            let log = out.join(format!("slurm-{id}_{t}.log"));
            assert_eq!(block_counts(&log), (1, 0), "shard {}", off + t);
        }
    }
    let st = ok(bin().args(["ensemble", "status"]).arg(&out));
    let st = text(&st);
    assert!(
        st.contains("2 of 2 point(s) done; blocks: 10 of 10 done"),
        "{st}"
    );
    assert!(st.contains("complete"), "{st}");
    // Submitting a finished directory again queues nothing.
    let again = text(&ok(&mut slurm_cmd(&sweep, &out, 10, &["--submit"])));
    assert!(again.contains("nothing to submit"), "{again}");
}

#[test]
fn a_task_cancelled_mid_run_is_resubmitted_and_recomputes_no_finished_block() {
    if !cluster() {
        return;
    }
    let dir = tmp("cancel");
    // 2 points x 8 blocks of about 1 s; shard 0 of 2 has 8 blocks.
    let sweep = write_sweep(&dir, 64, 400.0, 2000);
    let refdir = dir.join("ref");
    let mut reference = spawn_reference(&sweep, &refdir);
    let out = dir.join("cluster");
    let said = text(&ok(&mut slurm_cmd(&sweep, &out, 2, &["--submit"])));
    let array = job_ids(&said, "submitted array job ").remove(0);
    let merge = job_ids(&said, "submitted job ").remove(0);
    // Cancel shard 0 once it has finished some but not all of its blocks.
    let t0 = Instant::now();
    while shard_blocks(&out, 0, 2, 8) < 2 {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "shard 0 never started"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    ok(Command::new("scancel").arg(format!("{array}_0")));
    wait_gone(&[format!("{array}_0")], Duration::from_secs(30));
    let before = shard_blocks(&out, 0, 2, 8);
    assert!(
        before < 8,
        "shard 0 finished before the cancel; make blocks longer"
    );
    assert_eq!(job_state(&format!("{array}_0")), "CANCELLED");

    // Status names the failed shard and the command that resubmits it.
    let st = text(&ok(bin().args(["ensemble", "status"]).arg(&out)));
    assert!(st.contains("failed shards: 0 of 2"), "{st}");
    let resubmit = st
        .lines()
        .find_map(|l| l.split("finished blocks are kept): ").nth(1))
        .unwrap_or_else(|| panic!("no resubmit command:\n{st}"))
        .to_string();
    let mut words = resubmit.split_whitespace();
    let exe = words.next().unwrap();
    let again = text(&ok(Command::new(exe).args(words)));
    let new_array = job_ids(&again, "submitted array job ");
    assert_eq!(new_array.len(), 1, "{again}");
    assert!(
        again.contains("shards 0 of 2 (array 0, offset 0"),
        "{again}"
    );
    let new_merge = job_ids(&again, "submitted job ").remove(0);
    // The old merge waited on the cancelled task forever: it was cancelled and replaced.
    wait_gone(
        &[new_merge.clone(), merge.clone()],
        Duration::from_secs(180),
    );
    assert_eq!(job_state(&new_merge), "COMPLETED");
    assert_eq!(job_state(&merge), "CANCELLED");
    // The resubmitted shard found every block it had finished before the cancel, and computed
    // only the others.
    let (computed, skipped) = block_counts(&out.join(format!("slurm-{}_0.log", new_array[0])));
    assert_eq!((computed, skipped), (8 - before, before));
    assert!(reference.wait().unwrap().success());
    assert_same_points(&sweep, &refdir, &out);
}

#[test]
fn a_task_killed_at_its_time_limit_resumes_from_its_finished_blocks() {
    if !cluster() {
        return;
    }
    let dir = tmp("timeout");
    // About 110 s of work on one CPU (2 points x 60 blocks of about 0.9 s) in one shard with a
    // 1-minute limit (Slurm's smallest; enforced some 60-80 s after the start): the task is
    // killed with most of its blocks done.
    let sweep = write_sweep(&dir, 480, 400.0, 2000);
    let limited = dir.join("limited.toml");
    std::fs::write(&limited, "time = \"1\"\nthreads = 1\n").unwrap();
    let unlimited = dir.join("unlimited.toml");
    std::fs::write(&unlimited, "threads = 1\n").unwrap();
    let out = dir.join("cluster");
    let cl = format!("{}", limited.display());
    let said = text(&ok(&mut slurm_cmd(
        &sweep,
        &out,
        1,
        &["--cluster", &cl, "--submit"],
    )));
    assert!(
        std::fs::read_to_string(out.join("ensemble.sbatch"))
            .unwrap()
            .contains("#SBATCH --time=1\n")
    );
    let array = job_ids(&said, "submitted array job ").remove(0);
    let refdir = dir.join("ref");
    let mut reference = spawn_reference(&sweep, &refdir);
    wait_gone(&[format!("{array}_0")], Duration::from_secs(200));
    assert_eq!(job_state(&format!("{array}_0")), "TIMEOUT");
    let before = shard_blocks(&out, 0, 1, 60);
    assert!(
        before > 0 && before < 120,
        "{before} blocks before the time limit"
    );
    let st = text(&ok(bin().args(["ensemble", "status"]).arg(&out)));
    assert!(
        st.contains(&format!("blocks: {before} of 120 done")),
        "{st}"
    );
    assert!(st.contains("failed shards: 0 of 1"), "{st}");
    // Resubmitted without the limit: it resumes from the finished blocks.
    let ul = format!("{}", unlimited.display());
    let again = text(&ok(&mut slurm_cmd(
        &sweep,
        &out,
        1,
        &["--cluster", &ul, "--submit"],
    )));
    let new_array = job_ids(&again, "submitted array job ").remove(0);
    let merge = job_ids(&again, "submitted job ").remove(0);
    wait_gone(std::slice::from_ref(&merge), Duration::from_secs(300));
    assert_eq!(job_state(&merge), "COMPLETED");
    let log = out.join(format!("slurm-{new_array}_0.log"));
    assert_eq!(block_counts(&log), (120 - before, before));
    assert!(reference.wait().unwrap().success());
    assert_same_points(&sweep, &refdir, &out);
}

/// A tiny manifest: two small ensembles, an analysis and a figure (as tests/reproduce.rs), and
/// the cluster settings beside it.
fn manifest_dir(name: &str) -> PathBuf {
    let dir = tmp(name);
    common::tiny_pipeline(&dir, 24, "root = \".\"\n\n[profile.quick]\n");
    std::fs::write(dir.join("slurm.toml"), "threads = 1\nshards = 2\n").unwrap();
    dir
}

fn reproduce(dir: &Path, extra: &[&str]) -> String {
    let o = common::reproduce_quick(dir, extra);
    assert!(o.status.success(), "{}", text(&o));
    text(&o)
}

/// Reconciles until every submitted stage is recorded; returns what every call printed.
fn reconcile_until_done(dir: &Path, limit: Duration) -> String {
    let t0 = Instant::now();
    let mut all = String::new();
    loop {
        let o = reproduce(dir, &["--executor", "slurm"]);
        all.push_str(&o);
        if o.contains("every submitted stage finished on the cluster") {
            return all;
        }
        assert!(t0.elapsed() < limit, "not done after {limit:?}:\n{all}");
        std::thread::sleep(Duration::from_secs(2));
    }
}

#[test]
fn reproduce_on_the_cluster_queues_the_graph_and_a_later_call_records_it_in_the_lock() {
    if !cluster() {
        return;
    }
    let dir = manifest_dir("reproduce");
    let first = reproduce(&dir, &["--executor", "slurm"]);
    for s in ["ensemble/a", "ensemble/b", "analyze/a", "figure/msd"] {
        assert!(first.contains(&format!("  {s}: stale")), "{first}");
    }
    // Each ensemble is an array of 2 shards and a stage job after it; the analysis waits for
    // ensemble/a's stage job, the figure for both.
    assert_eq!(job_ids(&first, "submitted array job ").len(), 2, "{first}");
    let analyze = first
        .lines()
        .find_map(|l| l.strip_prefix("  analyze/a: submitted job "))
        .and_then(|r| r.split(' ').next())
        .unwrap_or_else(|| panic!("{first}"))
        .to_string();
    let figure = first
        .lines()
        .find(|l| l.starts_with("  figure/msd: submitted job "))
        .unwrap_or_else(|| panic!("{first}"));
    assert!(figure.ends_with(&format!(", {analyze})")), "{figure}");
    // Every job finishes on its own; they write completion records, never the lock.
    let mut jobs = job_ids(&first, "submitted array job ");
    jobs.extend(job_ids(&first, "submitted job "));
    assert_eq!(jobs.len(), 6, "{first}");
    wait_gone(&jobs, Duration::from_secs(240));
    assert!(
        !dir.join("pipeline.quick.lock").exists(),
        "a job wrote the lock"
    );
    for s in ["ensemble_a", "ensemble_b", "analyze_a", "figure_msd"] {
        assert!(
            dir.join(format!("pipeline.quick.slurm/{s}.done")).is_file(),
            "{s}"
        );
    }
    let done = reconcile_until_done(&dir, Duration::from_secs(60));
    assert!(dir.join("pipeline.quick.lock").is_file());
    assert!(!dir.join("pipeline.quick.slurm/submission.toml").exists());
    let all = format!("{first}{done}");
    for s in ["ensemble/a", "ensemble/b", "analyze/a", "figure/msd"] {
        assert!(
            all.contains(&format!("{s}: finished on the cluster")),
            "{all}"
        );
    }
    assert!(dir.join("figures/msd.png").is_file());
    assert!(dir.join("tables/a/points.csv").is_file());
    // The lock is the single source of truth: a local run finds everything up to date.
    let local = reproduce(&dir, &[]);
    assert!(local.contains("0 of 4 stage(s) ran"), "{local}");
    let again = reproduce(&dir, &["--executor", "slurm"]);
    assert!(again.contains("nothing to submit"), "{again}");
}

#[test]
fn a_cancelled_stage_job_is_reported_failed_and_resubmitted_with_its_downstream() {
    if !cluster() {
        return;
    }
    let dir = manifest_dir("resubmit");
    let first = reproduce(&dir, &["--executor", "slurm"]);
    let analyze = first
        .lines()
        .find_map(|l| l.strip_prefix("  analyze/a: submitted job "))
        .and_then(|r| r.split(' ').next())
        .unwrap_or_else(|| panic!("{first}"))
        .to_string();
    ok(Command::new("scancel").arg(&analyze));
    wait_gone(std::slice::from_ref(&analyze), Duration::from_secs(30));
    let second = reproduce(&dir, &["--executor", "slurm"]);
    assert!(
        second.contains(&format!(
            "analyze/a: failed: job {analyze} ended without a readable completion record"
        )),
        "{second}"
    );
    assert!(second.contains("analyze/a: submitted job"), "{second}");
    assert!(second.contains("figure/msd: submitted job"), "{second}");
    assert!(!second.contains("ensemble/a: submitted"), "{second}");
    reconcile_until_done(&dir, Duration::from_secs(240));
    let local = reproduce(&dir, &[]);
    assert!(local.contains("0 of 4 stage(s) ran"), "{local}");
}

#[test]
fn bad_cluster_settings_and_another_shard_count_are_refused_before_anything_is_queued() {
    // No scheduler needed: both are refused before sbatch runs.
    let dir = tmp("refused");
    let sweep = write_sweep(&dir, 16, 1.0, 50);
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "partition = \"short\"\nthreads = 0\n").unwrap();
    let out = dir.join("out");
    let b = format!("{}", bad.display());
    let o = slurm_cmd(&sweep, &out, 2, &["--cluster", &b, "--submit"])
        .output()
        .unwrap();
    common::fails_with(
        &o,
        &["bad.toml: threads: 0: allowed: an integer in 1..=1024"],
    );
    let o = bin()
        .arg("reproduce")
        .arg(repo("pipelines/paper.toml"))
        .args(["--executor", "slurm", "--cluster"])
        .arg(&bad)
        .output()
        .unwrap();
    common::fails_with(&o, &["bad.toml: threads: 0"]);
    // A directory submitted with 2 shards keeps 2: its script is not rewritten for 3.
    ok(&mut slurm_cmd(&sweep, &out, 2, &[]));
    std::fs::write(
        out.join("slurm-jobs.toml"),
        "resubmit = \"x\"\nshards = 2\n\n[[array]]\njob = \"1\"\noffset = 0\ntasks = [0, 1]\n",
    )
    .unwrap();
    let before = std::fs::read_to_string(out.join("ensemble.sbatch")).unwrap();
    let o = slurm_cmd(&sweep, &out, 3, &["--submit"]).output().unwrap();
    common::fails_with(&o, &["submitted earlier with --shards 2"]);
    assert_eq!(
        before,
        std::fs::read_to_string(out.join("ensemble.sbatch")).unwrap()
    );
}
