//! `linkbots ensemble` end to end: point files read back, are bit-identical across thread
//! counts, interruptions (shard subsets, deleted files, SIGKILL) and shards + merge (run through
//! the generated Slurm script), corrupt files are reported by name, bad input fails clearly.
#![allow(clippy::unwrap_used)]

mod common;

use common::{bin, fails_with, ok, repo, stderr};
use linkbots_h5::{Attr, H5Reader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The small test sweep: 2 points x 12 seeds (blocks of 8 + 4) x 1 s of the wall scene.
/// A fresh directory per test.
fn tmp(name: &str) -> PathBuf {
    common::fresh_dir("ens", name)
}

fn small_sweep(extra: &str) -> String {
    format!(
        "scene = {:?}\nseeds = 12\nbase_seed = 3\nduration = 1.0\nrecord_every = 50\nfull_tracks = 2\n{extra}\n[grid]\nlinkbot.0.theta_c = [40, 50]\n",
        repo("pipelines/scenes/wall.toml").display().to_string()
    )
}

fn write_sweep(dir: &Path, text: &str) -> PathBuf {
    let p = dir.join("sweep.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn ensemble(sweep: &Path, out: &Path, args: &[&str]) -> Command {
    let mut c = bin();
    c.arg("ensemble")
        .arg("run")
        .arg(sweep)
        .arg("--out")
        .arg(out)
        .args(args);
    c
}

const DATASETS: &[&str] = &[
    "runs/seed_index",
    "runs/status",
    "runs/failure_step",
    "runs/failure_bot",
    "runs/valid_frames",
    "step",
    "time",
    "centre/value",
    "events/touched_surface",
    "events/left_surface",
    "events/reached_boundary",
    "events/centre_crossed_wall",
    "events/chain_crossed_wall",
    "full/linkbot0/position",
    "full/linkbot0/heading",
];

/// (dataset or attribute, shape, bit patterns) of every dataset and checked attribute.
type Contents = Vec<(String, Vec<usize>, Vec<u64>)>;

/// Every dataset of a point file as (shape, bit patterns), plus the attributes that must not
/// depend on how the file was produced (everything but `created` and the sweep file path).
fn contents(path: &Path) -> Contents {
    let r = H5Reader::open(path).unwrap();
    let mut v = Vec::new();
    for d in DATASETS {
        if let Ok((s, x)) = r.f64s(d) {
            v.push((d.to_string(), s, x.iter().map(|f| f.to_bits()).collect()));
        } else {
            let (s, x) = r.i64s(d).unwrap();
            v.push((d.to_string(), s, x.iter().map(|&i| i as u64).collect()));
        }
    }
    for a in ["scene_text", "sweep_fingerprint", "seeds", "dt", "kind"] {
        v.push((
            format!("@{a} = {:?}", r.attr("", a).unwrap()),
            vec![],
            vec![],
        ));
    }
    v
}

fn all_points(out: &Path) -> Vec<Contents> {
    (0..2)
        .map(|p| contents(&out.join(format!("point-{p:04}.h5"))))
        .collect()
}

/// The reference: one uninterrupted run on 1 thread.
fn reference(dir: &Path, sweep: &Path) -> Vec<Contents> {
    let out = dir.join("ref");
    ok(&mut ensemble(sweep, &out, &["--threads", "1"]));
    all_points(&out)
}

#[test]
fn point_file_reads_back_with_the_rust_reader() {
    let dir = tmp("read");
    let sweep = write_sweep(&dir, &small_sweep(""));
    let out = dir.join("out");
    // The short form `linkbots ensemble SWEEP --out DIR` works too.
    ok(bin().arg("ensemble").arg(&sweep).arg("--out").arg(&out));
    assert!(!out.join("parts").exists(), "block files are merged away");
    assert!(out.join("sweep.lock").exists());
    let r = H5Reader::open(&out.join("point-0001.h5")).unwrap();
    let (shape, centre) = r.f64s("centre/value").unwrap();
    assert_eq!(shape, vec![12, 21, 1, 3]);
    assert!(centre.iter().all(|v| v.is_finite()));
    let (fshape, _) = r.f64s("full/linkbot0/position").unwrap();
    assert_eq!(fshape, vec![2, 21, 7, 2]);
    let (_, status) = r.i64s("runs/status").unwrap();
    assert_eq!(status, vec![0; 12]);
    let (_, seeds) = r.i64s("runs/seed_index").unwrap();
    assert_eq!(seeds, (0..12).collect::<Vec<i64>>());
    let (cs, _) = r.f64s("events/chain_crossed_wall").unwrap();
    assert_eq!(cs, vec![12, 1, 1]);
    let (_, touched) = r.f64s("events/touched_surface").unwrap();
    assert!(
        touched
            .iter()
            .all(|&t| t == -1.0 || (0.0..=1.0).contains(&t))
    );
    assert_eq!(
        r.attr("point", "linkbot.0.theta_c").unwrap(),
        Attr::F64(50.0)
    );
    assert_eq!(
        r.attr("parameters", "linkbot0.theta_c").unwrap(),
        Attr::F64(50.0)
    );
    assert_eq!(
        r.attr("parameters", "integrator.duration").unwrap(),
        Attr::F64(1.0)
    );
    assert_eq!(r.attr("", "dt").unwrap(), Attr::F64(1e-3));
    assert_eq!(r.attr("", "seeds").unwrap(), Attr::I64s((0..12).collect()));
    assert_eq!(r.attr("", "base_seed").unwrap(), Attr::I64(3));
    assert_eq!(
        r.attr("", "sweep_text").unwrap(),
        Attr::Str(std::fs::read_to_string(&sweep).unwrap())
    );
    let Attr::Str(scene) = r.attr("", "scene_text").unwrap() else {
        panic!()
    };
    assert!(scene.contains("theta_c = 50"), "{scene}");
    assert!(matches!(r.attr("", "created").unwrap(), Attr::Str(_)));
    assert!(matches!(
        r.attr("", "linkbots_version").unwrap(),
        Attr::Str(_)
    ));

    // Run identity: (point 0, seed index k) is exactly `simulate --seed base_seed --replica k`
    // of the point's scene (point 0 is the scene file's own theta_c = 40).
    let r0 = H5Reader::open(&out.join("point-0000.h5")).unwrap();
    let (_, c0) = r0.f64s("centre/value").unwrap();
    let one = dir.join("one.h5");
    ok(bin()
        .arg("simulate")
        .arg(repo("pipelines/scenes/wall.toml"))
        .args([
            "--seed",
            "3",
            "--replica",
            "5",
            "--duration",
            "1",
            "--record-every",
            "50",
            "--out",
        ])
        .arg(&one));
    let s = H5Reader::open(&one).unwrap();
    let (_, pos) = s.f64s("particles/linkbot0/position/value").unwrap();
    let (_, head) = s.f64s("particles/linkbot0/heading/value").unwrap();
    for f in 0..21 {
        let e = (5 * 21 + f) * 3;
        assert_eq!(c0[e], pos[(f * 7 + 3) * 2], "x frame {f}");
        assert_eq!(c0[e + 1], pos[(f * 7 + 3) * 2 + 1], "y frame {f}");
        assert_eq!(c0[e + 2], head[f * 7 + 3], "heading frame {f}");
    }
    // Common random numbers: seed k starts from the same jittered position at every point.
    for k in 0..12 {
        let e = k * 21 * 3;
        assert_eq!(c0[e..e + 2], centre[e..e + 2], "seed {k}");
    }
}

#[test]
fn threads_1_and_2_give_bit_identical_point_files() {
    let dir = tmp("threads");
    let sweep = write_sweep(&dir, &small_sweep(""));
    let a = reference(&dir, &sweep);
    let out = dir.join("two");
    ok(&mut ensemble(&sweep, &out, &["--threads", "2"]));
    assert_eq!(a, all_points(&out));
}

#[test]
fn interrupted_and_resumed_equals_uninterrupted() {
    let dir = tmp("resume");
    let sweep = write_sweep(&dir, &small_sweep(""));
    let want = reference(&dir, &sweep);
    // Only part of the work, then the rest.
    let out = dir.join("partial");
    ok(&mut ensemble(&sweep, &out, &["--shard", "1/3"]));
    assert!(!out.join("point-0000.h5").exists());
    let o = ok(&mut ensemble(&sweep, &out, &["--threads", "2"]));
    assert!(stderr(&o).contains("already on disk"), "{}", stderr(&o));
    assert_eq!(want, all_points(&out));
    // A deleted point file and a stale .partial are recomputed / removed.
    std::fs::remove_file(out.join("point-0001.h5")).unwrap();
    std::fs::write(out.join("point-0001.h5.partial"), b"half").unwrap();
    let o = ok(&mut ensemble(&sweep, &out, &[]));
    assert!(
        stderr(&o).contains("12 runs done, 12 already on disk"),
        "{}",
        stderr(&o)
    );
    assert!(!out.join("point-0001.h5.partial").exists());
    assert_eq!(want, all_points(&out));
}

#[test]
fn killed_with_sigkill_and_rerun_equals_uninterrupted() {
    let dir = tmp("kill");
    // Longer runs so the kill lands mid-sweep: 2 points x 8 blocks x 20 s on one thread.
    let text = small_sweep("")
        .replace("seeds = 12", "seeds = 64")
        .replace("duration = 1.0", "duration = 20.0");
    let sweep = write_sweep(&dir, &text);
    let ref_out = dir.join("ref");
    ok(&mut ensemble(&sweep, &ref_out, &["--threads", "1"]));
    let out = dir.join("killed");
    let mut child = ensemble(&sweep, &out, &["--threads", "1"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    let first = out.join("parts/point-0000/block-0000.h5");
    while !first.exists() && t0.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL on Unix
    child.wait().unwrap();
    let killed_early = !out.join("point-0001.h5").exists();
    ok(&mut ensemble(&sweep, &out, &["--threads", "2"]));
    for p in 0..2 {
        let f = format!("point-{p:04}.h5");
        assert_eq!(contents(&ref_out.join(&f)), contents(&out.join(&f)), "{f}");
    }
    assert!(
        killed_early,
        "the sweep finished before the kill; make it longer"
    );
}

#[test]
fn two_shards_from_the_slurm_script_then_merge_equal_one_job() {
    let dir = tmp("shards");
    let sweep = write_sweep(&dir, &small_sweep(""));
    let want = reference(&dir, &sweep);
    let out = dir.join("sharded");
    ok(bin()
        .args(["ensemble", "slurm"])
        .arg(&sweep)
        .args(["--shards", "2", "--out"])
        .arg(&out));
    let script = out.join("ensemble.sbatch");
    let text = std::fs::read_to_string(&script).unwrap();
    let array = text
        .lines()
        .find_map(|l| l.strip_prefix("#SBATCH --array="))
        .unwrap();
    let (lo, hi) = array.split_once('-').unwrap();
    let (lo, hi): (usize, usize) = (lo.parse().unwrap(), hi.parse().unwrap());
    assert_eq!((lo, hi), (0, 1));
    // Slurm is not installed: run each array task's command as Slurm would, by running the
    // script with SLURM_ARRAY_TASK_ID set.
    for task in lo..=hi {
        ok(Command::new("bash")
            .arg(&script)
            .env("SLURM_ARRAY_TASK_ID", task.to_string())
            .env("SLURM_CPUS_PER_TASK", "1"));
    }
    assert!(
        !out.join("point-0000.h5").exists(),
        "shards leave merging to merge"
    );
    ok(bin().args(["ensemble", "merge"]).arg(&out));
    assert_eq!(want, all_points(&out));
    assert!(!out.join("parts").exists());
}

#[test]
fn corrupt_block_and_point_files_are_reported_by_name() {
    let dir = tmp("corrupt");
    let sweep = write_sweep(&dir, &small_sweep(""));
    let out = dir.join("out");
    ok(&mut ensemble(&sweep, &out, &["--shard", "0/2"]));
    let block = out.join("parts/point-0000/block-0000.h5");
    let bytes = std::fs::read(&block).unwrap();
    std::fs::write(&block, &bytes[..bytes.len() / 2]).unwrap();
    let o = ensemble(&sweep, &out, &[]).output().unwrap();
    fails_with(&o, &["block-0000.h5", "not used"]);
    // Garbage instead of a point file.
    std::fs::remove_file(&block).unwrap();
    ok(&mut ensemble(&sweep, &out, &[]));
    std::fs::write(out.join("point-0001.h5"), b"not hdf5").unwrap();
    let o = ensemble(&sweep, &out, &[]).output().unwrap();
    fails_with(&o, &["point-0001.h5", "delete it"]);
}

#[test]
fn a_different_sweep_into_the_same_directory_is_refused() {
    let dir = tmp("mix");
    let sweep = write_sweep(&dir, &small_sweep(""));
    let out = dir.join("out");
    ok(&mut ensemble(&sweep, &out, &[]));
    let other = dir.join("other.toml");
    std::fs::write(&other, small_sweep("").replace("[40, 50]", "[40, 60]")).unwrap();
    let o = ensemble(&other, &out, &[]).output().unwrap();
    fails_with(&o, &["refusing to mix results", "sweep.lock"]);
    // A different seed count is a different sweep too.
    let o = ensemble(&sweep, &out, &["--seeds", "16"]).output().unwrap();
    fails_with(&o, &["refusing to mix results"]);
}

#[test]
fn bad_sweeps_fail_with_clear_messages() {
    let dir = tmp("bad");
    let out = dir.join("out");
    let case = |name: &str, text: String, args: &[&str], needles: &[&str]| {
        let p = dir.join(format!("{name}.toml"));
        std::fs::write(&p, text).unwrap();
        let o = ensemble(&p, &out, args).output().unwrap();
        let mut n = needles.to_vec();
        n.push(name);
        fails_with(&o, &n);
    };
    let base = small_sweep("");
    case(
        "unknown-param",
        base.replace("linkbot.0.theta_c", "linkbot.0.theta_x"),
        &[],
        &["linkbot.0.theta_x", "unknown", "theta_c"],
    );
    case(
        "bad-index",
        base.replace("linkbot.0.theta_c", "linkbot.2.theta_c"),
        &[],
        &["linkbot.2.theta_c", "1 entries"],
    );
    case(
        "out-of-range",
        base.replace("[40, 50]", "[40, 200]"),
        &[],
        &["linkbot.0.theta_c = 200", "(0, 180]"],
    );
    case(
        "empty-grid",
        base.replace("linkbot.0.theta_c = [40, 50]", ""),
        &[],
        &["empty grid"],
    );
    case(
        "empty-list",
        base.replace("[40, 50]", "[]"),
        &[],
        &["empty list"],
    );
    case(
        "zero-seeds",
        base.replace("seeds = 12", "seeds = 0"),
        &[],
        &["seeds = 0", "[1, "],
    );
    let o = ensemble(&write_sweep(&dir, &base), &out, &["--seeds", "0"])
        .output()
        .unwrap();
    fails_with(&o, &["--seeds 0", "allowed"]);
    case(
        "unknown-key",
        base.replace("full_tracks", "full_trax"),
        &[],
        &["full_trax", "unknown key"],
    );
    case(
        "dt-too-big",
        base.replace("duration = 1.0", "duration = 1.0\ndt = 0.01"),
        &[],
        &["dt", "stability limit"],
    );
    assert!(!out.exists(), "nothing is created for a rejected sweep");
}

#[test]
fn unwritable_output_fails_clearly_and_keeps_finished_runs() {
    let dir = tmp("unwritable");
    let sweep = write_sweep(&dir, &small_sweep(""));
    // An output directory under a regular file cannot be created (even as root).
    let file = dir.join("a-file");
    std::fs::write(&file, b"x").unwrap();
    let o = ensemble(&sweep, &file.join("out"), &[]).output().unwrap();
    fails_with(&o, &["a-file/out", "cannot create output directory"]);
    // Point 1's block directory is blocked by a file: point 0 finishes, the error names the
    // path, and a rerun after clearing it keeps point 0's runs.
    let out = dir.join("out");
    std::fs::create_dir_all(out.join("parts")).unwrap();
    std::fs::write(out.join("parts/point-0001"), b"x").unwrap();
    let o = ensemble(&sweep, &out, &["--threads", "1"])
        .output()
        .unwrap();
    fails_with(&o, &["parts/point-0001"]);
    // Point 0 was merged into its point file as soon as its last block was written.
    assert!(out.join("point-0000.h5").exists());
    assert!(!out.join("parts/point-0000").exists());
    std::fs::remove_file(out.join("parts/point-0001")).unwrap();
    let o = ok(&mut ensemble(&sweep, &out, &["--threads", "1"]));
    assert!(
        stderr(&o).contains("12 runs done, 12 already on disk"),
        "{}",
        stderr(&o)
    );
    assert_eq!(reference(&dir, &sweep), all_points(&out));
}

/// Python users read point files without our code.
#[test]
fn point_file_opens_in_h5py() {
    let dir = tmp("h5py");
    let sweep = write_sweep(&dir, &small_sweep(""));
    let out = dir.join("out");
    ok(&mut ensemble(&sweep, &out, &[]));
    let ci = std::env::var_os("CI").is_some();
    let have = Command::new("python3")
        .args(["-c", "import h5py"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !have {
        assert!(
            !ci,
            "h5py missing under CI: bash scripts/setup-test-tools.sh"
        );
        eprintln!("SKIP h5py: not installed");
        return;
    }
    let py = r#"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
c = f["centre/value"][...]
assert c.shape == (12, 21, 1, 3), c.shape
assert np.isfinite(c).all()
assert (f["runs/status"][...] == 0).all()
assert f["full/linkbot0/position"].shape == (2, 21, 7, 2)
assert f["point"].attrs["linkbot.0.theta_c"] == 50.0
assert f.attrs["dt"] == 1e-3 and "theta_c = 50" in f.attrs["scene_text"]
assert list(f.attrs["seeds"]) == list(range(12))
t = f["events/touched_surface"][...]
assert t.shape == (12, 1)
print("h5py ok")
"#;
    ok(Command::new("python3")
        .args(["-c", py])
        .arg(out.join("point-0001.h5")));
}

/// A run re-simulated from a point file's own scene and seed (`linkbots_formats::replay`, what
/// `linkbots inspect` draws for seeds beyond `full_tracks`) is bit-identical to the full tracks
/// the ensemble recorded, for every recorded seed of a walled and an object scene; and `inspect`
/// writes a sheet for a seed with centre tracks only, and refuses seeds out of range.
#[test]
fn resimulated_runs_equal_the_recorded_full_tracks() {
    use linkbots_formats::replay::{Source, load_run};
    let dir = tmp("replay");
    for (name, scene) in [
        ("wall", "pipelines/scenes/broken-walls.toml"),
        ("disc", "pipelines/scenes/mobile-disc.toml"),
    ] {
        let sweep = write_sweep(
            &dir,
            &format!(
                "scene = {:?}\nseeds = 10\nbase_seed = 5\nduration = 3.0\nrecord_every = 20\nfull_tracks = 3\n[grid]\nlinkbot.0.alpha_s = [30]\n",
                repo(scene).display().to_string()
            ),
        );
        let out = dir.join(name);
        ok(&mut ensemble(&sweep, &out, &["--threads", "2"]));
        let file = out.join("point-0000.h5");
        for seed in 0..3 {
            let rec = load_run(&file, seed, false).unwrap();
            let sim = load_run(&file, seed, true).unwrap();
            assert_eq!(rec.source, Source::Recorded);
            assert_eq!(sim.source, Source::Resimulated);
            assert!(rec.frames() > 100);
            assert_eq!(
                common::run_bits(&rec),
                common::run_bits(&sim),
                "{name} seed {seed}"
            );
        }
        let sheet = dir.join(format!("{name}-seed-7.png"));
        let o = ok(bin()
            .args(["inspect"])
            .arg(&out)
            .args(["--point", "0", "--seed", "7", "--out"])
            .arg(&sheet));
        assert!(String::from_utf8_lossy(&o.stdout).contains("seed-7.png"));
        assert!(std::fs::metadata(&sheet).unwrap().len() > 10_000);
        let o = bin()
            .args(["inspect"])
            .arg(&out)
            .args(["--point", "0", "--seed", "10"])
            .output()
            .unwrap();
        fails_with(&o, &["point-0000.h5", "seed index 10", "0..9"]);
    }
}
