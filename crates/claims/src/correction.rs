//! Class probabilities corrected for classifier error (docs/claims.md, "Corrected
//! probabilities").
//!
//! A classifier's share of a class, q, is not the share of runs a person would put in it, p:
//! with the misclassification matrix M (M[m][e] = P(classifier says m | eye says e)), q = M p.
//! The labelled runs drawn at random (`drawn` = `random`, `random3`, `random4`: in proportion to
//! the population, so P(m | e) is estimated without weights) give M; each claim's runs give q;
//! p is the point of the simplex whose image M p is nearest to q (least squares, projected
//! gradient), which is M^-1 q where that lies in the simplex. The interval carries both
//! uncertainties: a bootstrap resamples the labelled runs (a new M) and the claim's runs (a new
//! q, multinomial from Jeffreys-smoothed shares) together, 1000 times, and the replicates'
//! standard deviation is the estimate's standard error, from which the interval and the two
//! one-sided p-values follow as for a normal estimate (a tail share of 1000 replicates cannot go below 1/1001, while Holm
//! over the claims family needs p-values down to alpha / 64).
//!
//! The assumption, stated in the report: the error rates per eye class are the same at every
//! point and in every table the classifier runs on (a transportable M). The labels describe the
//! default reading's runs; the literal reading is corrected with the same M.

use crate::condition::Condition;
use crate::error::Error;
use linkbots_analysis::labels::{Classifier, Confusion};
use linkbots_tables::Cell;
use rand_xoshiro::Xoshiro256PlusPlus;
use rand_xoshiro::rand_core::{Rng, SeedableRng};
use std::collections::BTreeMap;
use std::path::Path;

/// Labels drawn in proportion to the population (not stratified by a classifier's label).
pub const RANDOM_DRAWS: &[&str] = &["random", "random3", "random4"];

/// Bootstrap replicates per corrected estimate.
pub const REPLICATES: usize = 1000;

/// A classifier whose class column the claims read: its key in the error-model file, the
/// runs.csv column, and how each cell value reads as the eye's class.
struct Kind {
    key: &'static str,
    classifier: Classifier,
    column: &'static str,
    cells: &'static [(&'static str, &'static str)],
}

const KINDS: &[Kind] = &[
    Kind {
        key: "gait",
        classifier: Classifier::Gait,
        column: "gait",
        cells: &[
            ("translation", "translation"),
            ("oscillation", "oscillation"),
            ("stationary", "stationary"),
            ("unclassified", "unclassified"),
        ],
    },
    Kind {
        key: "transport",
        classifier: Classifier::Transport,
        column: "transport",
        cells: &[
            ("push", "push"),
            ("pull", "pull"),
            ("pass", "pass"),
            ("wrap", "wrap"),
            ("enclosure", "enclosure"),
            ("none", "none"),
        ],
    },
    Kind {
        key: "gap",
        classifier: Classifier::GapPassage,
        column: "gap_outcome",
        cells: &[
            ("passed", "passed"),
            ("blocked", "blocked"),
            ("slid away", "slid away"),
        ],
    },
    Kind {
        key: "broken-walls",
        classifier: Classifier::BrokenWalls,
        column: "barrier_outcome",
        // The eye's classes are passed / trapped; the table splits "not passed" by gait.
        cells: &[
            ("passed", "passed"),
            ("trapped", "trapped"),
            ("moving", "trapped"),
            ("unclassified", "trapped"),
        ],
    },
    Kind {
        key: "two-linkbots",
        classifier: Classifier::TwoLinkbots,
        column: "two_chain_outcome",
        cells: &[
            ("both", "both through"),
            ("chain 0 only", "only N = 15 through"),
            ("chain 1 only", "only N = 7 through"),
            ("neither", "neither through"),
        ],
    },
];

/// The error-model key of a classifier the claims read.
pub fn key_of(c: Classifier) -> Option<&'static str> {
    KINDS.iter().find(|k| k.classifier == c).map(|k| k.key)
}

/// The classifier key of a runs.csv class column and the eye classes whose cells satisfy
/// `cond` (every class of the column without one), in the order of the column's cells.
pub fn classes_of(column: &str, cond: Option<&Condition>) -> Option<(&'static str, Vec<String>)> {
    let kind = KINDS.iter().find(|k| k.column == column)?;
    let mut out: Vec<String> = Vec::new();
    for (cell, eye) in kind.cells {
        if cond.is_none_or(|c| c.holds(Cell::Text(cell))) && !out.iter().any(|x| x == eye) {
            out.push(eye.to_string());
        }
    }
    Some((kind.key, out))
}

/// The misclassification counts of every classifier the claims read, from randomly drawn
/// labelled runs: classifier key -> (eye class, classifier class) -> runs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ErrorModel {
    /// The file it was read from (for the report).
    pub source: String,
    counts: BTreeMap<String, BTreeMap<(String, String), usize>>,
}

impl ErrorModel {
    /// From the confusion matrices of `linkbots_analysis::labels::agreement` over randomly drawn
    /// labels.
    pub fn from_confusions(by: &BTreeMap<Classifier, Confusion>, source: &str) -> ErrorModel {
        let mut counts = BTreeMap::new();
        for k in KINDS {
            if let Some(c) = by.get(&k.classifier) {
                counts.insert(k.key.to_string(), c.counts.clone());
            }
        }
        ErrorModel {
            source: source.to_string(),
            counts,
        }
    }

    /// The file `linkbots labels --error-model` writes: `classifier,eye,machine,runs`.
    pub fn csv(&self) -> String {
        let mut s = String::from("classifier,eye,machine,runs\n");
        for (k, m) in &self.counts {
            for ((e, c), n) in m {
                s.push_str(&format!("{k},{e},{c},{n}\n"));
            }
        }
        s
    }

    /// Reads the file [`ErrorModel::csv`] writes; an unknown classifier or a bad count is an
    /// error naming the line.
    pub fn read(path: &Path) -> Result<ErrorModel, Error> {
        let header = "classifier,eye,machine,runs";
        let mut counts: BTreeMap<String, BTreeMap<(String, String), usize>> = BTreeMap::new();
        for (line, f) in csv_lines(path, header)? {
            if !KINDS.iter().any(|k| k.key == f[0]) {
                return Err(model_error(
                    path,
                    line,
                    format!(
                        "classifier \"{}\": allowed {}",
                        f[0],
                        KINDS.iter().map(|k| k.key).collect::<Vec<_>>().join(", ")
                    ),
                ));
            }
            let n = count(path, line, header, &f, 3)?;
            *counts
                .entry(f[0].clone())
                .or_default()
                .entry((f[1].clone(), f[2].clone()))
                .or_default() += n;
        }
        Ok(ErrorModel {
            source: path.display().to_string(),
            counts,
        })
    }

    /// The correction of an event, if it is one condition on a classifier's class column that
    /// selects whole eye classes and that classifier has labelled runs.
    pub fn target(&self, event: &[Condition]) -> Option<Target<'_>> {
        let [c] = event else { return None };
        let kind = KINDS.iter().find(|k| k.column == c.column)?;
        let counts = self.counts.get(kind.key)?;
        // Every class the table can hold is an eye class too: one no labelled run has (say
        // `none`, never touched) is taken as always classified right, so its runs stay its own.
        let mut eye: Vec<String> = counts.keys().map(|(e, _)| e.clone()).collect();
        eye.extend(kind.cells.iter().map(|(_, e)| e.to_string()));
        eye.sort();
        eye.dedup();
        // Every eye class's cell values must all satisfy the condition or all fail it.
        let mut hit = Vec::new();
        for class in &eye {
            let cells: Vec<&str> = kind
                .cells
                .iter()
                .filter(|(_, e)| e == class)
                .map(|(v, _)| *v)
                .collect();
            let yes = cells.iter().filter(|v| c.holds(Cell::Text(v))).count();
            if yes != 0 && yes != cells.len() {
                return None;
            }
            hit.push(yes > 0 && !cells.is_empty());
        }
        if !hit.iter().any(|&h| h) {
            return None;
        }
        let mut machine: Vec<String> = counts.keys().map(|(_, m)| m.clone()).collect();
        machine.extend(kind.cells.iter().map(|(_, e)| e.to_string()));
        machine.sort();
        machine.dedup();
        let pairs: Vec<(usize, usize, usize)> = counts
            .iter()
            .map(|((e, m), &n)| {
                (
                    eye.iter().position(|x| x == e).unwrap_or(0),
                    machine.iter().position(|x| x == m).unwrap_or(0),
                    n,
                )
            })
            .collect();
        Some(Target {
            kind,
            eye,
            machine,
            hit,
            pairs,
        })
    }
}

/// An error in a labels-derived CSV (the error model, the classes' reliability) at a line.
pub(crate) fn model_error(path: &Path, line: usize, problem: String) -> Error {
    Error::Model {
        path: path.to_path_buf(),
        line,
        problem,
    }
}

/// The data lines of a labels-derived CSV that must start with exactly `header`, as (line
/// number, fields), each with as many fields as the header; blank lines are skipped.
pub(crate) fn csv_lines(path: &Path, header: &str) -> Result<Vec<(usize, Vec<String>)>, Error> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| model_error(path, 0, format!("cannot read: {e}")))?;
    let mut lines = text.lines().enumerate();
    if lines.next().map(|(_, l)| l) != Some(header) {
        return Err(model_error(path, 1, format!("header must be `{header}`")));
    }
    let want = header.split(',').count();
    let mut out = Vec::new();
    for (i, l) in lines {
        if l.trim().is_empty() {
            continue;
        }
        let f: Vec<String> = l.split(',').map(str::to_string).collect();
        if f.len() != want {
            return Err(model_error(
                path,
                i + 1,
                format!("{} fields, need {want}", f.len()),
            ));
        }
        out.push((i + 1, f));
    }
    Ok(out)
}

/// Field `j` of a line of [`csv_lines`] as a count; the error names the header's column.
pub(crate) fn count(
    path: &Path,
    line: usize,
    header: &str,
    f: &[String],
    j: usize,
) -> Result<usize, Error> {
    f[j].parse().map_err(|_| {
        model_error(
            path,
            line,
            format!(
                "{} \"{}\": need a count >= 0",
                header.split(',').nth(j).unwrap_or(""),
                f[j]
            ),
        )
    })
}

/// One event's correction: the eye classes it selects and the labelled (eye, classifier)
/// pairs that estimate M.
pub struct Target<'a> {
    kind: &'a Kind,
    eye: Vec<String>,
    machine: Vec<String>,
    hit: Vec<bool>,
    pairs: Vec<(usize, usize, usize)>,
}

/// Classifier counts of one group of runs, per class of [`Target`]'s machine list.
#[derive(Debug, Clone, PartialEq)]
pub struct Counts(pub Vec<usize>);

impl Target<'_> {
    /// The runs.csv column whose cells are classified.
    pub fn column(&self) -> &str {
        self.kind.column
    }

    /// Name of the classifier (for the report).
    pub fn classifier(&self) -> &'static str {
        self.kind.key
    }

    /// Labelled runs behind M.
    pub fn labelled(&self) -> usize {
        self.pairs.iter().map(|p| p.2).sum()
    }

    /// Counts per classifier class of the given cells (cells of no class are left out).
    pub fn counts<'c>(&self, cells: impl Iterator<Item = &'c str>) -> Counts {
        let mut q = vec![0; self.machine.len()];
        for cell in cells {
            if let Some((_, e)) = self.kind.cells.iter().find(|(v, _)| *v == cell)
                && let Some(i) = self.machine.iter().position(|m| m == e)
            {
                q[i] += 1;
            }
        }
        Counts(q)
    }

    /// M from labelled pair counts: column e is P(classifier class | eye class e); an eye class
    /// with no runs is taken as always classified right.
    fn matrix(&self, pair_counts: &[usize]) -> Vec<Vec<f64>> {
        let (ne, nm) = (self.eye.len(), self.machine.len());
        let mut m = vec![vec![0.0; ne]; nm];
        let mut tot = vec![0.0; ne];
        for (&(e, c, _), &n) in self.pairs.iter().zip(pair_counts) {
            m[c][e] += n as f64;
            tot[e] += n as f64;
        }
        for e in 0..ne {
            if tot[e] > 0.0 {
                for row in m.iter_mut() {
                    row[e] /= tot[e];
                }
            } else if let Some(c) = self.machine.iter().position(|x| *x == self.eye[e]) {
                m[c][e] = 1.0;
            }
        }
        m
    }

    /// The corrected share of the event's eye classes given M and classifier shares q.
    fn share(&self, m: &[Vec<f64>], q: &[f64]) -> f64 {
        let p = simplex_least_squares(m, q);
        p.iter()
            .zip(&self.hit)
            .filter(|(_, h)| **h)
            .map(|(x, _)| x)
            .sum()
    }

    /// Point estimate and `REPLICATES` bootstrap replicates of the corrected probability for
    /// each group (groups share each replicate's M, so differences between groups carry the
    /// labels' uncertainty once). `seed` makes the replicates reproducible.
    pub fn bootstrap(&self, groups: &[Counts], seed: u64) -> (Vec<f64>, Vec<Vec<f64>>) {
        let observed: Vec<usize> = self.pairs.iter().map(|p| p.2).collect();
        let m0 = self.matrix(&observed);
        let shares = |c: &Counts| -> Vec<f64> {
            let n: usize = c.0.iter().sum();
            c.0.iter()
                .map(|&k| if n == 0 { 0.0 } else { k as f64 / n as f64 })
                .collect()
        };
        let est: Vec<f64> = groups
            .iter()
            .map(|g| {
                if g.0.iter().sum::<usize>() == 0 {
                    f64::NAN
                } else {
                    self.share(&m0, &shares(g))
                }
            })
            .collect();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let total: usize = observed.iter().sum();
        let mut reps = vec![Vec::with_capacity(REPLICATES); groups.len()];
        for _ in 0..REPLICATES {
            let pc = multinomial(&mut rng, total, &observed);
            let m = self.matrix(&pc);
            for (g, out) in groups.iter().zip(reps.iter_mut()) {
                let n: usize = g.0.iter().sum();
                if n == 0 {
                    out.push(f64::NAN);
                    continue;
                }
                // Runs are redrawn from Jeffreys-smoothed shares, (k + 1/2) / (n + K/2): a
                // class seen in every run (or in none) still varies, as the raw tests'
                // Agresti-Caffo SE does, so 8 of 8 runs is not read as certainty.
                let smoothed: Vec<usize> = g.0.iter().map(|&k| 2 * k + 1).collect();
                let q = multinomial(&mut rng, n, &smoothed);
                let qs: Vec<f64> = q.iter().map(|&k| k as f64 / n as f64).collect();
                out.push(self.share(&m, &qs));
            }
        }
        (est, reps)
    }
}

/// `n` draws over categories weighted by `weights` (counts): the category counts.
fn multinomial(rng: &mut Xoshiro256PlusPlus, n: usize, weights: &[usize]) -> Vec<usize> {
    let total: usize = weights.iter().sum();
    let mut out = vec![0; weights.len()];
    if total == 0 {
        return out;
    }
    let cum: Vec<usize> = weights
        .iter()
        .scan(0, |s, &w| {
            *s += w;
            Some(*s)
        })
        .collect();
    for _ in 0..n {
        // Uniform over [0, total) from the top 53 bits (bias below 2^-53 per draw).
        let u = ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * total as f64) as usize;
        let i = cum.partition_point(|&c| c <= u).min(weights.len() - 1);
        out[i] += 1;
    }
    out
}

/// The p in the probability simplex minimising |M p - q|^2 (M: rows = classifier classes,
/// columns = eye classes), by projected gradient descent from the uniform p.
pub fn simplex_least_squares(m: &[Vec<f64>], q: &[f64]) -> Vec<f64> {
    let ne = m.first().map_or(0, Vec::len);
    if ne == 0 {
        return Vec::new();
    }
    // Step 1 / L with L = 2 |M|_F^2 >= the gradient's Lipschitz constant.
    let l = 2.0 * m.iter().flatten().map(|x| x * x).sum::<f64>();
    let step = if l > 0.0 { 1.0 / l } else { 1.0 };
    let mut p = vec![1.0 / ne as f64; ne];
    for _ in 0..2000 {
        let r: Vec<f64> = m
            .iter()
            .zip(q)
            .map(|(row, qi)| row.iter().zip(&p).map(|(a, b)| a * b).sum::<f64>() - qi)
            .collect();
        let g: Vec<f64> = (0..ne)
            .map(|e| 2.0 * m.iter().zip(&r).map(|(row, ri)| row[e] * ri).sum::<f64>())
            .collect();
        let next: Vec<f64> = p.iter().zip(&g).map(|(a, b)| a - step * b).collect();
        let next = project_simplex(&next);
        let moved = next
            .iter()
            .zip(&p)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        p = next;
        if moved < 1e-12 {
            break;
        }
    }
    p
}

/// Euclidean projection onto {p >= 0, sum p = 1} (sort-based, Held et al.).
fn project_simplex(v: &[f64]) -> Vec<f64> {
    let mut u = v.to_vec();
    u.sort_by(|a, b| b.total_cmp(a));
    let mut s = 0.0;
    let mut theta = 0.0;
    for (i, x) in u.iter().enumerate() {
        s += x;
        let t = (s - 1.0) / (i + 1) as f64;
        if x - t > 0.0 {
            theta = t;
        }
    }
    v.iter().map(|x| (x - theta).max(0.0)).collect()
}

/// The standard deviation of the finite replicates (NaN with fewer than two).
pub fn std_error(reps: &[f64]) -> f64 {
    let v: Vec<f64> = reps.iter().copied().filter(|x| x.is_finite()).collect();
    if v.len() < 2 {
        return f64::NAN;
    }
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
}

/// The two one-sided p-values of "estimate above (`above`) or below `threshold`", the estimate
/// normal with standard error `se`: (support, contradiction). A zero `se` decides by the side
/// the estimate is on; a NaN one (no data) says nothing.
pub fn tail_p(estimate: f64, se: f64, threshold: f64, above: bool) -> (f64, f64) {
    if !estimate.is_finite() || se.is_nan() {
        return (1.0, 1.0);
    }
    let z = if se > 0.0 {
        (estimate - threshold) / se
    } else if estimate > threshold {
        f64::INFINITY
    } else if estimate < threshold {
        f64::NEG_INFINITY
    } else {
        0.0
    };
    // P(Z > z): small when the estimate is far above the threshold; P(Z < z) the other way.
    let (above_p, below_p) = (
        linkbots_stats::upper_tail(z),
        linkbots_stats::upper_tail(-z),
    );
    if above {
        (above_p, below_p)
    } else {
        (below_p, above_p)
    }
}

/// The corrected probability of `n` runs as an effective binomial count (k, n_eff): n_eff is
/// the number of runs whose binomial variance equals the corrected estimate's (Kish's effective
/// sample size, from Jeffreys-smoothed shares so that 0 or n of n still has a variance), at
/// most `n`, and k = estimate x n_eff. A probability claim tests it exactly as the uncorrected
/// test does its own count, so with a perfect, perfectly known classifier the two agree, and
/// the labels' uncertainty enters as fewer effective runs.
pub fn effective(estimate: f64, se: f64, n: usize) -> (u64, u64) {
    if !estimate.is_finite() || n == 0 {
        return (0, 0);
    }
    let nf = n as f64;
    let q = (estimate * nf + 0.5) / (nf + 1.0);
    let n_eff = if se > 0.0 {
        (q * (1.0 - q) / (se * se)).min(nf)
    } else {
        nf
    };
    let n_eff = n_eff.round().max(1.0);
    ((estimate * n_eff).round() as u64, n_eff as u64)
}

/// The two-sided 1 - alpha interval estimate +- z se, inside [lo, hi].
pub fn interval(estimate: f64, se: f64, alpha: f64, lo: f64, hi: f64) -> (f64, f64) {
    let z = linkbots_stats::normal_quantile(1.0 - alpha / 2.0);
    ((estimate - z * se).max(lo), (estimate + z * se).min(hi))
}

/// A reproducible bootstrap seed from a claim id and a group tag.
pub fn seed(id: &str, tag: u64) -> u64 {
    // FNV-1a over the id, then the tag mixed in.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in id.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h ^ tag.wrapping_mul(0x9e37_79b9_7f4a_7c15)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn model(rows: &[(&str, &str, &str, usize)]) -> ErrorModel {
        let mut counts: BTreeMap<String, BTreeMap<(String, String), usize>> = BTreeMap::new();
        for (k, e, m, n) in rows {
            counts
                .entry(k.to_string())
                .or_default()
                .insert((e.to_string(), m.to_string()), *n);
        }
        ErrorModel {
            source: "test".into(),
            counts,
        }
    }

    fn cond(s: &str) -> Vec<Condition> {
        vec![Condition::parse(s).unwrap()]
    }

    /// A classifier that calls 20 % of true stationary runs oscillation, and never errs
    /// otherwise: a point whose runs read 60 % oscillation, 40 % stationary holds exactly 50 %
    /// of each by eye (0.5 + 0.2 x 0.5 = 0.6). The corrected share recovers 0.5, and the
    /// replicates straddle it.
    #[test]
    fn a_known_error_rate_is_undone() {
        let m = model(&[
            ("gait", "stationary", "stationary", 80),
            ("gait", "stationary", "oscillation", 20),
            ("gait", "oscillation", "oscillation", 100),
            ("gait", "translation", "translation", 100),
        ]);
        let t = m.target(&cond("gait == oscillation")).unwrap();
        let cells =
            std::iter::repeat_n("oscillation", 600).chain(std::iter::repeat_n("stationary", 400));
        let q = t.counts(cells);
        let (est, reps) = t.bootstrap(&[q], 7);
        assert!((est[0] - 0.5).abs() < 1e-6, "{est:?}");
        let se = std_error(&reps[0]);
        // The labels' share of the error (20 of 100) dominates: about 0.04 / 0.8 x 0.5.
        assert!(se > 0.02 && se < 0.06, "{se}");
        let (lo, hi) = interval(est[0], se, 0.05, 0.0, 1.0);
        assert!(lo < 0.5 && hi > 0.5, "{lo} {hi}");
        // Raw 0.6 > 0.4 would pass "above 0.4" far beyond doubt; corrected, less so.
        let (ps, pc) = tail_p(est[0], se, 0.55, true);
        assert!(ps > 0.5 && pc < 0.2, "{ps} {pc}");
        let (ps, pc) = tail_p(est[0], se, 0.55, false);
        assert!(ps < 0.2 && pc > 0.5, "{ps} {pc}");
        // The same seed gives the same replicates.
        let q = t.counts(
            std::iter::repeat_n("oscillation", 600).chain(std::iter::repeat_n("stationary", 400)),
        );
        assert_eq!(t.bootstrap(&[q], 7).1, reps);
    }

    /// Runs of a class no labelled run has (transport `none`: never touched) keep their share
    /// instead of being spread over the labelled classes.
    #[test]
    fn an_unlabelled_class_keeps_its_runs() {
        let m = model(&[
            ("transport", "push", "push", 30),
            ("transport", "pass", "pass", 30),
        ]);
        let t = m.target(&cond("transport == none")).unwrap();
        let q = t.counts(["none", "push", "pass", "pass"].into_iter());
        let (est, _) = t.bootstrap(&[q], 3);
        assert!((est[0] - 0.25).abs() < 1e-9, "{est:?}");
    }

    /// Every one of 8 runs in the class, by a perfect classifier: the raw binomial test cannot
    /// call P > 0.9 at n = 8 (P(8 of 8 | 0.9) = 0.43), and neither may the corrected one.
    #[test]
    fn eight_of_eight_is_not_certainty() {
        let m = model(&[
            ("gait", "stationary", "stationary", 50),
            ("gait", "translation", "translation", 50),
        ]);
        let t = m.target(&cond("gait == stationary")).unwrap();
        let q = t.counts(std::iter::repeat_n("stationary", 8));
        let (est, reps) = t.bootstrap(&[q], 5);
        assert!((est[0] - 1.0).abs() < 1e-9);
        let se = std_error(&reps[0]);
        assert!(se > 0.03, "{se}");
        let (ps, _) = tail_p(est[0], se, 0.9, true);
        assert!(ps > 0.01, "{ps}");
    }

    /// With a perfect classifier known from many labels the effective count is the count.
    #[test]
    fn the_effective_count_of_a_perfect_classifier_is_the_count() {
        let m = model(&[
            ("gait", "stationary", "stationary", 5000),
            ("gait", "translation", "translation", 5000),
        ]);
        let t = m.target(&cond("gait == stationary")).unwrap();
        let cells =
            std::iter::repeat_n("stationary", 300).chain(std::iter::repeat_n("translation", 700));
        let q = t.counts(cells);
        let (est, reps) = t.bootstrap(&[q], 9);
        let (k, n) = effective(est[0], std_error(&reps[0]), 1000);
        assert!((900..=1000).contains(&n), "{n}");
        assert!((k as f64 / n as f64 - 0.3).abs() < 0.01, "{k}/{n}");
        // Eight of eight: a handful of effective runs, not certainty.
        let (k, n) = effective(1.0, 0.08, 8);
        assert!(n <= 8 && k == n, "{k}/{n}");
    }

    #[test]
    fn a_perfect_classifier_changes_nothing() {
        let m = model(&[
            ("transport", "push", "push", 30),
            ("transport", "pass", "pass", 30),
            ("transport", "wrap", "wrap", 30),
        ]);
        let t = m.target(&cond("transport in [push, wrap]")).unwrap();
        let q = t.counts(["push", "pass", "pass", "wrap"].into_iter());
        let (est, reps) = t.bootstrap(&[q], 1);
        assert!((est[0] - 0.5).abs() < 1e-9);
        assert!(reps[0].iter().all(|x| x.is_finite()));
    }

    #[test]
    fn events_that_split_an_eye_class_are_not_corrected() {
        let m = model(&[
            ("broken-walls", "passed", "passed", 10),
            ("broken-walls", "trapped", "trapped", 10),
        ]);
        assert!(m.target(&cond("barrier_outcome == passed")).is_some());
        // "trapped" by eye is trapped or moving in the table: `== moving` splits it.
        assert!(m.target(&cond("barrier_outcome == moving")).is_none());
        assert!(m.target(&cond("leave_time_s >= 0")).is_none());
        let two = vec![
            Condition::parse("gait == stationary").unwrap(),
            Condition::parse("status == 0").unwrap(),
        ];
        assert!(m.target(&two).is_none());
    }

    #[test]
    fn the_file_round_trips_and_bad_lines_are_named() {
        let m = model(&[
            ("gait", "stationary", "oscillation", 3),
            ("two-linkbots", "both through", "both through", 5),
        ]);
        let dir = std::env::temp_dir().join(format!("lb-model-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("m.csv");
        std::fs::write(&f, m.csv()).unwrap();
        let back = ErrorModel::read(&f).unwrap();
        assert_eq!(back.counts, m.counts);
        std::fs::write(&f, "classifier,eye,machine,runs\ngaits,a,b,1\n").unwrap();
        let e = ErrorModel::read(&f).unwrap_err().to_string();
        assert!(
            e.contains(":2:") && e.contains("gaits") && e.contains("allowed"),
            "{e}"
        );
        std::fs::write(&f, "classifier,eye,machine,runs\ngait,a,b,-1\n").unwrap();
        let e = ErrorModel::read(&f).unwrap_err().to_string();
        assert!(e.contains(":2:") && e.contains("-1"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn least_squares_on_the_simplex() {
        // Identity M: p = q when q is a distribution; a q off the simplex is projected.
        let id = vec![vec![1.0, 0.0], vec![0.0, 1.0]];
        let p = simplex_least_squares(&id, &[0.3, 0.7]);
        assert!((p[0] - 0.3).abs() < 1e-9 && (p[1] - 0.7).abs() < 1e-9);
        let p = simplex_least_squares(&id, &[1.2, -0.2]);
        assert!((p[0] - 1.0).abs() < 1e-9 && p[1].abs() < 1e-9, "{p:?}");
    }
}
