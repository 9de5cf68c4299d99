//! A failed run, end to end: a sweep whose seed 3 is made to fail at a known time
//! (`inject_failure`) goes through `linkbots reproduce` (ensemble, analysis, a figure, the
//! claims), and every stage shows it: the point file records the failure's kind and step, the
//! tables count it per point and mark its row, the figure's caption and the claim's report say
//! how many runs failed, and no statistic counts it as a result.
#![allow(clippy::unwrap_used)]

mod common;

use common::{bin, stderr};
use std::path::Path;

const SEEDS: u64 = 16;
const FAILED_SEED: u64 = 3;
const TIME: f64 = 0.5;

const MANIFEST: &str = r#"description = "failed runs"
root = "."

[profile.quick]

[[stage]]
name = "ensemble/relaxation"
kind = "ensemble"
inputs = ["relaxation.toml"]
outputs = ["runs/relaxation"]

[[stage]]
name = "analyze/relaxation"
kind = "analyze"
inputs = ["runs/relaxation"]
outputs = ["tables/relaxation"]

[[stage]]
name = "figure/msd"
kind = "figure"
figure = "free-bot-msd"
inputs = ["tables/relaxation", "runs/relaxation"]
outputs = ["figures/msd.png", "figures/msd.svg", "figures/msd.md"]

[[stage]]
name = "claims"
kind = "claims"
inputs = ["claims.toml", "tables/relaxation"]
outputs = ["claims/claims.md", "claims/claims.csv"]
"#;

const CLAIMS: &str = r#"alpha = 0.05

[[claim]]
id = "relaxed"
quote = "test"
panel = "test"
figure = "free-bot-msd"
kind = "probability"
table = "relaxation"
select = {}
event = ["v_angle_end_deg >= 0"]
above = 0.5
why = "a claim over the runs of the point"
"#;

fn points_cell(dir: &Path, column: &str) -> i64 {
    let t = linkbots_tables::Table::read(&dir.join("tables/relaxation/points.csv")).unwrap();
    let c = t.index(column).unwrap();
    t.cell(0, c).int().unwrap()
}

#[test]
fn an_injected_failure_is_recorded_counted_and_shown_by_every_stage() {
    let dir = common::fresh_dir("failed", "pipeline");
    std::fs::copy(
        common::repo("pipelines/scenes/free-linkbot.toml"),
        dir.join("free-linkbot.toml"),
    )
    .unwrap();
    std::fs::write(
        dir.join("relaxation.toml"),
        format!(
            "scene = \"free-linkbot.toml\"\nseeds = {SEEDS}\nduration = 2\nrecord_every = 10\n\
             inject_failure = {{ seed_index = {FAILED_SEED}, time = {TIME} }}\n\n[[point]]\n"
        ),
    )
    .unwrap();
    std::fs::write(dir.join("claims.toml"), CLAIMS).unwrap();
    std::fs::write(dir.join("pipeline.toml"), MANIFEST).unwrap();
    let o = bin()
        .arg("reproduce")
        .arg(dir.join("pipeline.toml"))
        .args(["--profile", "quick"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));

    // The point file: seed 3 alone failed, non-finite, in the step after its frame at 0.5 s.
    let pf = linkbots_ensemble::pointfile::read_point(&dir.join("runs/relaxation/point-0000.h5"))
        .unwrap();
    let r = &pf.records;
    let failed: Vec<usize> = (0..r.status.len()).filter(|&i| r.status[i] != 0).collect();
    assert_eq!(failed, vec![FAILED_SEED as usize], "{:?}", r.status);
    let i = FAILED_SEED as usize;
    assert_eq!(r.status[i], linkbots_ensemble::pointfile::STATUS_NONFINITE);
    // dt = 1e-3 and frames every 10 steps: the frame at 0.5 s is step 500.
    assert_eq!(r.failure_step[i], 501);
    assert_eq!(r.valid_frames[i], 51, "frames 0..=50 are finite");

    // The tables: one failed run of 16 in the point, its row marked, the MSD over 15 runs.
    assert_eq!(points_cell(&dir, "failed_runs"), 1);
    assert_eq!(points_cell(&dir, "ok_runs"), SEEDS as i64 - 1);
    let runs = linkbots_tables::Table::read(&dir.join("tables/relaxation/runs.csv")).unwrap();
    let (sd, st) = (
        runs.index("seed_index").unwrap(),
        runs.index("status").unwrap(),
    );
    for row in 0..runs.height() {
        let failed = runs.cell(row, sd).int() == Some(FAILED_SEED as i64);
        assert_eq!(runs.cell(row, st).int() != Some(0), failed, "row {row}");
    }

    // The figure's caption says so.
    let caption = std::fs::read_to_string(dir.join("figures/msd.md")).unwrap();
    assert!(caption.contains("**1 of 16 runs failed**"), "{caption}");

    // The claim rests on 15 runs and says that one failed.
    let report = std::fs::read_to_string(dir.join("claims/claims.md")).unwrap();
    assert!(
        report.contains("n = 15 (**1 failed run(s)** in its points)"),
        "{report}"
    );
}

#[test]
fn an_injection_out_of_range_is_refused_naming_the_field() {
    let dir = common::fresh_dir("failed", "range");
    std::fs::copy(
        common::repo("pipelines/scenes/free-linkbot.toml"),
        dir.join("free-linkbot.toml"),
    )
    .unwrap();
    for (inject, field) in [
        (
            "{ seed_index = 16, time = 0.5 }",
            "inject_failure.seed_index",
        ),
        ("{ seed_index = 1, time = 2.0 }", "inject_failure.time"),
        ("{ seed_index = 1 }", "inject_failure.time"),
        ("{ seed = 1, time = 0.5 }", "inject_failure.seed"),
        ("3", "inject_failure"),
    ] {
        let sweep = dir.join("s.toml");
        std::fs::write(
            &sweep,
            format!(
                "scene = \"free-linkbot.toml\"\nseeds = 16\nduration = 2\ninject_failure = {inject}\n\n[[point]]\n"
            ),
        )
        .unwrap();
        let o = bin()
            .args(["ensemble", "run"])
            .arg(&sweep)
            .arg("--out")
            .arg(dir.join("out"))
            .output()
            .unwrap();
        common::fails_with(&o, &["s.toml", field]);
    }
}

/// The frame a failure is injected at is the first recorded frame at or after its time, also
/// where the division lands a hair above a whole number (0.07 s / 0.01 s = 7.000000000000001).
#[test]
fn the_injected_frame_is_the_first_at_or_after_the_time() {
    let frame = |t: f64| {
        linkbots_ensemble::sweep::Injection {
            seed_index: 0,
            time: t,
        }
        .frame(1e-3, 10)
    };
    assert_eq!(
        [0.0, 0.07, 0.14, 0.5, 0.0701, 1.12].map(frame),
        [0, 7, 14, 50, 8, 112]
    );
}
