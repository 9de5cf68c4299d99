//! Snapshot tests of every figure's value, not its pixels.
//!
//! The fixture is the `quick` profile of `pipelines/paper.toml` (every ensemble at 16 seeds per
//! point, every analysis), run with `--workdir` into a scratch directory: the sources are the
//! repository's, and neither the committed `runs/` and `reports/` nor the profile's own
//! `scratch/quick` are touched. Each figure stage of the manifest is then
//! built with `linkbots figure NAME --input ... --digest` and its text form (caption, plot kind,
//! titles, axes, labels and a summary of every list of numbers; `linkbots_figures::Figure::digest`)
//! is compared with `tests/snapshots/figures/STEM.snap`. A change to the engine, a classifier or
//! a figure that moves any value of any figure fails here with the figure named and the first
//! lines that differ; when the change is intended, rerun with `UPDATE_SNAPSHOTS=1` and commit
//! the new snapshots with the change (review them like code).
//!
//! Wall times are measurements, not results: the work-precision figures' `time` lists are
//! masked before comparison.
//!
//! The `movie` stages' files (the paper's videos) are compared byte for byte with the committed
//! `reports/movies/`: the same seeds are the same runs in both profiles, and the encoder is
//! deterministic.
#![allow(clippy::unwrap_used)]

mod common;

use common::{bin, repo, stderr};
use std::path::{Path, PathBuf};

/// A digest with measured quantities replaced by a placeholder.
fn mask(digest: &str) -> String {
    digest
        .lines()
        .map(|l| match l.trim_start().strip_prefix("time: [") {
            Some(_) => format!(
                "{}time: <measured wall times>,",
                &l[..l.len() - l.trim_start().len()]
            ),
            None => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

fn first_difference(want: &str, got: &str) -> String {
    let (w, g): (Vec<&str>, Vec<&str>) = (want.lines().collect(), got.lines().collect());
    let k = w
        .iter()
        .zip(&g)
        .position(|(a, b)| a != b)
        .unwrap_or(w.len().min(g.len()));
    format!(
        "line {}:\n  snapshot: {}\n  now:      {}",
        k + 1,
        w.get(k).unwrap_or(&"<end>"),
        g.get(k).unwrap_or(&"<end>")
    )
}

#[test]
fn every_figure_value_matches_its_snapshot() {
    let work = std::env::temp_dir().join(format!("linkbots-figures-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    let manifest = repo("pipelines/paper.toml");
    let out = bin()
        .arg("reproduce")
        .arg(&manifest)
        .args(["--profile", "quick", "--workdir"])
        .arg(&work)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "quick pipeline failed: {}",
        stderr(&out)
    );

    let m = linkbots_pipeline::load(&manifest).unwrap();
    let snaps = repo("tests/snapshots/figures");
    let update = std::env::var_os("UPDATE_SNAPSHOTS").is_some();
    let mut failures = Vec::new();
    let mut seen = 0;
    for st in m.stages.iter().filter(|s| s.kind == "figure") {
        let name = st.params.get("figure").and_then(|v| v.as_str()).unwrap();
        let stem = Path::new(&st.outputs[0])
            .file_stem()
            .unwrap()
            .to_str()
            .unwrap()
            .to_string();
        let mut cmd = bin();
        cmd.args(["figure", name, "--digest"]);
        for i in m.paths(st, Some(&work)).0 {
            cmd.arg("--input").arg(i);
        }
        let o = cmd.output().unwrap();
        assert!(o.status.success(), "figure {stem}: {}", stderr(&o));
        let got = mask(&String::from_utf8(o.stdout).unwrap());
        let file: PathBuf = snaps.join(format!("{stem}.snap"));
        seen += 1;
        if update {
            std::fs::create_dir_all(&snaps).unwrap();
            std::fs::write(&file, &got).unwrap();
            continue;
        }
        match std::fs::read_to_string(&file) {
            Ok(want) if want == got => {}
            Ok(want) => failures.push(format!("{stem}: {}", first_difference(&want, &got))),
            Err(_) => failures.push(format!("{stem}: no snapshot {}", file.display())),
        }
    }
    // The movies of the paper's videos show seeds below 16, the same runs in both profiles (a run
    // is fixed by scene, parameters and seed), and the encoder is deterministic: the quick
    // profile's movies are the committed ones, byte for byte.
    let mut movies = 0;
    for st in m.stages.iter().filter(|s| s.kind == "movie") {
        let (_, outs) = m.paths(st, Some(&work));
        let made = std::fs::read(&outs[0]).unwrap();
        let committed = repo(&st.outputs[0]);
        movies += 1;
        if update {
            std::fs::write(&committed, &made).unwrap();
            continue;
        }
        if std::fs::read(&committed).ok().as_deref() != Some(&made[..]) {
            failures.push(format!(
                "{}: the quick profile's movie differs from the committed {}",
                st.name,
                committed.display()
            ));
        }
    }
    let _ = std::fs::remove_dir_all(&work);
    assert!(seen >= 25, "only {seen} figure stages in the manifest");
    assert!(movies >= 5, "only {movies} movie stages in the manifest");
    assert!(
        failures.is_empty(),
        "{} of {seen} figure values changed (UPDATE_SNAPSHOTS=1 to accept):\n{}",
        failures.len(),
        failures.join("\n")
    );
}
