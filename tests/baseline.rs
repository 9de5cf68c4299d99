//! `linkbots check` and `linkbots baseline update` (issue 6, `docs/baseline.md`): the check
//! passes on the committed baseline with unchanged code, a physical perturbation fails it, and
//! every bad input (missing or malformed baseline, changed scene, sweep or spec) gives a clear
//! message saying what to run.
//!
//! The full check (256-1024 seeds per point, 24 statistics, ~50 s on 2 idle cores) is run by CI
//! (`.ci/run`); here it runs with 256 seeds per point (`--seeds`, hidden), which is a smaller but
//! equally valid check sample (the tests use both samples' sizes), so the same verdict logic is
//! exercised in a fraction of the time.
#![allow(clippy::unwrap_used)]

mod common;

use common::{fails_with, repo};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The binary, run from the repository root (the check finds data/baseline there).
fn bin() -> Command {
    let mut c = common::bin();
    c.current_dir(repo(""));
    c
}

fn tmp(name: &str) -> PathBuf {
    common::fresh_dir("baseline", name)
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Copies `pipelines/check` and `pipelines/scenes` under `root/pipelines` (so the relative scene
/// paths of the check sweeps still resolve) and returns the copied spec.
fn copy_pipelines(root: &Path) -> PathBuf {
    for sub in ["check", "scenes"] {
        let to = root.join("pipelines").join(sub);
        std::fs::create_dir_all(&to).unwrap();
        for e in std::fs::read_dir(repo(&format!("pipelines/{sub}"))).unwrap() {
            let e = e.unwrap();
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
    root.join("pipelines/check/check.toml")
}

fn reduced_check(extra: &[&str]) -> Output {
    bin()
        .args(["check", "--seeds", "256"])
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn check_passes_on_the_committed_baseline() {
    let o = reduced_check(&[]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}{err}");
    assert!(out.contains("check: PASS"), "{out}");
    assert!(
        out.contains("statistic") && out.contains("p (Holm)"),
        "{out}"
    );
    assert!(!out.contains("FAIL"), "{out}");
    // Deterministic: the check seeds are fixed, so the same code gives the same table.
    let again = reduced_check(&[]);
    assert_eq!(text(&again).0.lines().next(), out.lines().next());
}

#[test]
fn a_physical_change_fails_the_check() {
    // D_r doubled: the single-bot MSD at 1 s and 5 s moves by tens of standard errors, and so do
    // the free link-bot's shape-mode amplitudes (measured from full-chain tracks, which the
    // reduced check keeps for every run).
    let o = reduced_check(&["--perturb", "physics.d_r*2"]);
    fails_with(
        &o,
        &[
            "check FAILED",
            "single-bot MSD",
            "free link-bot breathing amplitude",
            "baseline update",
        ],
    );
    let (out, _) = text(&o);
    assert!(out.contains("FAIL"), "{out}");
}

#[test]
fn missing_or_malformed_baseline_says_what_to_run() {
    let d = tmp("bad-baseline");
    let o = bin()
        .args(["check", "--baseline"])
        .arg(d.join("nowhere"))
        .output()
        .unwrap();
    fails_with(&o, &["no baseline", "linkbots baseline update --reason"]);
    let f = d.join("baseline.toml");
    std::fs::write(&f, "format = 1\nstat = [[[\n").unwrap();
    let o = bin()
        .args(["check", "--baseline"])
        .arg(&d)
        .output()
        .unwrap();
    fails_with(
        &o,
        &["malformed baseline", "linkbots baseline update --reason"],
    );
    std::fs::write(&f, "format = 1\ncreated = \"x\"\n").unwrap();
    let o = bin()
        .args(["check", "--baseline"])
        .arg(&f)
        .output()
        .unwrap();
    fails_with(&o, &["malformed baseline", "missing field"]);
}

/// Copies the pipelines into a fresh tree `name`, replaces `from` by `to` in `file` (relative to
/// the tree; `None` for the check spec) and runs the check against the committed baseline.
fn check_after_edit(name: &str, file: Option<&str>, from: &str, to: &str) -> Output {
    let root = tmp(name);
    let spec = copy_pipelines(&root);
    let path = file.map_or(spec.clone(), |f| root.join(f));
    let s = std::fs::read_to_string(&path).unwrap();
    assert!(s.contains(from), "{} lacks {from:?}", path.display());
    std::fs::write(&path, s.replace(from, to)).unwrap();
    bin()
        .args(["check", "--spec"])
        .arg(&spec)
        .arg("--baseline")
        .arg(repo("data/baseline"))
        .output()
        .unwrap()
}

#[test]
fn a_changed_scene_sweep_or_spec_is_refused() {
    // A scene edited since the baseline was made (the wall link-bot's side notch angle).
    let o = check_after_edit(
        "changed-scene",
        Some("pipelines/scenes/wall.toml"),
        "theta_s = 60",
        "theta_s = 55",
    );
    fails_with(
        &o,
        &[
            "different version of the scene",
            "wall.toml",
            "linkbots baseline update",
        ],
    );
    // A sweep edited (a wider gap).
    let o = check_after_edit(
        "changed-sweep",
        Some("pipelines/check/gap.toml"),
        "wall.0.gap = 3.0",
        "wall.0.gap = 3.5",
    );
    fails_with(
        &o,
        &["different version of the sweep gap.toml", "baseline update"],
    );
    // The spec's family-wise rate changed.
    let o = check_after_edit("changed-spec", None, "alpha = 0.01", "alpha = 0.05");
    fails_with(
        &o,
        &["another version of the check spec", "baseline update"],
    );
}

#[test]
fn a_bad_perturbation_is_an_error() {
    let o = bin()
        .args(["check", "--perturb", "physics.d_r/2"])
        .output()
        .unwrap();
    fails_with(&o, &["--perturb", "PATH+X"]);
    // A scene qualifier that names no scene of the check would perturb nothing.
    let o = bin()
        .args(["check", "--perturb", "two-linkbots:linkbot.1.theta_c+3"])
        .output()
        .unwrap();
    fails_with(
        &o,
        &[
            "no sweep of the check uses a scene \"two-linkbots\"",
            "two-linkbots-gap",
        ],
    );
}

/// A measure that does not fit its sweep's scene (a two-chain end state, leaving a curved
/// surface or shape modes of a single free bot) is an error naming the sweep, the statistic and
/// what is missing.
#[test]
fn a_measure_that_does_not_fit_the_scene_is_an_error() {
    let root = tmp("misfit");
    let spec = copy_pipelines(&root);
    for (measure, want) in [
        ("p_neither", "has no two_chain_outcome"),
        ("p_leave_surface", "has no leave_surface_events"),
        ("flapping_amplitude", "full-chain tracks"),
    ] {
        std::fs::write(
            &spec,
            format!(
                "alpha = 0.01\nbaseline_base_seed = 7\ncheck_base_seed = 5\nbaseline_seeds_factor = 1\n\n\
                 [[stat]]\nname = \"misfit\"\nsweep = \"free-bot.toml\"\npoint = 0\nmeasure = \"{measure}\"\n"
            ),
        )
        .unwrap();
        let o = bin()
            .args(["baseline", "update", "--spec"])
            .arg(&spec)
            .arg("--baseline")
            .arg(root.join("baseline"))
            .output()
            .unwrap();
        fails_with(&o, &["free-bot.toml", want]);
    }
}

/// `baseline update` on a one-statistic spec (a free bot, fast): writes values with SEs, seeds
/// and the reason, keeps the previous reason in the history, and a check against it passes with
/// seeds disjoint from the baseline's.
#[test]
fn update_records_the_reason_and_history() {
    let root = tmp("update");
    let spec = copy_pipelines(&root);
    std::fs::write(
        &spec,
        "alpha = 0.01\nbaseline_base_seed = 7\ncheck_base_seed = 5\nbaseline_seeds_factor = 1\n\n\
         [[stat]]\nname = \"msd 1 s\"\nsweep = \"free-bot.toml\"\npoint = 0\nmeasure = \"msd\"\nlag_s = 1.0\n",
    )
    .unwrap();
    let out = root.join("baseline");
    let update = |reason: &str| {
        let o = bin()
            .args(["baseline", "update", "--reason", reason, "--spec"])
            .arg(&spec)
            .arg("--baseline")
            .arg(&out)
            .output()
            .unwrap();
        let (so, se) = text(&o);
        assert!(o.status.success(), "{so}{se}");
    };
    update("first");
    update("second");
    let b = std::fs::read_to_string(out.join("baseline.toml")).unwrap();
    let doc: toml::Table = b.parse().unwrap();
    assert_eq!(doc["reason"].as_str(), Some("second"));
    let hist = doc["history"].as_array().unwrap();
    assert_eq!(hist[0]["reason"].as_str(), Some("first"));
    let sweep = &doc["sweep"].as_array().unwrap()[0];
    assert_eq!(sweep["base_seed"].as_integer(), Some(7));
    assert_eq!(sweep["seed_last"].as_integer(), Some(1023));
    let stat = &doc["stat"].as_array().unwrap()[0];
    assert!(stat["se"].as_float().unwrap() > 0.0);
    assert_eq!(stat["n"].as_integer(), Some(1024));
    // The check runs engine seed 5 + offset, never the baseline's 7.
    let o = bin()
        .args(["check", "--spec"])
        .arg(&spec)
        .arg("--baseline")
        .arg(&out)
        .output()
        .unwrap();
    let (so, se) = text(&o);
    assert!(o.status.success(), "{so}{se}");
    assert!(so.contains("engine seed 5 (baseline 7)"), "{so}");
    let o = bin()
        .args(["check", "--seeds-offset", "2", "--spec"])
        .arg(&spec)
        .arg("--baseline")
        .arg(&out)
        .output()
        .unwrap();
    fails_with(&o, &["engine seed 7 is the baseline's", "disjoint"]);
}
