//! `linkbots reproduce` end to end on a tiny manifest: two small ensembles, an analysis and a
//! figure. Proves what the pipeline promises a researcher: a second run does nothing, changing one
//! sweep parameter reruns that sweep, its analysis and its figure and nothing else, and
//! `--dry-run` runs nothing.
#![allow(clippy::unwrap_used)]

mod common;

use common::repo;
use std::path::{Path, PathBuf};
use std::process::Command;

/// A fresh directory holding the manifest, the sweeps and a copy of the free-bot scene.
fn workdir(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("linkbots-reproduce-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("sweeps")).unwrap();
    std::fs::copy(
        repo("pipelines/scenes/free-bot.toml"),
        dir.join("free-bot.toml"),
    )
    .unwrap();
    // Two independent sweeps, 8 seeds x 2 s: one block each, well under a second.
    for (name, seed) in [("a", 1), ("b", 2)] {
        sweep(&dir, name, seed);
    }
    std::fs::write(
        dir.join("pipeline.toml"),
        r#"description = "test"
root = "."

[profile.quick]
seeds = 8

[[stage]]
name = "ensemble/a"
kind = "ensemble"
inputs = ["sweeps/a.toml"]
outputs = ["runs/a"]

[[stage]]
name = "ensemble/b"
kind = "ensemble"
inputs = ["sweeps/b.toml"]
outputs = ["runs/b"]

[[stage]]
name = "analyze/a"
kind = "analyze"
inputs = ["runs/a"]
outputs = ["tables/a"]

[[stage]]
name = "figure/msd"
kind = "figure"
figure = "free-bot-msd"
inputs = ["tables/a", "runs/a"]
outputs = ["figures/msd.png", "figures/msd.svg", "figures/msd.md"]
"#,
    )
    .unwrap();
    dir
}

fn sweep(dir: &Path, name: &str, base_seed: u64) {
    std::fs::write(
        dir.join(format!("sweeps/{name}.toml")),
        format!(
            "description = \"tiny {name}\"\nscene = \"../free-bot.toml\"\nseeds = 8\n\
             base_seed = {base_seed}\nduration = 2\nrecord_every = 10\nfull_tracks = 0\n\n[[point]]\n"
        ),
    )
    .unwrap();
}

/// Runs reproduce and returns (stages that ran, stdout).
fn reproduce(dir: &Path, extra: &[&str]) -> (Vec<String>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_linkbots"))
        .arg("reproduce")
        .arg(dir.join("pipeline.toml"))
        .args(["--profile", "quick"])
        .args(extra)
        .output()
        .unwrap();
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
