//! The classifiers against the labelled set (`data/labels/labels.csv`, runs labelled by eye from
//! their contact sheets, blind to the classifiers): every labelled sweep is run afresh with as
//! many seeds as its highest labelled seed index needs, analysed, and each classifier's recall
//! (per class of the eye) and precision (per class of the classifier) must stay at or above its
//! floor: 0.90, or for a class measured below that (a documented exception, `docs/analysis.md`,
//! "Labelled runs") its measured value less 0.05.
//!
//! The labels describe the runs as simulated when they were labelled (the engine fingerprint in
//! `data/labels/README.md`): an engine change that alters many labelled runs shows up here as a
//! drop, and then the labelled runs need looking at again.
#![allow(clippy::unwrap_used)]

mod common;

use common::{bin, ok, repo};
use linkbots_analysis::labels::{Classifier, agreement, read_labels};
use std::collections::BTreeSet;

/// Classes measured below 0.90 with the rules of 2026-12-16 (round 3 of the labels held out),
/// with their measured agreement (classifier, eye's class, agreement); every other class is held
/// to 0.90. Why each is low: `docs/analysis.md`, "Labelled runs". They are the open part of the
/// classifier work, not accepted values.
const EXCEPTIONS: &[(Classifier, &str, f64)] = &[
    // Flat chains wandering within ~5 cm read as small oscillations (amplitude >= 1 cm), and
    // chains that slid and then stopped for good, which the eye labels by the end.
    (Classifier::Gait, "stationary", 42.0 / 52.0),
    // Drifts with steps back of 2-12 cm: reversals by the rule, "small steps back" by eye.
    (Classifier::Gait, "translation", 39.0 / 45.0),
    // Carried, then brought back (net < 7.5 cm), and sideways carries that end just behind.
    (Classifier::Transport, "push", 62.0 / 70.0),
];

#[test]
fn every_classifier_agrees_with_the_labelled_runs() {
    let labels = read_labels(&repo("data/labels/labels.csv")).unwrap();
    assert!(labels.len() >= 200, "{} labels", labels.len());
    let dir = common::fresh_dir("labels", "runs");
    let tables = dir.join("tables");
    let sweeps: BTreeSet<&str> = labels.iter().map(|l| l.sweep.as_str()).collect();
    for s in &sweeps {
        let out = dir.join(s);
        let seeds = labels
            .iter()
            .filter(|l| l.sweep == *s)
            .map(|l| l.seed + 1)
            .max()
            .unwrap_or(0)
            .max(16);
        ok(bin()
            .args(["ensemble", "run"])
            .arg(repo(&format!("pipelines/sweeps/{s}.toml")))
            .arg("--out")
            .arg(&out)
            .args(["--seeds", &seeds.to_string()]));
        ok(bin()
            .arg("analyze")
            .arg(&out)
            .arg("--out")
            .arg(tables.join(s)));
    }
    let by = agreement(&labels, &tables).unwrap();
    let mut bad = Vec::new();
    for (k, c) in &by {
        println!("{}\n{}", k.name(), c.markdown());
        for a in c.per_class() {
            let floor = EXCEPTIONS
                .iter()
                .find(|(ek, ec, _)| ek == k && *ec == a.class)
                .map_or(0.90, |e| e.2 - 0.05);
            if a.p.0 < floor {
                bad.push(format!(
                    "{} / {}: {}/{} = {:.2} < {floor:.2}",
                    k.name(),
                    a.class,
                    a.agree,
                    a.runs,
                    a.p.0
                ));
            }
        }
    }
    assert!(bad.is_empty(), "agreement dropped:\n{}", bad.join("\n"));
}
