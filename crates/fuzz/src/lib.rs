//! The fuzz targets (`docs/reliability.md`): one function per reader of a file a user writes or
//! linkbots writes, and one that round-trips the GSD and XYZ writers through readers of their
//! formats. Each takes arbitrary bytes and panics when an invariant breaks:
//!
//! - a rejected input gets a one-line error that names the file it came from;
//! - an accepted scene compiles and steps (the engine is fed what the validator lets through);
//! - an exported run reads back to the values it was written from.
//!
//! A panic anywhere below (ours or a dependency's) is a finding too. `fuzz/` drives these with
//! libFuzzer (coverage-guided, with its limits on time and memory per input), and
//! `tests/corpus.rs` replays the committed corpus and every input that ever failed under the
//! workspace's ordinary `cargo test`, so a fixed crash stays fixed without the fuzzing toolchain.

mod export;
mod files;

use std::path::{Path, PathBuf};

/// Every target, by the name its corpus directory and libFuzzer binary have.
pub const TARGETS: &[&str] = &[
    "scene",
    "sweep",
    "manifest",
    "cluster",
    "claims",
    "design",
    "labels",
    "point_file",
    "run_file",
    "export",
];

/// Runs target `name` on `data`. Returns false for an unknown name or a target this build
/// leaves out (the `table-readers` feature).
pub fn run(name: &str, data: &[u8]) -> bool {
    match name {
        "scene" => scene(data),
        "sweep" => sweep(data),
        "manifest" => manifest(data),
        "cluster" => cluster(data),
        #[cfg(feature = "table-readers")]
        "claims" => claims(data),
        #[cfg(feature = "table-readers")]
        "design" => design(data),
        #[cfg(feature = "table-readers")]
        "labels" => labels(data),
        "point_file" => point_file(data),
        "run_file" => run_file(data),
        "export" => export::round_trip(data),
        _ => return false,
    }
    true
}

/// The repository (shipped scenes and sweeps are resolved from it).
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A rejected input's message: one line, naming `file`.
fn rejected(message: &str, file: &Path) {
    let file = file.display().to_string();
    assert!(
        !message
            .trim_end()
            .chars()
            .any(|c| c.is_control() || c == '\u{2028}' || c == '\u{2029}'),
        "a rejection must be one line, without control characters:\n{message}"
    );
    assert!(
        message.contains(&file),
        "a rejection must name the file {file}: {message}"
    );
}

/// A text target's input: UTF-8 only (a file that is not UTF-8 is refused by the reading, one
/// `read_to_string` before any of these parsers, with the file's name).
fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

/// A scene file. An accepted scene is compiled and stepped for 20 steps (from the validated
/// scene with its duration cut), so the engine meets whatever the validator lets through.
pub fn scene(data: &[u8]) {
    let Some(t) = text(data) else { return };
    let file = repo().join("pipelines/scenes/fuzz-input.toml");
    match linkbots_scene::parse(t, &file.display().to_string(), "fuzz-input") {
        Ok(mut s) => {
            s.integrator.duration = 20.0 * s.integrator.dt;
            let plan = linkbots_sim::Plan::compile(&s);
            if let Ok(track) = linkbots_sim::run_one(&plan, 1, 0, 1) {
                let finite = track.x.iter().chain(&track.y).all(|v| v.is_finite());
                assert!(
                    finite || track.failure.is_some(),
                    "a run with non-finite positions must say it failed"
                );
            }
        }
        Err(e) => rejected(&e.to_string(), &file),
    }
}

/// A sweep file (scenes resolved from the shipped `pipelines/scenes`).
pub fn sweep(data: &[u8]) {
    let Some(t) = text(data) else { return };
    let file = repo().join("pipelines/sweeps/fuzz-input.toml");
    if let Err(e) = linkbots_ensemble::sweep::parse(t, &file, None) {
        rejected(&e.to_string(), &file);
    }
}

/// A pipeline manifest (its sweeps and claims resolved from the shipped `pipelines/`).
pub fn manifest(data: &[u8]) {
    let Some(t) = text(data) else { return };
    let file = repo().join("pipelines/fuzz-input.toml");
    if let Err(e) = linkbots_pipeline::parse(t, &file) {
        rejected(&e.to_string(), &file);
    }
}

/// Cluster settings (`pipelines/slurm.toml`).
pub fn cluster(data: &[u8]) {
    let Some(t) = text(data) else { return };
    let file = repo().join("pipelines/fuzz-input.toml");
    if let Err(e) = linkbots_ensemble::slurm::parse_cluster(t, &file) {
        rejected(&e.to_string(), &file);
    }
}

/// A claims file (`pipelines/claims.toml`).
#[cfg(feature = "table-readers")]
pub fn claims(data: &[u8]) {
    let Some(t) = text(data) else { return };
    let file = repo().join("pipelines/fuzz-input.toml");
    if let Err(e) = linkbots_claims::spec::parse(t, &file) {
        rejected(&e.to_string(), &file);
    }
}

/// A design goal (`pipelines/designs/*.toml`; scenes resolved from the shipped ones).
#[cfg(feature = "table-readers")]
pub fn design(data: &[u8]) {
    let Some(t) = text(data) else { return };
    let file = repo().join("pipelines/designs/fuzz-input.toml");
    if let Err(e) = linkbots_design::goal::parse(t, &file) {
        rejected(&e.to_string(), &file);
    }
}

/// The label CSV (`data/labels/labels.csv`), read from a file as the analysis reads it.
#[cfg(feature = "table-readers")]
pub fn labels(data: &[u8]) {
    let file = files::input("labels.csv", data);
    if let Err(e) = linkbots_analysis::labels::read_labels(&file) {
        rejected(&e.to_string(), &file);
    }
}

/// An ensemble point file (the corpus: real point files, mutated). An accepted file's records
/// are read in full.
pub fn point_file(data: &[u8]) {
    let file = files::input("point-0000.h5", data);
    match linkbots_ensemble::pointfile::read_point(&file) {
        Ok(p) => {
            assert_eq!(p.records.status.len(), p.runs, "one status per run");
        }
        Err(e) => rejected(&e.to_string(), &file),
    }
}

/// A `linkbots simulate` run file (H5MD).
pub fn run_file(data: &[u8]) {
    let file = files::input("run.h5", data);
    if let Err(e) = linkbots_formats::replay::load_run_file(&file) {
        rejected(&e.to_string(), &file);
    }
}
