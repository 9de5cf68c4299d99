//! The classifiers against the labelled set (`data/labels/labels.csv`, runs labelled by eye from
//! their contact sheets, blind to the classifiers).
//!
//! The labels reach seed index 999 (round 4 draws from the paper profile's 1000 seeds), too many
//! runs to simulate in CI, so the test has two halves:
//! 1. every labelled sweep is run afresh at 64 seeds and analysed, and each run's classifier
//!    labels must equal those of the committed study (`reports/tables/<sweep>/runs`): the
//!    committed tables are what this code gives;
//! 2. each classifier's recall (per class of the eye) and precision (per class of the
//!    classifier) over all labels, read from the committed tables, must stay at or above its
//!    floor: 0.90, or for a class measured below that (a documented exception,
//!    `docs/analysis.md`, "Labelled runs") its measured value less 0.05.
//!
//! The labels describe the runs as simulated when they were labelled (the engine fingerprint in
//! `data/labels/README.md`): an engine change that alters labelled runs shows up in half 1 as a
//! difference from the committed study (which then must be regenerated) and in half 2 as a drop.
#![allow(clippy::unwrap_used)]

mod common;

use common::{bin, ok, repo};
use linkbots_analysis::labels::{Classifier, agreement, read_labels};
use std::collections::{BTreeMap, BTreeSet};

/// Seeds per labelled sweep run afresh.
const FRESH_SEEDS: usize = 64;

/// Which side of the matrix a floor is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Recall,
    Precision,
}

/// Classes measured below 0.90 over all labels (rounds 1-4) with the rules of 2026-12-24, with
/// their measured value (classifier, class, side, value); every other class and side is held to
/// 0.90. Why each is low: `docs/analysis.md`, "Labelled runs". They are the open part of the
/// classifier work, not accepted values; the claims correct for them (docs/claims.md,
/// "Corrected probabilities").
const EXCEPTIONS: &[(Classifier, &str, Side, f64)] = &[
    // Drifts with steps back of 2-12 cm that the eye calls translation (round 1-3 design half).
    (
        Classifier::Gait,
        "oscillation",
        Side::Precision,
        61.0 / 70.0,
    ),
    // Slow creeps of 6-10 cm over the run: stationary by the rule's 0.2 cm/s, translation by
    // eye; and the same drifts with steps back.
    (Classifier::Gait, "translation", Side::Recall, 68.0 / 82.0),
    (
        Classifier::Gait,
        "translation",
        Side::Precision,
        68.0 / 76.0,
    ),
    // Discs held and looping together 10-26 cm from where they were touched: wrap by eye,
    // push or pull by the loop ratio.
    (Classifier::Transport, "wrap", Side::Recall, 42.0 / 49.0),
    (Classifier::Transport, "pull", Side::Precision, 12.0 / 20.0),
];

/// What a classifier says of one runs-table row, keyed by (point, seed).
fn machine_labels(k: Classifier, table: &std::path::Path) -> BTreeMap<(i64, i64), String> {
    let t = linkbots_tables::Table::read(table).unwrap();
    let (p, s) = (t.need("point").unwrap(), t.need("seed_index").unwrap());
    (0..t.height())
        .map(|r| {
            let cell = |n: &str| t.index(n).map(|i| t.cell(r, i).to_string());
            (
                (t.cell(r, p).int().unwrap(), t.cell(r, s).int().unwrap()),
                k.machine(&cell)
                    .unwrap_or_else(|e| panic!("{}: {e}", table.display())),
            )
        })
        .collect()
}

#[test]
fn every_classifier_agrees_with_the_labelled_runs() {
    let labels = read_labels(&repo("data/labels/labels.csv")).unwrap();
    assert!(labels.len() >= 800, "{} labels", labels.len());
    let committed = repo("reports/tables");
    let dir = common::fresh_dir("labels", "runs");
    let sweeps: BTreeSet<&str> = labels.iter().map(|l| l.sweep.as_str()).collect();
    let mut differ = Vec::new();
    for s in &sweeps {
        let out = dir.join(s);
        ok(bin()
            .args(["ensemble", "run"])
            .arg(repo(&format!("pipelines/sweeps/{s}.toml")))
            .arg("--out")
            .arg(&out)
            .args(["--seeds", &FRESH_SEEDS.to_string()]));
        let tables = dir.join("tables").join(s);
        ok(bin().arg("analyze").arg(&out).arg("--out").arg(&tables));
        let k = Classifier::of_sweep(s).unwrap();
        let fresh = machine_labels(k, &tables.join("runs.csv"));
        let study = machine_labels(k, &committed.join(s).join("runs.csv"));
        assert!(
            !fresh.is_empty() && fresh.len().is_multiple_of(FRESH_SEEDS),
            "{s}: {} fresh runs",
            fresh.len()
        );
        for (key, m) in &fresh {
            match study.get(key) {
                Some(c) if c == m => {}
                other => differ.push(format!("{s} {key:?}: fresh {m}, committed {other:?}")),
            }
        }
    }
    assert!(
        differ.is_empty(),
        "the committed study is not what this code gives (regenerate it):\n{}",
        differ.join("\n")
    );
    // The fresh runs (about 350 MB) are only needed for the comparison above; a failure keeps
    // them for a look.
    let _ = std::fs::remove_dir_all(&dir);
    let by = agreement(&labels, &committed).unwrap();
    // The claims' error model (`linkbots labels --error-model`) is the one these labels and
    // tables give.
    let random: Vec<_> = labels
        .iter()
        .filter(|l| linkbots_claims::correction::RANDOM_DRAWS.contains(&l.drawn.as_str()))
        .cloned()
        .collect();
    let model = linkbots_claims::correction::ErrorModel::from_confusions(
        &agreement(&random, &committed).unwrap(),
        "",
    );
    assert_eq!(
        std::fs::read_to_string(repo("data/labels/error-model.csv")).unwrap(),
        model.csv(),
        "data/labels/error-model.csv is stale: run `linkbots labels --error-model data/labels/error-model.csv`"
    );
    let mut bad = Vec::new();
    for (k, c) in &by {
        println!("{}\n{}", k.name(), c.markdown());
        for (side, per) in [
            (Side::Recall, c.per_class()),
            (Side::Precision, c.precision()),
        ] {
            for a in per {
                let floor = EXCEPTIONS
                    .iter()
                    .find(|(ek, ec, es, _)| ek == k && *ec == a.class && *es == side)
                    .map_or(0.90, |e| e.3 - 0.05);
                if a.p.0 < floor {
                    bad.push(format!(
                        "{} / {} {side:?}: {}/{} = {:.2} < {floor:.2}",
                        k.name(),
                        a.class,
                        a.agree,
                        a.runs,
                        a.p.0
                    ));
                }
            }
        }
    }
    assert!(bad.is_empty(), "agreement dropped:\n{}", bad.join("\n"));
}
