//! The classifiers against the labelled set (`data/labels/labels.csv`, runs labelled by eye from
//! their contact sheets, blind to the classifiers): every labelled sweep is run afresh at the
//! quick profile's 16 seeds, analysed, and each classifier's agreement with the eye, per class,
//! must stay at or above its floor: 0.90, or for a class measured below that (a documented
//! exception, `docs/analysis.md`, "Labelled runs") its measured agreement less 0.05.
//!
//! The labels describe the runs as simulated when they were labelled (the engine fingerprint in
//! `data/labels/README.md`): an engine change that alters many labelled runs shows up here as a
//! drop, and then the labelled runs need looking at again.
#![allow(clippy::unwrap_used)]

mod common;

use common::{bin, ok, repo};
use linkbots_analysis::labels::{Classifier, agreement, read_labels};
use std::collections::BTreeSet;

/// Classes measured below 0.90 when the labels were made (2026-12-16, quick-profile tables),
/// with their measured agreement (classifier, eye's class, agreement); every other class is
/// held to 0.90. Why each is low: `docs/analysis.md`, "Labelled runs". They are the open part
/// of the classifier work, not accepted values.
const EXCEPTIONS: &[(Classifier, &str, f64)] = &[
    // Slow creep (0.2-0.4 cm/s), single reversals and rocking drift the eye calls translation.
    (Classifier::Gait, "translation", 20.0 / 28.0),
    // Chains wholly through the gap for a moment that came back: the event counts them.
    (Classifier::GapPassage, "not passed", 13.0 / 19.0),
    // Centre-bot contact and end displacement: pass read as push or pull, rings as push.
    (Classifier::Transport, "enclosure", 20.0 / 23.0),
    (Classifier::Transport, "pass", 7.0 / 34.0),
    (Classifier::Transport, "pull", 1.0 / 4.0),
    (Classifier::Transport, "push", 29.0 / 40.0),
    (Classifier::Transport, "wrap", 14.0 / 19.0),
    // The N = 7 chain goes through, then round the 200 cm wall's end and back.
    (Classifier::TwoLinkbots, "neither through", 15.0 / 29.0),
    (Classifier::TwoLinkbots, "only N = 15 through", 0.0),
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
        ok(bin()
            .args(["ensemble", "run"])
            .arg(repo(&format!("pipelines/sweeps/{s}.toml")))
            .arg("--out")
            .arg(&out)
            .args(["--seeds", "16"]));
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
