//! The labelled set against the classifiers: runs labelled by eye from their contact sheets,
//! blind to the classifiers (`data/labels/labels.csv`, `docs/analysis.md`, "Labelled runs"),
//! compared with what the analysis tables say about the same runs, per class, as confusion
//! matrices with Wilson 95 % intervals: recall (of the runs the eye put in a class, the share the
//! classifier put there too) and precision (of the runs the classifier put in a class, the
//! share the eye put there too). A classifier with high recall and low precision inflates its
//! class's probability; both are held to the same floor (`tests/labels.rs`).
//!
//! Every classifier is compared one to one with the eye's classes, by end state where the class
//! words are about the end (gap passage, two link-bots: `gap_outcome`, `two_chain_outcome`).
//! Runs labelled `other` (fits no class of its scene) are counted but left out of the
//! agreement.

use crate::error::Error;
use crate::stats::wilson;
use linkbots_tables::{Table, schema};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One labelled run.
#[derive(Debug, Clone, PartialEq)]
pub struct Label {
    /// Opaque id the labeller saw (`r000`, ...).
    pub id: String,
    /// Sweep file stem (`gaits-phase`, ...): its tables are `<tables>/<sweep>/runs.csv`.
    pub sweep: String,
    /// Point index.
    pub point: i64,
    /// Seed index.
    pub seed: i64,
    /// How the run was drawn: `random` per point, or `stratified` from a rare predicted class.
    pub drawn: String,
    /// The eye's class.
    pub label: String,
    /// `sure` or `unsure`.
    pub confidence: String,
    /// One line: what the labeller saw.
    pub reason: String,
}

/// The classifier a sweep's runs are compared with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Classifier {
    /// `gait` column: translation, oscillation, stationary.
    Gait,
    /// `gap_outcome` at a gap: passed, blocked, slid away.
    GapPassage,
    /// `passage_time_s` at broken walls: passed / trapped.
    BrokenWalls,
    /// `leave_time_s` at a curved obstacle: left / followed.
    Curved,
    /// `transport` column: push, pull, pass, wrap, enclosure, none.
    Transport,
    /// `two_chain_outcome`: which of the two link-bots ended through.
    TwoLinkbots,
}

impl Classifier {
    /// The classifier of a sweep's labels, by sweep name.
    pub fn of_sweep(sweep: &str) -> Option<Classifier> {
        Some(match sweep {
            s if s.starts_with("gaits") || s.starts_with("wall") => Classifier::Gait,
            "gap-width" => Classifier::GapPassage,
            s if s.starts_with("broken-walls") => Classifier::BrokenWalls,
            s if s.starts_with("curved") => Classifier::Curved,
            "transport" | "enclosure" => Classifier::Transport,
            "two-linkbots" => Classifier::TwoLinkbots,
            _ => return None,
        })
    }

    /// Name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Classifier::Gait => "gait at a wall",
            Classifier::GapPassage => "passage through a gap",
            Classifier::BrokenWalls => "broken walls",
            Classifier::Curved => "curved obstacle",
            Classifier::Transport => "transport",
            Classifier::TwoLinkbots => "two link-bots",
        }
    }

    /// The classifier's label of one row of the runs table (`col` gives a cell by name;
    /// `""` is null). `Err` is [`Error::Cell`], naming the column the row lacks, for the caller
    /// to attach the table's file to.
    pub fn machine(self, col: &dyn Fn(&str) -> Option<String>) -> Result<String, Error> {
        let cell = |name: &str| {
            col(name).ok_or_else(|| Error::Cell {
                column: name.to_string(),
            })
        };
        let has = |name: &str| cell(name).map(|v| !v.is_empty());
        Ok(match self {
            Classifier::Gait | Classifier::Transport => {
                let v = cell(if self == Classifier::Gait {
                    "gait"
                } else {
                    "transport"
                })?;
                if v.is_empty() {
                    "unclassified".into()
                } else {
                    v
                }
            }
            Classifier::GapPassage => cell("gap_outcome")?,
            Classifier::BrokenWalls => {
                if has("passage_time_s")? {
                    "passed".into()
                } else {
                    "trapped".into()
                }
            }
            Classifier::Curved => {
                if has("leave_time_s")? {
                    "left".into()
                } else {
                    "followed".into()
                }
            }
            // Chain 0 of the two-link-bot scene is the N = 15 blocker, chain 1 the N = 7.
            Classifier::TwoLinkbots => match cell("two_chain_outcome")?.as_str() {
                "both" => "both through".into(),
                "chain 0 only" => "only N = 15 through".into(),
                "chain 1 only" => "only N = 7 through".into(),
                "neither" => "neither through".into(),
                other => other.to_string(),
            },
        })
    }
}

/// Reads `labels.csv` (its columns: [`schema::LABELS`]), typed by that schema: a point or
/// seed that is not an integer is an error naming the file and the column.
pub fn read_labels(path: &Path) -> Result<Vec<Label>, Error> {
    let t = Table::read_as(path, Some(&schema::LABELS))?;
    let [id, sw, pt, sd, dr, lb, cf, rs] = [
        "id",
        "sweep",
        "point",
        "seed_index",
        "drawn",
        "label",
        "confidence",
        "reason",
    ]
    .map(|name| t.need(name));
    let (id, sw, pt, sd, dr, lb, cf, rs) = (id?, sw?, pt?, sd?, dr?, lb?, cf?, rs?);
    (0..t.height())
        .map(|r| {
            let text = |c: usize| t.cell(r, c).to_string();
            let int = |c: usize, field: &'static str| {
                t.cell(r, c).int().ok_or_else(|| Error::Label {
                    file: path.to_path_buf(),
                    line: r + 2,
                    field,
                    value: text(c),
                })
            };
            Ok(Label {
                id: text(id),
                sweep: text(sw),
                point: int(pt, "point")?,
                seed: int(sd, "seed_index")?,
                drawn: text(dr),
                label: text(lb),
                confidence: text(cf),
                reason: text(rs),
            })
        })
        .collect()
}

/// Labels against one classifier: counts of (eye, classifier) pairs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Confusion {
    /// (eye's class, classifier's class) -> runs.
    pub counts: BTreeMap<(String, String), usize>,
    /// Runs the eye labelled `other`, left out.
    pub other: usize,
}

/// Agreement on one class: runs both the eye and the classifier put in it, of all runs one
/// side put in it (the eye for recall, the classifier for precision), with the Wilson 95 %
/// interval.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassAgreement {
    /// The class.
    pub class: String,
    /// Runs both sides put in the class.
    pub agree: usize,
    /// Runs the eye (recall) or the classifier (precision) put in the class.
    pub runs: usize,
    /// agree / runs and its interval.
    pub p: (f64, f64, f64),
}

impl Confusion {
    fn add(&mut self, human: String, machine: String) {
        *self.counts.entry((human, machine)).or_insert(0) += 1;
    }

    /// Every class that occurs on either side, sorted.
    pub fn classes(&self) -> Vec<String> {
        let mut c: Vec<String> = self
            .counts
            .keys()
            .flat_map(|(h, m)| [h.clone(), m.clone()])
            .collect();
        c.sort();
        c.dedup();
        c
    }

    /// Recall per class of the eye: of the runs the eye put in the class, the share the
    /// classifier put there too.
    pub fn per_class(&self) -> Vec<ClassAgreement> {
        self.agreement(true)
    }

    /// Precision per class of the classifier: of the runs the classifier put in the class,
    /// the share the eye put there too.
    pub fn precision(&self) -> Vec<ClassAgreement> {
        self.agreement(false)
    }

    /// Per class of the eye (`by_eye`, recall) or of the classifier (precision).
    fn agreement(&self, by_eye: bool) -> Vec<ClassAgreement> {
        let mut by: BTreeMap<&str, (usize, usize)> = BTreeMap::new();
        for ((h, m), &n) in &self.counts {
            let e = by.entry(if by_eye { h } else { m }).or_default();
            e.1 += n;
            if h == m {
                e.0 += n;
            }
        }
        by.into_iter()
            .map(|(c, (k, n))| ClassAgreement {
                class: c.to_string(),
                agree: k,
                runs: n,
                p: wilson(k, n),
            })
            .collect()
    }

    /// The matrix (rows: eye, columns: classifier) with recall per row and precision per
    /// column, as Markdown.
    pub fn markdown(&self) -> String {
        let cls = self.classes();
        let mut s = String::from("| eye \\ classifier |");
        for c in &cls {
            s.push_str(&format!(" {c} |"));
        }
        s.push_str(" recall (95 % interval) |\n|---|");
        for _ in &cls {
            s.push_str("---|");
        }
        s.push_str("---|\n");
        let per: BTreeMap<String, ClassAgreement> = self
            .per_class()
            .into_iter()
            .map(|a| (a.class.clone(), a))
            .collect();
        for h in &cls {
            let Some(a) = per.get(h) else { continue };
            s.push_str(&format!("| **{h}** |"));
            for m in &cls {
                let n = self
                    .counts
                    .get(&(h.clone(), m.clone()))
                    .copied()
                    .unwrap_or(0);
                s.push_str(&format!(" {n} |"));
            }
            s.push_str(&format!(
                " {}/{} = {:.2} ({:.2}-{:.2}) |\n",
                a.agree, a.runs, a.p.0, a.p.1, a.p.2
            ));
        }
        let prec: BTreeMap<String, ClassAgreement> = self
            .precision()
            .into_iter()
            .map(|a| (a.class.clone(), a))
            .collect();
        s.push_str("| precision |");
        for m in &cls {
            match prec.get(m) {
                Some(a) => s.push_str(&format!(
                    " {}/{} = {:.2} ({:.2}-{:.2}) |",
                    a.agree, a.runs, a.p.0, a.p.1, a.p.2
                )),
                None => s.push_str(" - |"),
            }
        }
        s.push_str(" |\n");
        if self.other > 0 {
            s.push_str(&format!(
                "\n{} run(s) labelled `other` by eye are left out.\n",
                self.other
            ));
        }
        s
    }
}

/// Compares every label with the runs table of its sweep under `tables` (the directory that
/// holds `<sweep>/runs.csv`). Labels of sweeps with no classifier are an error.
pub fn agreement(
    labels: &[Label],
    tables: &Path,
) -> Result<BTreeMap<Classifier, Confusion>, Error> {
    let mut out: BTreeMap<Classifier, Confusion> = BTreeMap::new();
    let mut cache: BTreeMap<String, Table> = BTreeMap::new();
    for l in labels {
        let k = Classifier::of_sweep(&l.sweep).ok_or_else(|| Error::NoClassifier {
            label: l.id.clone(),
            sweep: l.sweep.clone(),
        })?;
        // Named as `<tables>/<sweep>/runs.csv` in messages, exactly as given.
        let table = PathBuf::from(format!("{}/{}/runs.csv", tables.display(), l.sweep));
        if !cache.contains_key(&l.sweep) {
            let path = tables.join(&l.sweep).join("runs.csv");
            cache.insert(l.sweep.clone(), Table::read(&path)?);
        }
        let runs = &cache[&l.sweep];
        let (pc, sc) = (
            runs.index("point")
                .ok_or(Error::RunsKey { column: "point" })?,
            runs.index("seed_index").ok_or(Error::RunsKey {
                column: "seed_index",
            })?,
        );
        let row = (0..runs.height())
            .find(|&r| {
                runs.cell(r, pc).int() == Some(l.point) && runs.cell(r, sc).int() == Some(l.seed)
            })
            .ok_or_else(|| Error::NoRun {
                label: l.id.clone(),
                point: l.point,
                seed: l.seed,
                table: table.clone(),
            })?;
        // The classifier reads class names and whether a time is null: each cell as the CSV
        // has it (null as "").
        let cell = |name: &str| runs.index(name).map(|c| runs.cell(row, c).to_string());
        let machine = k.machine(&cell).map_err(|e| match e {
            Error::Cell { column } => Error::Column { table, column },
            other => other,
        })?;
        let c = out.entry(k).or_default();
        if l.label == "other" {
            c.other += 1;
        } else {
            c.add(l.label.clone(), machine);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agreement_counts_the_diagonal_per_class_of_the_eye() {
        let mut c = Confusion::default();
        for (h, m, n) in [
            ("push", "push", 8),
            ("push", "wrap", 2),
            ("wrap", "wrap", 5),
        ] {
            for _ in 0..n {
                c.add(h.into(), m.into());
            }
        }
        let per = c.per_class();
        assert_eq!(per[0].class, "push");
        assert_eq!((per[0].agree, per[0].runs), (8, 10));
        assert!(per[0].p.1 < 0.8 && per[0].p.2 > 0.8);
        assert_eq!((per[1].agree, per[1].runs), (5, 5));
        let md = c.markdown();
        assert!(md.contains("| **push** | 8 | 2 | 8/10 = 0.80"), "{md}");
        // Precision reads the columns: all 8 runs called push are push by eye, 5 of the 7
        // called wrap are wrap.
        let prec = c.precision();
        assert_eq!(
            (prec[0].class.as_str(), prec[0].agree, prec[0].runs),
            ("push", 8, 8)
        );
        assert_eq!(
            (prec[1].class.as_str(), prec[1].agree, prec[1].runs),
            ("wrap", 5, 7)
        );
        assert!(
            md.contains("| precision | 8/8 = 1.00 (0.68-1.00) | 5/7 = 0.71"),
            "{md}"
        );
    }

    #[test]
    fn end_state_columns_give_the_eye_classes() {
        let gap =
            |v: &'static str| move |name: &str| (name == "gap_outcome").then(|| v.to_string());
        assert_eq!(
            Classifier::GapPassage
                .machine(&gap("blocked"))
                .ok()
                .as_deref(),
            Some("blocked")
        );
        let two = |v: &'static str| {
            move |name: &str| (name == "two_chain_outcome").then(|| v.to_string())
        };
        let k = Classifier::TwoLinkbots;
        assert_eq!(
            k.machine(&two("chain 0 only")).ok().as_deref(),
            Some("only N = 15 through")
        );
        assert_eq!(
            k.machine(&two("chain 1 only")).ok().as_deref(),
            Some("only N = 7 through")
        );
        assert_eq!(
            k.machine(&two("neither")).ok().as_deref(),
            Some("neither through")
        );
        assert!(matches!(
            k.machine(&gap("blocked")),
            Err(crate::error::Error::Cell { column }) if column == "two_chain_outcome"
        ));
    }
}
