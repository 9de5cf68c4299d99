//! `linkbots reproduce` end to end on a tiny manifest: two small ensembles, an analysis and a
//! figure. Proves what the pipeline promises a researcher: a second run does nothing, changing one
//! sweep parameter reruns that sweep, its analysis and its figure and nothing else,
//! `--dry-run` runs nothing, `--workdir` moves the outputs and the lock and `--only` runs a
//! stage's chain only.
#![allow(clippy::unwrap_used)]

mod common;

use common::{bin, fails_with, repo};
use std::path::{Path, PathBuf};

/// A fresh directory holding the manifest, the sweeps and a copy of the free-bot scene.
fn workdir(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("linkbots-reproduce-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    // Two independent sweeps, 8 seeds x 2 s: one block each, well under a second.
    common::tiny_pipeline(
        &dir,
        8,
        "description = \"test\"\nroot = \".\"\n\n[profile.quick]\nseeds = 8\n",
    );
    dir
}

fn sweep(dir: &Path, name: &str, base_seed: u64) {
    common::tiny_sweep(dir, name, base_seed, 8);
}

/// Runs reproduce and returns (stages that ran, stdout).
fn reproduce(dir: &Path, extra: &[&str]) -> (Vec<String>, String) {
    let out = common::reproduce_quick(dir, extra);
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "reproduce failed: {stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let ran = stdout
        .lines()
        .filter(|l| l.contains(": ran (") || l.contains(": would run ("))
        .map(|l| l.trim().split(": ").next().unwrap_or("").to_string())
        .collect();
    (ran, stdout)
}

#[test]
fn second_run_does_nothing_and_one_change_reruns_only_its_chain() {
    let dir = workdir("chain");
    let (ran, _) = reproduce(&dir, &[]);
    assert_eq!(ran, ["ensemble/a", "ensemble/b", "analyze/a", "figure/msd"]);
    for f in ["figures/msd.png", "figures/msd.svg", "tables/a/points.csv"] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let caption = std::fs::read_to_string(dir.join("figures/msd.md")).unwrap();
    assert!(
        caption.contains("Fig 2A") && caption.contains("8 runs"),
        "{caption}"
    );

    let (ran, out) = reproduce(&dir, &[]);
    assert!(ran.is_empty(), "second run ran {ran:?}:\n{out}");
    assert!(out.contains("0 of 4 stage(s) ran"), "{out}");

    // One sweep parameter of sweep a: its ensemble, analysis and figure rerun; b stays.
    sweep(&dir, "a", 3);
    let (ran, _) = reproduce(&dir, &[]);
    assert_eq!(ran, ["ensemble/a", "analyze/a", "figure/msd"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn dry_run_runs_nothing() {
    let dir = workdir("dry");
    let (would, out) = reproduce(&dir, &["--dry-run"]);
    assert_eq!(would.len(), 4, "{out}");
    assert!(out.contains("4 of 4 stage(s) would run"), "{out}");
    assert!(!dir.join("runs").exists(), "dry run wrote runs/");
    assert!(!dir.join("figures").exists(), "dry run wrote figures/");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn workdir_and_only_run_one_chain_elsewhere() {
    let dir = workdir("only");
    let out = dir.join("elsewhere");
    let (ran, stdout) = reproduce(
        &dir,
        &["--only", "analyze/a", "--workdir", out.to_str().unwrap()],
    );
    assert_eq!(ran, ["ensemble/a", "analyze/a"], "{stdout}");
    assert!(stdout.contains("2 of 2 stage(s) ran"), "{stdout}");
    assert!(out.join("tables/a/points.csv").is_file());
    assert!(out.join("pipeline.quick.lock").is_file());
    assert!(!out.join("runs/b").exists(), "--only ran ensemble/b");
    assert!(!dir.join("runs").exists() && !dir.join("tables").exists());
    assert!(!dir.join("pipeline.quick.lock").exists());
    // The figure reads the tables and runs of the work directory: only it runs.
    let (ran, _) = reproduce(
        &dir,
        &["--only", "figure/msd", "--workdir", out.to_str().unwrap()],
    );
    assert_eq!(ran, ["figure/msd"]);
    assert!(out.join("figures/msd.md").is_file());

    let o = bin()
        .arg("reproduce")
        .arg(dir.join("pipeline.toml"))
        .args(["--only", "figure/mds"])
        .output()
        .unwrap();
    fails_with(&o, &["no stage \"figure/mds\"", "did you mean: figure/msd"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn dry_run_prints_where_each_profile_writes() {
    let manifest = repo("pipelines/paper.toml");
    let dry = |extra: &[&str]| {
        let o = bin()
            .arg("reproduce")
            .arg(&manifest)
            .arg("--dry-run")
            .args(extra)
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
        assert!(
            o.status.success(),
            "{stdout}\n{}",
            String::from_utf8_lossy(&o.stderr)
        );
        stdout
    };
    // The quick profile writes to scratch/quick; sources still come from the repository.
    let root = repo("pipelines/..");
    let scratch = repo("pipelines/../scratch/quick");
    let out = dry(&["--profile", "quick"]);
    let want = [
        format!("outputs to {}", scratch.display()),
        format!("lock {}", scratch.join("paper.quick.lock").display()),
        format!(
            "{} -> {}",
            root.join("pipelines/sweeps/free-bot.toml").display(),
            scratch.join("runs/free-bot").display()
        ),
        format!(
            "{} -> {}",
            scratch.join("runs/free-bot").display(),
            scratch.join("reports/tables/free-bot").display()
        ),
    ];
    for w in &want {
        assert!(out.contains(w.as_str()), "no {w:?} in:\n{out}");
    }
    // --workdir takes the paper profile elsewhere, lock included, without writing anything.
    let tmp = std::env::temp_dir().join(format!(
        "linkbots-reproduce-{}-dry-paper",
        std::process::id()
    ));
    let out = dry(&["--profile", "paper", "--workdir", tmp.to_str().unwrap()]);
    assert!(
        out.contains(&format!("outputs to {}", tmp.display()))
            && out.contains(&format!("lock {}", tmp.join("paper.paper.lock").display())),
        "{out}"
    );
    assert!(!tmp.exists(), "a dry run created {}", tmp.display());
}
