//! Faults injected into every write path of `linkbots reproduce` (ensemble blocks, the point-file
//! merge, analysis tables, figures, movies, the pipeline's lock), on a tiny pipeline whose
//! outputs a clean run gives as the reference (`docs/reliability.md` lists the cases):
//!
//! - a full disk: the work directory is a tmpfs too small for the outputs, at sizes spread over
//!   the whole run, so the disk fills inside every kind of write;
//! - a read-only work directory (a read-only tmpfs mount; root ignores file modes);
//! - SIGKILL and SIGTERM at spread-out times;
//! - two writers of one directory at once.
//!
//! After each fault: the command fails with a message that names a file and no panic, no file
//! under its final name is half-written (every point file, table and PNG left behind reads back
//! whole), and a rerun finishes what is missing with outputs equal to the reference: the same
//! bytes for every table, figure, caption and movie, the same datasets for every point file
//! (whose `created` stamp is the only byte allowed to differ).
//!
//! The disk and read-only cases mount tmpfs, which needs root (CI runs as root); elsewhere they
//! say so and pass, except under `CI`, where a missing mount is a failure.
#![allow(clippy::unwrap_used)]

mod common;

use common::{bin, stderr};
use std::collections::BTreeMap;
use std::hash::{Hash, Hasher};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// The stages under test: the tiny pipeline's two ensembles, analysis and figure, and a movie.
const MOVIE_STAGE: &str = r#"
[[stage]]
name = "movie/a"
kind = "movie"
inputs = ["runs/a"]
outputs = ["movies/a.mp4", "movies/a.md"]
caption = "fault test"
speed = 2
width = 160
tiles = [{input = 1, point = 0, seed = 0, label = "a"}]
"#;

/// A tiny pipeline in a fresh `dir` with `seeds` seeds per sweep (8 per block).
fn pipeline(name: &str, seeds: u64) -> PathBuf {
    let dir = common::fresh_dir("faults", name);
    common::tiny_pipeline(
        &dir,
        seeds,
        &format!("description = \"faults\"\nroot = \".\"\n\n[profile.quick]\nseeds = {seeds}\n"),
    );
    let mut m = std::fs::read_to_string(dir.join("pipeline.toml")).unwrap();
    m.push_str(MOVIE_STAGE);
    std::fs::write(dir.join("pipeline.toml"), m).unwrap();
    dir
}

fn reproduce(dir: &Path, workdir: &Path) -> Command {
    let mut c = bin();
    c.arg("reproduce")
        .arg(dir.join("pipeline.toml"))
        .args(["--profile", "quick", "--workdir"])
        .arg(workdir);
    c
}

fn run(c: &mut Command) -> Output {
    c.output().unwrap()
}

/// What a finished work directory holds, for comparison with the reference: every file by its
/// path relative to `w`, as a hash of its bytes, except point and block files (their datasets and scene,
/// read back: the `created` stamp differs between writes) and the pipeline's lock (it records
/// the point files' hashes, stamps included).
fn outputs(w: &Path) -> BTreeMap<String, u64> {
    let mut files = BTreeMap::new();
    collect(w, w, &mut files);
    files
}

fn collect(root: &Path, p: &Path, out: &mut BTreeMap<String, u64>) {
    if p.is_dir() {
        for e in std::fs::read_dir(p).unwrap() {
            collect(root, &e.unwrap().path(), out);
        }
        return;
    }
    let rel = p.strip_prefix(root).unwrap().display().to_string();
    if rel.ends_with(".lock") || rel.contains(".partial") {
        return;
    }
    let bytes = if rel.ends_with(".h5") {
        let pf = linkbots_ensemble::pointfile::read_point(p)
            .unwrap_or_else(|e| panic!("{rel} does not read back: {e}"));
        format!("{:?} {:?} {}", pf.records, pf.time, pf.scene_text).into_bytes()
    } else {
        std::fs::read(p).unwrap()
    };
    // std's default hasher has fixed keys: the same bytes give the same hash in one process.
    let mut h = std::collections::hash_map::DefaultHasher::new();
    bytes.hash(&mut h);
    out.insert(rel, h.finish());
}

/// Everything a fault left under a final name reads back whole: point files through the
/// reader, PNGs to their end chunk, tables through the tables reader. `.partial` files are
/// unfinished writes no reader opens.
fn nothing_half_written(w: &Path) -> usize {
    let mut checked = 0;
    let mut stack = vec![w.to_path_buf()];
    while let Some(p) = stack.pop() {
        if p.is_dir() {
            stack.extend(std::fs::read_dir(&p).unwrap().map(|e| e.unwrap().path()));
            continue;
        }
        let name = p.display().to_string();
        if name.ends_with(".partial") || name.contains(".partial.") || name.contains("/parts/") {
            continue;
        }
        if name.ends_with(".h5") {
            linkbots_ensemble::pointfile::read_point(&p)
                .unwrap_or_else(|e| panic!("half-written point file under its name: {e}"));
        } else if name.ends_with(".png") {
            let b = std::fs::read(&p).unwrap();
            assert!(
                b.ends_with(&[0xAE, 0x42, 0x60, 0x82]),
                "half-written PNG: {name}"
            );
        } else if name.ends_with(".csv") {
            linkbots_tables::Table::read(&p)
                .unwrap_or_else(|e| panic!("half-written table under its name: {e}"));
        } else if name.ends_with(".parquet") {
            let b = std::fs::read(&p).unwrap();
            assert!(
                b.starts_with(b"PAR1") && b.ends_with(b"PAR1"),
                "half-written Parquet: {name}"
            );
        }
        checked += 1;
    }
    checked
}

/// A tmpfs mounted at `at` for as long as it lives.
struct Mount(PathBuf);

impl Mount {
    /// Mounts tmpfs with `opts` (e.g. `size=64k`) at `at`; `None` where this process may not
    /// mount (not root), which fails the test under CI.
    fn tmpfs(at: &Path, opts: &str) -> Option<Mount> {
        std::fs::create_dir_all(at).unwrap();
        let o = Command::new("mount")
            .args(["-t", "tmpfs", "-o", opts, "tmpfs"])
            .arg(at)
            .output();
        match o {
            Ok(o) if o.status.success() => Some(Mount(at.to_path_buf())),
            other => {
                let why = match other {
                    Ok(o) => stderr(&o),
                    Err(e) => e.to_string(),
                };
                assert!(
                    std::env::var_os("CI").is_none(),
                    "CI runs the fault tests as root: cannot mount tmpfs at {}: {why}",
                    at.display()
                );
                eprintln!("skipped: cannot mount tmpfs (not root?): {why}");
                None
            }
        }
    }

    fn remount(&self, opts: &str) {
        let o = Command::new("mount")
            .args(["-o", &format!("remount,{opts}")])
            .arg(&self.0)
            .output()
            .unwrap();
        assert!(o.status.success(), "remount {opts}: {}", stderr(&o));
    }
}

impl Drop for Mount {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg("-l").arg(&self.0).output();
    }
}

/// The failure every fault must give: non-zero exit, no panic, a message naming a file under
/// `w` and containing `why`.
fn failed_cleanly(o: &Output, w: &Path, why: &str) {
    let e = stderr(o);
    assert!(
        !o.status.success(),
        "succeeded: {}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert!(!e.contains("panicked"), "panic: {e}");
    assert!(e.contains(&w.display().to_string()), "names no file: {e}");
    assert!(e.contains(why), "lacks {why:?}: {e}");
}

fn reference(dir: &Path) -> (BTreeMap<String, u64>, u64) {
    let w = dir.join("reference");
    let o = run(&mut reproduce(dir, &w));
    assert!(o.status.success(), "{}", stderr(&o));
    let files = outputs(&w);
    let bytes = files
        .keys()
        .map(|k| std::fs::metadata(w.join(k)).map_or(0, |m| m.len()))
        .sum();
    (files, bytes)
}

/// A full disk, two ways. (1) The whole run on a disk of 1/6 to 5/6 of its outputs: the
/// ensembles' block writes and merges meet ENOSPC (or the run is refused up front, when the
/// ensemble's estimate does not fit). (2) Each later stage (the analysis, the figure, the movie)
/// alone on a disk with its inputs and 4, 16 or 48 KiB to spare: the disk fills inside the
/// tables, the PNG or SVG, the caption or the movie. Each fault fails naming its file, leaves
/// nothing half-written under a final name, and a rerun with room gives the reference.
#[test]
fn a_full_disk_anywhere_loses_nothing_and_the_rerun_equals_the_reference() {
    let dir = pipeline("full", 16);
    let (want, bytes) = reference(&dir);
    let mut enospc: Vec<String> = Vec::new();
    let mut case = 0;
    let check = |w: &Path, m: &Mount, o: Output, enospc: &mut Vec<String>| {
        let e = stderr(&o);
        if o.status.success() {
            // It fitted after all (tmpfs rounds sizes up to pages).
        } else if e.contains("nothing was run") {
            // Refused up front: the ensemble's estimate did not fit (resource limits).
            failed_cleanly(&o, w, "is free there");
        } else {
            failed_cleanly(&o, w, "No space left on device");
            enospc.push(e.lines().last().unwrap_or_default().to_string());
        }
        nothing_half_written(w);
        m.remount("size=256m");
        let o = run(&mut reproduce(&dir, w));
        assert!(
            o.status.success(),
            "rerun after the disk was freed: {}",
            stderr(&o)
        );
        assert_eq!(
            outputs(w),
            want,
            "rerun after a full disk ({})",
            w.display()
        );
    };
    for k in 1..=5u64 {
        case += 1;
        let w = dir.join(format!("disk-{case}"));
        let pages = (bytes * k / 6).div_ceil(4096).max(1);
        let Some(m) = Mount::tmpfs(&w, &format!("size={}k", pages * 4)) else {
            return;
        };
        let o = run(&mut reproduce(&dir, &w));
        check(&w, &m, o, &mut enospc);
    }
    for stage in ["analyze/a", "figure/msd", "movie/a"] {
        for spare_kib in [4u64, 16, 48] {
            case += 1;
            let w = dir.join(format!("disk-{case}"));
            let Some(m) = Mount::tmpfs(&w, "size=256m") else {
                return;
            };
            let o = run(reproduce(&dir, &w).args(["--only", "ensemble/a", "--only", "ensemble/b"]));
            assert!(o.status.success(), "{}", stderr(&o));
            if stage == "figure/msd" {
                let o = run(reproduce(&dir, &w).args(["--only", "analyze/a"]));
                assert!(o.status.success(), "{}", stderr(&o));
            }
            m.remount(&format!("size={}k", used_kib(&w) + spare_kib));
            let o = run(reproduce(&dir, &w).args(["--only", stage]));
            check(&w, &m, o, &mut enospc);
        }
    }
    eprintln!(
        "{case} full-disk cases, {} met ENOSPC:\n{}",
        enospc.len(),
        enospc.join("\n")
    );
    for kind in [
        "block-",
        "point-0000.h5",
        "tables/a/",
        "figures/msd.",
        "movies/a.",
    ] {
        assert!(
            enospc.iter().any(|e| e.contains(kind)),
            "no case filled the disk while writing {kind}: {enospc:#?}"
        );
    }
}

/// KiB used on the file system of `w` (`df`).
fn used_kib(w: &Path) -> u64 {
    let o = Command::new("df").args(["-Pk"]).arg(w).output().unwrap();
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    text.lines()
        .nth(1)
        .unwrap()
        .split_whitespace()
        .nth(2)
        .unwrap()
        .parse()
        .unwrap()
}

/// A read-only work directory, before anything was written and after the ensembles were:
/// refused naming the file, nothing lost, and the rerun once it is writable equals the reference.
#[test]
fn a_read_only_workdir_is_refused_and_the_rerun_equals_the_reference() {
    let dir = pipeline("readonly", 16);
    let (want, _) = reference(&dir);
    let w = dir.join("ro");
    let Some(m) = Mount::tmpfs(&w, "size=64m") else {
        return;
    };
    m.remount("ro");
    failed_cleanly(&run(&mut reproduce(&dir, &w)), &w, "Read-only file system");
    m.remount("rw");
    let o = run(reproduce(&dir, &w).args(["--only", "ensemble/a"]));
    assert!(o.status.success(), "{}", stderr(&o));
    m.remount("ro");
    failed_cleanly(&run(&mut reproduce(&dir, &w)), &w, "Read-only file system");
    let kept = nothing_half_written(&w);
    assert!(kept >= 1, "the finished ensemble is gone");
    m.remount("rw");
    let o = run(&mut reproduce(&dir, &w));
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(outputs(&w), want);
}

/// The pipeline's lock cannot be replaced (its temporary name is taken by a directory, as a
/// write that keeps failing would leave it): the stage that just finished fails naming the lock,
/// its outputs are not recorded, and the rerun redoes that stage and equals the reference.
#[test]
fn a_lock_that_cannot_be_written_loses_nothing() {
    let dir = pipeline("lock", 16);
    let (want, _) = reference(&dir);
    let w = dir.join("w");
    std::fs::create_dir_all(w.join("pipeline.quick.lock.partial/x")).unwrap();
    let o = run(&mut reproduce(&dir, &w));
    failed_cleanly(&o, &w, "pipeline.quick.lock: cannot write lock file");
    nothing_half_written(&w);
    std::fs::remove_dir_all(w.join("pipeline.quick.lock.partial")).unwrap();
    let o = run(&mut reproduce(&dir, &w));
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(outputs(&w), want);
}

/// The times at which the kills land: spread over the reference run's length by a fixed
/// sequence (a Weyl sequence of the golden ratio), so the cases are the same on every machine
/// relative to its own speed, and cover early, middle and late.
fn kill_times(total: Duration, n: usize) -> Vec<Duration> {
    (1..=n)
        .map(|i| total.mul_f64((i as f64 * 0.618_033_988_75).fract() * 0.95))
        .collect()
}

fn signal(child: &Child, sig: &str) {
    let o = Command::new("kill")
        .args([sig, &child.id().to_string()])
        .output()
        .unwrap();
    assert!(o.status.success(), "kill {sig}: {}", stderr(&o));
}

/// SIGKILL and SIGTERM (alternately) at eight spread-out points of a reproduce: each rerun
/// finishes what is missing and equals the reference.
#[test]
fn sigkill_and_sigterm_anywhere_then_a_rerun_equals_the_reference() {
    let dir = pipeline("kill", 64);
    let t0 = Instant::now();
    let (want, _) = reference(&dir);
    let total = t0.elapsed();
    let mut landed = 0;
    for (i, at) in kill_times(total, 8).into_iter().enumerate() {
        let w = dir.join(format!("kill-{i}"));
        let mut child = reproduce(&dir, &w)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(at);
        signal(&child, if i % 2 == 0 { "-KILL" } else { "-TERM" });
        let status = child.wait().unwrap();
        if !status.success() {
            landed += 1;
        }
        nothing_half_written(&w);
        let o = run(&mut reproduce(&dir, &w));
        assert!(
            o.status.success(),
            "rerun after a kill at {at:?}: {}",
            stderr(&o)
        );
        assert_eq!(outputs(&w), want, "rerun after a kill at {at:?}");
    }
    assert!(
        landed >= 6,
        "only {landed} of 8 kills landed before the run ended"
    );
}

/// Waits until `path` exists (a running writer has started), at most 60 s.
fn wait_for(path: &Path) {
    let t0 = Instant::now();
    while !path.exists() && t0.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(path.exists(), "{} never appeared", path.display());
}

/// Two writers of one directory: a second `reproduce` of one profile while one runs is refused
/// naming its lock and saying what to do, and so is an `ensemble run` into a directory another
/// process is writing; shards of one sweep share a directory. The first writer's results equal
/// a run alone. The ensemble (the wall scene, 256 seeds x 30 s) runs for seconds, so the second
/// writers start while the first runs.
#[test]
fn a_second_writer_of_one_directory_is_refused_and_the_first_is_unharmed() {
    let dir = common::fresh_dir("faults", "two");
    std::fs::copy(
        common::repo("pipelines/scenes/wall.toml"),
        dir.join("wall.toml"),
    )
    .unwrap();
    let sweep = dir.join("wall-sweep.toml");
    std::fs::write(
        &sweep,
        "scene = \"wall.toml\"\nseeds = 256\nduration = 30\nrecord_every = 100\n\n[[point]]\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("pipeline.toml"),
        "root = \".\"\n\n[profile.quick]\n\n[[stage]]\nname = \"ensemble/w\"\nkind = \"ensemble\"\n\
         inputs = [\"wall-sweep.toml\"]\noutputs = [\"runs/w\"]\n",
    )
    .unwrap();
    let alone = dir.join("alone");
    let ensemble = |out: &Path, extra: &[&str]| {
        let mut c = bin();
        c.args(["ensemble", "run"])
            .arg(&sweep)
            .arg("--out")
            .arg(out)
            .args(extra);
        c
    };
    let o = run(&mut ensemble(&alone, &[]));
    assert!(o.status.success(), "{}", stderr(&o));

    let w = dir.join("w");
    let first = reproduce(&dir, &w)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for(&w.join("runs/w/.writer.lock"));
    let o = run(&mut reproduce(&dir, &w));
    let e = stderr(&o);
    assert!(
        !o.status.success() && e.contains("another linkbots reproduce"),
        "{e}"
    );
    assert!(e.contains(".writer.lock"), "{e}");
    let o = run(&mut ensemble(&w.join("runs/w"), &[]));
    let e = stderr(&o);
    assert!(
        !o.status.success() && e.contains("another linkbots process is writing this directory"),
        "{e}"
    );
    assert!(e.contains("finished blocks are kept"), "{e}");
    let out = first.wait_with_output().unwrap();
    assert!(out.status.success(), "the first writer: {}", stderr(&out));
    let points = |d: &Path| {
        let mut o = outputs(d);
        o.retain(|k, _| k.ends_with(".h5"));
        o
    };
    assert_eq!(points(&w.join("runs/w")), points(&alone));

    // Shards of one sweep run side by side (a shared lock), then merge to the same points.
    let s = dir.join("shards");
    let spawn = |shard: &str| {
        ensemble(&s, &["--shard", shard])
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (spawn("0/2"), spawn("1/2"));
    for c in [a, b] {
        let o = c.wait_with_output().unwrap();
        assert!(o.status.success(), "a shard: {}", stderr(&o));
    }
    let o = run(bin().args(["ensemble", "merge"]).arg(&s));
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(points(&s), points(&alone));
}

/// A damaged point file is refused by the analysis with what to do; an unfinished ensemble
/// (fewer point files than its sweep has points) is refused rather than analysed as the sweep.
#[test]
fn damaged_and_unfinished_ensembles_are_refused_with_what_to_do() {
    let dir = pipeline("damaged", 8);
    let w = dir.join("w");
    let o = run(reproduce(&dir, &w).args(["--only", "ensemble/a"]));
    assert!(o.status.success(), "{}", stderr(&o));
    let point = w.join("runs/a/point-0000.h5");
    let bytes = std::fs::read(&point).unwrap();
    std::fs::write(&point, &bytes[..bytes.len() / 2]).unwrap();
    let analyze = |out: &str| {
        run(bin()
            .arg("analyze")
            .arg(w.join("runs/a"))
            .arg("--out")
            .arg(w.join(out)))
    };
    let o = analyze("t1");
    let e = stderr(&o);
    assert!(!o.status.success() && e.contains("point-0000.h5"), "{e}");
    assert!(
        e.contains("delete it and run `linkbots ensemble run`"),
        "{e}"
    );
    // A sweep of two points with only the first point file left: unfinished, not "one point".
    let two = dir.join("sweeps/two.toml");
    let text = std::fs::read_to_string(dir.join("sweeps/a.toml")).unwrap();
    std::fs::write(&two, text.replace("[[point]]\n", "[[point]]\n[[point]]\n")).unwrap();
    let out = w.join("runs/two");
    let o = run(bin()
        .args(["ensemble", "run"])
        .arg(&two)
        .arg("--out")
        .arg(&out));
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::remove_file(out.join("point-0001.h5")).unwrap();
    let o = run(bin()
        .arg("analyze")
        .arg(&out)
        .arg("--out")
        .arg(w.join("t2")));
    let e = stderr(&o);
    assert!(!o.status.success(), "an unfinished ensemble was analysed");
    assert!(
        e.contains("1 of 2 point files: the ensemble is unfinished"),
        "{e}"
    );
}
