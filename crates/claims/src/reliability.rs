//! Which classes a claim may be read from: each classifier class's recall and precision on the
//! held-out labelled round (docs/claims.md, "Classes below the floor").
//!
//! Issue 27 asks for precision and recall of at least [`FLOOR`] for every class of every
//! classifier, measured on a fresh blind round drawn in proportion to the population, or the
//! class documented as unreliable and its claims marked. `linkbots labels --drawn random4
//! --reliability data/labels/reliability.csv` writes the counts of that round; the claims stage
//! reads them and marks every claim whose events, run filters or scores read a class below the
//! floor on either measure, or a class with fewer than [`MIN_RUNS`] runs behind either. The mark does
//! not change a verdict: the corrected probabilities already carry the measured error rates; it
//! says that the class itself is not one a person would sign for at the floor.

use crate::condition::Condition;
use crate::correction::{classes_of, count, csv_lines, model_error};
use crate::error::Error;
use crate::spec::{Measure, Selection, Statement, TrendMeasure};
use linkbots_analysis::labels::{Classifier, Confusion};
use linkbots_analysis::stats::wilson;
use std::collections::BTreeMap;
use std::path::Path;

/// The smallest recall and precision (point estimates on the held-out round) of a class that
/// claims may rest on unmarked.
pub const FLOOR: f64 = 0.90;

/// The fewest runs behind a recall or a precision for it to count as measured: below 10, one
/// misclassified run takes a perfect score under the floor, so a perfect score says little.
pub const MIN_RUNS: usize = 10;

const HEADER: &str = "classifier,class,recall_agree,recall_runs,precision_agree,precision_runs";

/// Agreement counts of one class on the held-out round: (runs both put in it, runs the eye put
/// in it) for recall, (runs both put in it, runs the classifier put in it) for precision.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Score {
    /// Recall: (agree, eye's runs of the class).
    pub recall: (usize, usize),
    /// Precision: (agree, classifier's runs of the class).
    pub precision: (usize, usize),
}

impl Score {
    fn share((k, n): (usize, usize)) -> Option<f64> {
        (n > 0).then(|| k as f64 / n as f64)
    }

    /// Whether both measures rest on at least [`MIN_RUNS`] runs and reach [`FLOOR`].
    pub fn reliable(&self) -> bool {
        [self.recall, self.precision]
            .iter()
            .all(|&m| m.1 >= MIN_RUNS && Score::share(m).is_some_and(|p| p >= FLOOR))
    }

    fn describe(m: (usize, usize)) -> String {
        match Score::share(m) {
            Some(p) => {
                let (_, lo, hi) = wilson(m.0, m.1);
                format!("{}/{} = {p:.2} ({lo:.2}-{hi:.2})", m.0, m.1)
            }
            None => "not measured (no run)".into(),
        }
    }
}

/// One class a claim reads that misses the floor.
#[derive(Debug, Clone, PartialEq)]
pub struct Weak {
    /// The classifier's key (`gait`, `transport`, ...).
    pub classifier: String,
    /// The class, in the eye's words.
    pub class: String,
    /// Its counts on the held-out round (zeros where the round has none).
    pub score: Score,
}

impl Weak {
    /// For the report: `gait translation (recall 28/36 = 0.78 (0.62-0.88), precision ...)`.
    pub fn describe(&self) -> String {
        format!(
            "{} {} (recall {}, precision {})",
            self.classifier,
            self.class,
            Score::describe(self.score.recall),
            Score::describe(self.score.precision)
        )
    }
}

/// The held-out round's counts per (classifier key, eye class).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Reliability {
    /// The file it was read from (for the report).
    pub source: String,
    scores: BTreeMap<(String, String), Score>,
}

impl Reliability {
    /// From the confusion matrices of `linkbots_analysis::labels::agreement` over the held-out
    /// round's labels; classifiers the claims do not read are left out.
    pub fn from_confusions(by: &BTreeMap<Classifier, Confusion>, source: &str) -> Reliability {
        let mut scores: BTreeMap<(String, String), Score> = BTreeMap::new();
        for (c, conf) in by {
            let Some(key) = crate::correction::key_of(*c) else {
                continue;
            };
            for a in conf.per_class() {
                scores
                    .entry((key.to_string(), a.class.clone()))
                    .or_default()
                    .recall = (a.agree, a.runs);
            }
            for a in conf.precision() {
                scores
                    .entry((key.to_string(), a.class.clone()))
                    .or_default()
                    .precision = (a.agree, a.runs);
            }
        }
        Reliability {
            source: source.to_string(),
            scores,
        }
    }

    /// The file `linkbots labels --reliability` writes.
    pub fn csv(&self) -> String {
        let mut s = format!("{HEADER}\n");
        for ((k, c), sc) in &self.scores {
            s.push_str(&format!(
                "{k},{c},{},{},{},{}\n",
                sc.recall.0, sc.recall.1, sc.precision.0, sc.precision.1
            ));
        }
        s
    }

    /// Reads the file [`Reliability::csv`] writes; a bad line is an error naming it.
    pub fn read(path: &Path) -> Result<Reliability, Error> {
        let mut scores = BTreeMap::new();
        for (line, f) in csv_lines(path, HEADER)? {
            let n = |j: usize| count(path, line, HEADER, &f, j);
            let sc = Score {
                recall: (n(2)?, n(3)?),
                precision: (n(4)?, n(5)?),
            };
            for (what, (k, n)) in [("recall", sc.recall), ("precision", sc.precision)] {
                if k > n {
                    return Err(model_error(
                        path,
                        line,
                        format!("{what}_agree {k} exceeds {what}_runs {n} (allowed 0..={n})"),
                    ));
                }
            }
            scores.insert((f[0].clone(), f[1].clone()), sc);
        }
        Ok(Reliability {
            source: path.display().to_string(),
            scores,
        })
    }

    /// The classes below the floor that a claim reads, in order, without repeats.
    pub fn weak(&self, st: &Statement) -> Vec<Weak> {
        let mut out: Vec<Weak> = Vec::new();
        for (key, class) in read_classes(st) {
            let score = self
                .scores
                .get(&(key.to_string(), class.clone()))
                .copied()
                .unwrap_or_default();
            let w = Weak {
                classifier: key.to_string(),
                class,
                score,
            };
            if !score.reliable() && !out.contains(&w) {
                out.push(w);
            }
        }
        out
    }
}

/// Every (classifier key, eye class) a statement reads: the classes its events and run filters
/// select, and every class of a scored class column.
fn read_classes(st: &Statement) -> Vec<(&'static str, String)> {
    let mut conds: Vec<&Condition> = Vec::new();
    let mut scored: Vec<&str> = Vec::new();
    let (selections, measures): (Vec<&Selection>, Vec<&Measure>) = match st {
        Statement::Probability { sel, event, .. } => {
            conds.extend(event.iter());
            (vec![sel], vec![])
        }
        Statement::Ordering { a, b, measure, .. } => (vec![a, b], vec![measure]),
        Statement::Trend { sel, measure, .. } => match measure {
            TrendMeasure::Runs(m) => (vec![sel], vec![m]),
            TrendMeasure::Mode(_) => (vec![sel], vec![]),
        },
        Statement::Monotone { sel, measure, .. } => (vec![sel], vec![measure]),
        Statement::Equivalence { sel, measures, .. } => (vec![sel], measures.iter().collect()),
        Statement::Range { sel, .. } => (vec![sel], vec![]),
    };
    for m in measures {
        match m {
            Measure::Event(ev) => conds.extend(ev.iter()),
            Measure::Value {
                column,
                scores: Some(_),
            } => scored.push(column),
            Measure::Value { .. } => {}
        }
    }
    for s in selections {
        conds.extend(s.among.iter());
    }
    let mut out = Vec::new();
    for c in conds {
        if let Some((key, classes)) = classes_of(&c.column, Some(c)) {
            out.extend(classes.into_iter().map(|k| (key, k)));
        }
    }
    for col in scored {
        if let Some((key, classes)) = classes_of(col, None) {
            out.extend(classes.into_iter().map(|k| (key, k)));
        }
    }
    out
}
