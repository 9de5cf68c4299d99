//! Run files and exports read by the field's own tools, and by ours: a `linkbots simulate` run
//! file reads back into the same `FullRun` as the ensemble run it repeats
//! (`linkbots_analysis::replay`).
#![allow(clippy::unwrap_used)]

mod common;

use common::{bin, ok, repo};
use linkbots_analysis::replay::{FullRun, Source, load_run, load_run_file};
use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    common::scratch("interop", name)
}

/// Every number of a run, as bits, so NaN tails and signed zeros compare exactly.
fn bits(r: &FullRun) -> Vec<u64> {
    r.bots
        .iter()
        .flatten()
        .flat_map(|p| [p[0].to_bits(), p[1].to_bits()])
        .chain(r.heading.iter().flatten().map(|h| h.to_bits()))
        .chain(r.objects.iter().flatten().flat_map(|o| o.map(f64::to_bits)))
        .chain(r.time.iter().map(|t| t.to_bits()))
        .collect()
}

/// `simulate --seed B --replica K` with the sweep's overrides is run (point, K) of an ensemble
/// with base seed B: read through `load_run_file` and `load_run`, the two are bit-identical,
/// with the same resolved integrator (the overrides come back from `/parameters`). A point file
/// is refused by `load_run_file` with a message naming the file and the missing attribute.
#[test]
fn run_file_reads_back_as_the_ensemble_run_it_repeats() {
    let scene = repo("pipelines/scenes/mobile-disc.toml");
    let dir = common::fresh_dir("interop", "replay");
    let sweep = dir.join("sweep.toml");
    std::fs::write(
        &sweep,
        format!(
            "scene = {:?}\nseeds = 3\nbase_seed = 5\nduration = 2.0\nrecord_every = 20\nfull_tracks = 3\n[[point]]\n",
            scene.display().to_string()
        ),
    )
    .unwrap();
    let ens = dir.join("ens");
    ok(bin()
        .args(["ensemble", "run"])
        .arg(&sweep)
        .arg("--out")
        .arg(&ens)
        .args(["--threads", "1"]));
    let run = tmp("replica2.h5");
    ok(bin()
        .arg("simulate")
        .arg(&scene)
        .args([
            "--seed",
            "5",
            "--replica",
            "2",
            "--duration",
            "2",
            "--record-every",
            "20",
            "--out",
        ])
        .arg(&run));
    let point = ens.join("point-0000.h5");
    let from_file = load_run_file(&run).unwrap();
    let from_point = load_run(&point, 2, false).unwrap();
    assert_eq!(
        from_file.source,
        Source::RunFile {
            seed: 5,
            replica: 2
        }
    );
    assert_eq!(from_file.seed, 2);
    assert_eq!(from_file.frames(), 101);
    assert_eq!(from_file.objects[0].len(), 1);
    assert_eq!(bits(&from_file), bits(&from_point));
    assert_eq!(from_file.scene.integrator, from_point.scene.integrator);
    assert_eq!(from_file.scene.integrator.duration, 2.0);

    let e = load_run_file(&point).unwrap_err().to_string();
    assert!(
        e.contains("point-0000.h5")
            && e.contains("seed")
            && e.contains("not a `linkbots simulate` run file"),
        "{e}"
    );
}
