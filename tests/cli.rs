//! The `linkbots` command end to end: simulate writes a readable H5MD file; bad input exits
//! non-zero with one line naming the file, line and field, never a panic.
#![allow(clippy::unwrap_used)]

mod common;

use common::{bin, fails_with, repo, stderr};
use linkbots_h5::{Attr, H5Reader};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn tmp(name: &str) -> PathBuf {
    common::scratch("cli", name)
}

fn run(cmd: &mut Command) -> Output {
    cmd.output().unwrap()
}

#[test]
fn simulate_writes_h5md_with_metadata() {
    let out = tmp("wall.h5");
    let scene = repo("pipelines/scenes/wall.toml");
    let o = run(bin()
        .arg("simulate")
        .arg(&scene)
        .args([
            "--seed",
            "7",
            "--duration",
            "2",
            "--record-every",
            "20",
            "--out",
        ])
        .arg(&out));
    assert!(o.status.success(), "{}", stderr(&o));
    let r = H5Reader::open(&out).unwrap();
    let (shape, pos) = r.f64s("particles/linkbot0/position/value").unwrap();
    assert_eq!(shape, vec![101, 7, 2]);
    assert!(pos.iter().all(|v| v.is_finite()));
    let (tshape, time) = r.f64s("particles/linkbot0/position/time").unwrap();
    assert_eq!(tshape, vec![101]);
    assert!((time[100] - 2.0).abs() < 1e-12);
    let (_, steps) = r.i64s("particles/linkbot0/position/step").unwrap();
    assert_eq!(steps[1], 20);
    assert_eq!(r.attr("", "seed").unwrap(), Attr::I64(7));
    assert_eq!(r.attr("", "status").unwrap(), Attr::Str("ok".into()));
    let text = std::fs::read_to_string(&scene).unwrap();
    assert_eq!(r.attr("", "scene_text").unwrap(), Attr::Str(text));
    assert_eq!(
        r.attr("parameters", "integrator.duration").unwrap(),
        Attr::F64(2.0)
    );
    assert_eq!(
        r.attr("particles/linkbot0", "theta_c").unwrap(),
        Attr::F64(40.0)
    );
    assert!(r.has("h5md/creator"));
    // Same seed, same file content; no .partial left behind.
    assert!(!Path::new(&format!("{}.partial", out.display())).exists());
}

#[test]
fn same_command_twice_gives_identical_trajectories() {
    let scene = repo("pipelines/scenes/mobile-disc.toml");
    let read = |name: &str| {
        let out = tmp(name);
        let o = run(bin()
            .arg("simulate")
            .arg(&scene)
            .args(["--seed", "3", "--duration", "1", "--out"])
            .arg(&out));
        assert!(o.status.success(), "{}", stderr(&o));
        let r = H5Reader::open(&out).unwrap();
        (
            r.f64s("particles/linkbot0/position/value").unwrap().1,
            r.f64s("particles/objects/position/value").unwrap().1,
        )
    };
    assert_eq!(read("a.h5"), read("b.h5"));
}

#[test]
fn missing_scene_file() {
    let o = run(bin().args([
        "simulate",
        "/no/such/scene.toml",
        "--seed",
        "1",
        "--out",
        "/tmp/x.h5",
    ]));
    fails_with(&o, &["/no/such/scene.toml", "cannot read scene file"]);
}

#[test]
fn bad_scene_names_file_line_field_and_range() {
    let f = tmp("bad.toml");
    let text = std::fs::read_to_string(repo("pipelines/scenes/wall.toml"))
        .unwrap()
        .replace("theta_c = 40", "theta_c = 190");
    std::fs::write(&f, &text).unwrap();
    let line = text
        .lines()
        .position(|l| l.contains("theta_c = 190"))
        .unwrap()
        + 1;
    let o = run(bin()
        .arg("simulate")
        .arg(&f)
        .args(["--seed", "1", "--out"])
        .arg(tmp("x.h5")));
    fails_with(
        &o,
        &[
            &format!("{}:{line}: linkbot[0].theta_c", f.display()),
            "allowed: (0, 180] deg",
        ],
    );
    let o = run(bin().arg("validate").arg(&f));
    fails_with(&o, &["theta_c"]);
}

#[test]
fn dt_override_above_the_limit_is_refused_with_the_limit() {
    let o = run(bin()
        .arg("simulate")
        .arg(repo("pipelines/scenes/wall.toml"))
        .args(["--seed", "1", "--dt", "0.005", "--out"])
        .arg(tmp("x.h5")));
    fails_with(&o, &["--dt", "stability limit", "1.6000e-3"]);
    let o = run(bin()
        .arg("simulate")
        .arg(repo("pipelines/scenes/wall.toml"))
        .args(["--seed", "1", "--dt=-1", "--out"])
        .arg(tmp("x.h5")));
    fails_with(&o, &["--dt", "allowed"]);
}

#[test]
fn unwritable_output_is_reported() {
    let o = run(bin()
        .arg("simulate")
        .arg(repo("pipelines/scenes/free-bot.toml"))
        .args([
            "--seed",
            "1",
            "--duration",
            "0.1",
            "--out",
            "/proc/forbidden/run.h5",
        ]));
    fails_with(&o, &["/proc/forbidden/run.h5"]);
}

#[test]
fn params_markdown_is_the_table_in_docs_model_md() {
    let o = run(bin().args(["params", "--markdown"]));
    assert!(o.status.success());
    let table = String::from_utf8(o.stdout).unwrap();
    let doc = std::fs::read_to_string(repo("docs/model.md")).unwrap();
    assert!(
        doc.contains(&table),
        "docs/model.md is out of date: paste the output of `linkbots params --markdown`"
    );
}

/// Python users read our files without our code (h5py), and so does the C library (h5dump).
#[test]
fn simulate_output_opens_in_h5py_and_h5dump() {
    let out = tmp("ext.h5");
    let o = run(bin()
        .arg("simulate")
        .arg(repo("pipelines/scenes/two-linkbots-gap.toml"))
        .args([
            "--seed",
            "5",
            "--duration",
            "30",
            "--record-every",
            "1",
            "--out",
        ])
        .arg(&out));
    assert!(o.status.success(), "{}", stderr(&o));
    let ci = std::env::var_os("CI").is_some();
    let have = |c: &mut Command| c.output().map(|o| o.status.success()).unwrap_or(false);
    if have(Command::new("h5dump").arg("--version")) {
        let o = run(Command::new("h5dump").arg("-H").arg(&out));
        assert!(o.status.success(), "{}", stderr(&o));
        // The 30 001-frame position dataset has 30 chunks; h5dump reads every value.
        let o = run(Command::new("h5dump")
            .args(["-d", "/particles/linkbot0/position/value"])
            .arg(&out));
        assert!(o.status.success(), "{}", stderr(&o));
    } else {
        assert!(
            !ci,
            "h5dump missing under CI: apt-get install -y hdf5-tools"
        );
        eprintln!("SKIP h5dump: not installed");
    }
    let py = r#"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
p = f["particles/linkbot0/position/value"][...]
assert p.shape == (30001, 15, 2), p.shape
assert np.isfinite(p).all()
assert f.attrs["status"] == "ok"
assert f["particles/linkbot1/heading/value"].shape == (30001, 7)
assert "scene_text" in f.attrs and f["parameters"].attrs["integrator.dt"] == 1e-3
print("h5py ok")
"#;
    if have(Command::new("python3").args(["-c", "import h5py"])) {
        let o = run(Command::new("python3").args(["-c", py]).arg(&out));
        assert!(o.status.success(), "{}", stderr(&o));
    } else {
        assert!(!ci, "h5py missing under CI: pip install h5py");
        eprintln!("SKIP h5py: not installed");
    }
}
