//! The study's library functions, driven in process with plain option structs (no binary, no
//! clap): what the `linkbots` commands call. A tiny pipeline (two free-bot sweeps of 8 seeds x
//! 2 s, an analysis and a figure) is reproduced, then found fresh; a sweep is run, resumed and
//! found bit-identical; a run file is simulated and exported; the claims stage is located; a
//! contact sheet is drawn.
#![allow(clippy::unwrap_used)]

use linkbots_pipeline::Action;
use linkbots_study::{claims, ensemble, inspect, kinds};
use std::path::{Path, PathBuf};

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
}

fn fresh(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("linkbots-study-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("sweeps")).unwrap();
    std::fs::copy(
        repo("pipelines/scenes/free-bot.toml"),
        d.join("free-bot.toml"),
    )
    .unwrap();
    d
}

fn sweep(dir: &Path, name: &str, base_seed: u64, full_tracks: u64) -> PathBuf {
    let p = dir.join(format!("sweeps/{name}.toml"));
    std::fs::write(
        &p,
        format!(
            "description = \"tiny {name}\"\nscene = \"../free-bot.toml\"\nseeds = 8\n\
             base_seed = {base_seed}\nduration = 2\nrecord_every = 10\nfull_tracks = {full_tracks}\n\n[[point]]\n"
        ),
    )
    .unwrap();
    p
}

const STAGES: &str = r#"description = "in process"
root = "."

[profile.quick]
seeds = 8

[[stage]]
name = "ensemble/a"
kind = "ensemble"
inputs = ["sweeps/a.toml"]
outputs = ["runs/a"]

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

fn run_args(only: &[String]) -> kinds::Run<'_> {
    kinds::Run {
        profile: "quick",
        jobs: 1,
        dry_run: false,
        workdir: None,
        only,
    }
}

/// The local executor runs every stage of a fresh manifest, then none: the same stage kinds and
/// code versions as `linkbots reproduce`, called as a library.
#[test]
fn a_manifest_reproduces_in_process_and_is_then_fresh() {
    let d = fresh("reproduce");
    sweep(&d, "a", 1, 0);
    let manifest = d.join("pipeline.toml");
    std::fs::write(&manifest, STAGES).unwrap();
    let first = kinds::reproduce(&manifest, &run_args(&[])).unwrap();
    let ran: Vec<&str> = first
        .iter()
        .filter(|r| matches!(r.action, Action::Run(_)))
        .map(|r| r.stage.as_str())
        .collect();
    assert_eq!(ran, ["ensemble/a", "analyze/a", "figure/msd"]);
    for f in [
        "figures/msd.png",
        "tables/a/points.csv",
        "runs/a/point-0000.h5",
    ] {
        assert!(d.join(f).is_file(), "{f} missing");
    }
    let second = kinds::reproduce(&manifest, &run_args(&[])).unwrap();
    assert!(
        second.iter().all(|r| r.action == Action::Fresh),
        "{second:?}"
    );
    // The ensemble's code version is the engine probe's, and a stage kind nobody knows has none.
    assert!(kinds::code_version("ensemble").starts_with("engine-"));
    assert_eq!(kinds::code_version("no-such-kind"), "unknown");
}

/// `ensemble run` as a function: a second call finds every block on disk and leaves the point
/// file's bytes as they were; a bad shard is refused with the allowed form.
#[test]
fn a_sweep_runs_resumes_and_refuses_a_bad_shard() {
    let d = fresh("ensemble");
    let s = sweep(&d, "a", 3, 2);
    let out = d.join("runs/a");
    let opts = ensemble::RunOptions {
        out: Some(out.clone()),
        threads: Some(1),
        seeds: None,
        shard: None,
    };
    ensemble::run_sweep(&s, &opts).unwrap();
    let bytes = std::fs::read(out.join("point-0000.h5")).unwrap();
    ensemble::run_sweep(
        &s,
        &ensemble::RunOptions {
            threads: Some(2),
            ..opts.clone()
        },
    )
    .unwrap();
    assert_eq!(std::fs::read(out.join("point-0000.h5")).unwrap(), bytes);
    let e = ensemble::parse_shard("3/2").unwrap_err();
    assert!(e.contains("expected I/N"), "{e}");
    let e = ensemble::run_sweep(
        &s,
        &ensemble::RunOptions {
            out: None,
            ..opts.clone()
        },
    )
    .unwrap_err();
    assert!(e.contains("--out DIR is required"), "{e}");

    // The contact sheet of one recorded run, then a seed the file does not have.
    let sheet = d.join("sheet.png");
    let args = inspect::InspectArgs {
        dir: out.clone(),
        point: 0,
        seed: 1,
        out: Some(sheet.clone()),
        snapshots: 3,
        resimulate: false,
        csv: None,
    };
    inspect::run(&args).unwrap();
    assert!(sheet.is_file() && sheet.with_extension("svg").is_file());
    let e = inspect::run(&inspect::InspectArgs { point: 7, ..args }).unwrap_err();
    assert!(e.contains("no such point file"), "{e}");
}

/// `simulate` and `export` as functions: the run file is written, and its GSD export is the
/// same bytes from the run file as from a second simulation of the same seed.
#[test]
fn a_run_is_simulated_and_exported() {
    use linkbots_formats::export::{Format, export};
    use linkbots_formats::run_file::simulate;
    let d = fresh("simulate");
    let scene = d.join("free-bot.toml");
    let o = linkbots_scene::Overrides {
        duration: Some(1.0),
        ..Default::default()
    };
    let (one, two) = (d.join("one.h5"), d.join("two.h5"));
    let w = simulate(&scene, &o, 5, 0, &one).unwrap();
    simulate(&scene, &o, 5, 0, &two).unwrap();
    assert_eq!(w.bots, 1);
    assert!(w.frames > 1);
    let (ga, gb) = (d.join("one.gsd"), d.join("two.gsd"));
    let e = export(&one, None, None, false, Format::Gsd, &ga).unwrap();
    export(&two, None, None, false, Format::Gsd, &gb).unwrap();
    assert_eq!(e.frames, w.frames);
    assert_eq!(std::fs::read(&ga).unwrap(), std::fs::read(&gb).unwrap());
    let e = export(&one, Some(0), Some(0), false, Format::Csv, &d.join("x.csv")).unwrap_err();
    assert!(e.contains("apply to an ensemble directory only"), "{e}");
}

/// The claims stage of the shipped manifest is found for each profile, with the claims file as
/// its first input; an unknown profile is refused with the known ones.
#[test]
fn the_claims_stage_is_located_by_profile() {
    let m = repo("pipelines/paper.toml");
    let (st, ins, outs) = claims::locate(&m, "quick").unwrap();
    assert_eq!(st.kind, "claims");
    assert!(ins[0].ends_with("pipelines/claims.toml"), "{:?}", ins[0]);
    assert!(outs[0].ends_with("reports/claims.md"), "{:?}", outs[0]);
    let e = claims::locate(&m, "nope").unwrap_err();
    assert!(e.contains("has profiles") && e.contains("quick"), "{e}");
}
