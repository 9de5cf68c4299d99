//! Helpers shared by the workspace tests that drive the `linkbots` binary: the binary, paths in
//! the repository, scratch space, and the check every failing command must pass (a non-zero exit,
//! no panic, a message naming what went wrong).
//!
//! Each test file compiles this module on its own and uses only part of it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `linkbots` binary of this build.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_linkbots"))
}

/// A path relative to the repository root.
pub fn repo(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
}

/// Path `name` in this test process's scratch directory for `suite` (created, not emptied).
pub fn scratch(suite: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("linkbots-{suite}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch directory");
    dir.join(name)
}

/// An empty directory `name` in this test process's scratch space for `suite` (emptied if a
/// previous use left it behind).
pub fn fresh_dir(suite: &str, name: &str) -> PathBuf {
    let dir = scratch(suite, name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("fresh directory");
    dir
}

/// A command's standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs `cmd` and asserts it succeeded (its standard error is the failure message).
pub fn ok(cmd: &mut Command) -> Output {
    let o = cmd.output().expect("command starts");
    assert!(o.status.success(), "{}", stderr(&o));
    o
}

/// Asserts the command failed cleanly: non-zero exit, no panic or backtrace hint, and every one of
/// `needles` in its standard error.
pub fn fails_with(o: &Output, needles: &[&str]) {
    let e = stderr(o);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(!o.status.success(), "succeeded: {out}{e}");
    assert!(
        !e.contains("panicked") && !e.contains("RUST_BACKTRACE"),
        "panic: {e}"
    );
    for n in needles {
        assert!(e.contains(n), "stderr lacks {n:?}: {e}");
    }
}

/// Every number of a run (positions, headings, object poses, times) as bits, so NaN tails and
/// signed zeros compare exactly.
pub fn run_bits(r: &linkbots_formats::replay::FullRun) -> Vec<u64> {
    r.bots
        .iter()
        .flatten()
        .flat_map(|p| [p[0].to_bits(), p[1].to_bits()])
        .chain(r.heading.iter().flatten().map(|h| h.to_bits()))
        .chain(r.objects.iter().flatten().flat_map(|o| o.map(f64::to_bits)))
        .chain(r.time.iter().map(|t| t.to_bits()))
        .collect()
}

/// `linkbots reproduce DIR/pipeline.toml --profile quick EXTRA...`, run to completion: the call
/// the pipeline tests (`tests/reproduce.rs`, `tests/slurm.rs`) make on a tiny pipeline.
pub fn reproduce_quick(dir: &Path, extra: &[&str]) -> Output {
    bin()
        .arg("reproduce")
        .arg(dir.join("pipeline.toml"))
        .args(["--profile", "quick"])
        .args(extra)
        .output()
        .expect("run linkbots reproduce")
}

/// The stages of the tiny manifest the pipeline tests run (`tests/reproduce.rs`,
/// `tests/slurm.rs`): two small ensembles, an analysis and a figure.
const TINY_STAGES: &str = r#"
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
"#;

/// Sweep `name` of the tiny pipeline in `dir`: the free-bot scene, `seeds` seeds x 2 s.
pub fn tiny_sweep(dir: &Path, name: &str, base_seed: u64, seeds: u64) {
    std::fs::write(
        dir.join(format!("sweeps/{name}.toml")),
        format!(
            "description = \"tiny {name}\"\nscene = \"../free-bot.toml\"\nseeds = {seeds}\n\
             base_seed = {base_seed}\nduration = 2\nrecord_every = 10\nfull_tracks = 0\n\n[[point]]\n"
        ),
    )
    .expect("sweep");
}

/// Writes the tiny pipeline into the empty directory `dir`: a copy of the free-bot scene, sweeps
/// a and b (base seeds 1 and 2, `seeds` seeds each) and `pipeline.toml` (`header`, then the
/// stages).
pub fn tiny_pipeline(dir: &Path, seeds: u64, header: &str) {
    std::fs::create_dir_all(dir.join("sweeps")).expect("sweeps directory");
    std::fs::copy(
        repo("pipelines/scenes/free-bot.toml"),
        dir.join("free-bot.toml"),
    )
    .expect("scene");
    for (name, seed) in [("a", 1), ("b", 2)] {
        tiny_sweep(dir, name, seed, seeds);
    }
    std::fs::write(dir.join("pipeline.toml"), format!("{header}{TINY_STAGES}")).expect("manifest");
}
