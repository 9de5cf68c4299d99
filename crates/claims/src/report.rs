//! The report: `reports/claims.md` (one row per claim, the paper's words beside the verdict)
//! and `reports/claims.csv` (every number, for scripts and the CI comparison).

use crate::error::Error;
use crate::{Evaluated, Evaluation};
use std::fmt::Write as _;
use std::path::Path;

/// A column of the report: a label (the model reading, e.g. `default` or `literal`) and its
/// evaluation of the same claims.
pub struct Column<'a> {
    /// The label.
    pub label: &'a str,
    /// Where its tables came from and how many seeds (one line, for the header).
    pub source: &'a str,
    /// The evaluation.
    pub evaluation: &'a Evaluation,
}

fn num(x: f64) -> String {
    if !x.is_finite() {
        return "-".into();
    }
    let a = x.abs();
    if a != 0.0 && !(1e-3..1e4).contains(&a) {
        format!("{x:.2e}")
    } else {
        format!("{x:.3}")
    }
}

fn interval(o: &crate::Outcome) -> String {
    if o.interval.0.is_finite() {
        format!(" [{}, {}]", num(o.interval.0), num(o.interval.1))
    } else {
        String::new()
    }
}

fn cell(e: &Evaluated) -> String {
    let o = &e.outcome;
    let corrected = match &e.corrected {
        Some(k) => format!("; corrected {}{}", num(k.estimate), interval(k)),
        None => String::new(),
    };
    let raw = if e.verdict != e.raw_verdict {
        format!(" (uncorrected: {})", e.raw_verdict.word())
    } else {
        String::new()
    };
    // Failed runs are in no class and no sample: shown wherever there are any.
    let failed = match e.failed {
        0 => String::new(),
        k => format!(" (**{k} failed run(s)** in its points)"),
    };
    format!(
        "{}{}, n = {}{failed}{corrected} | {} / {} | **{}**{raw}",
        num(o.estimate),
        interval(o),
        o.n,
        num(e.p_support_holm),
        num(e.p_contra_holm),
        e.verdict.word()
    )
}

fn escape(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

/// The markdown page: a summary per column, then one row per claim of the first column with
/// the other columns' verdicts beside it.
pub fn markdown(columns: &[Column], generated_by: &str) -> String {
    let mut s = String::from("# The paper's claims, tested\n\n");
    let _ = writeln!(
        s,
        "{generated_by}; do not edit by hand. The claims, their thresholds and margins are pre-registered in `pipelines/claims.toml`; the tests, their error rates and every later change to a claim are in `docs/claims.md`.\n"
    );
    for c in columns {
        let (r, x, u) = c.evaluation.counts();
        let _ = writeln!(
            s,
            "- **{}** ({}): {} claims: **{r} reproduced, {x} contradicted, {u} not resolved** (Holm, family-wise error rate {} for each verdict).",
            c.label,
            c.source,
            c.evaluation.claims.len(),
            c.evaluation.alpha
        );
        let fam: Vec<String> = crate::Family::ALL
            .iter()
            .filter_map(|&f| {
                let (r, x, u) = c.evaluation.family_counts(f);
                (r + x + u > 0).then(|| format!("{} {}: {r} / {x} / {u}", r + x + u, f.word()))
            })
            .collect();
        let _ = writeln!(
            s,
            "  - by family (reproduced / contradicted / not resolved): {}.",
            fam.join("; ")
        );
        if let Some(model) = &c.evaluation.model {
            let k = c
                .evaluation
                .claims
                .iter()
                .filter(|e| e.corrected.is_some())
                .count();
            let (r0, x0, u0) = c.evaluation.raw_counts();
            let changed = c.evaluation.changed();
            let _ = writeln!(
                s,
                "  - {k} of them are about a classifier's classes and are decided on probabilities corrected for classifier error (`{model}`; docs/claims.md, \"Corrected probabilities\"). Uncorrected: {r0} reproduced, {x0} contradicted, {u0} not resolved; correction changes {} verdict(s){}.",
                changed.len(),
                if changed.is_empty() {
                    String::new()
                } else {
                    format!(
                        ": {}",
                        changed
                            .iter()
                            .map(|e| format!(
                                "`{}` ({} -> {})",
                                e.claim.id,
                                e.raw_verdict.word(),
                                e.verdict.word()
                            ))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                }
            );
        }
        if let Some(rel) = &c.evaluation.reliability {
            let [(r1, x1, u1), (r2, x2, u2)] = c.evaluation.reliable_counts();
            let _ = writeln!(
                s,
                "  - {} claim(s) read a class whose recall or precision on the held-out labelled round is below {} or rests on fewer than {} runs (`{rel}`; docs/claims.md, \"Classes below the floor\"), marked *weak class* in the table: {r2} reproduced, {x2} contradicted, {u2} not resolved. The {} others: {r1} reproduced, {x1} contradicted, {u1} not resolved.",
                r2 + x2 + u2,
                crate::reliability::FLOOR,
                crate::reliability::MIN_RUNS,
                r1 + x1 + u1
            );
        }
    }
    s.push_str("\nEach row: the claim and the paper's words; the statistic; its estimate with a two-sided 1 - alpha interval (for equivalences the 1 - 2 alpha interval of the least favourable comparison; none for a trend's z) and the runs it uses, then, for a claim about a classifier's classes, the estimate corrected for classifier error with its bootstrap interval; the Holm-adjusted p-values against the claim (support) and for it (contradiction), of the corrected test where there is one; the verdict, and the uncorrected verdict where it differs.\n\n");
    let first = match columns.first() {
        Some(c) => c,
        None => return s,
    };
    let mut head = String::from("| claim | paper | statistic |");
    let mut rule = String::from("|---|---|---|");
    for c in columns {
        let _ = write!(
            head,
            " {0}: estimate | {0}: p support / contra | {0}: verdict |",
            c.label
        );
        rule.push_str("---|---|---|");
    }
    let _ = writeln!(s, "{head}\n{rule}");
    for e in &first.evaluation.claims {
        let c = &e.claim;
        let _ = write!(
            s,
            "| `{}` ([figure](figures/{}.png)){}{} | {}: \"{}\" | {} |",
            c.id,
            c.figure,
            if c.family == crate::Family::Registered {
                String::new()
            } else {
                format!(" ({})", c.family.word())
            },
            if e.weak.is_empty() {
                ""
            } else {
                " *weak class*"
            },
            escape(&c.panel),
            escape(&c.quote),
            escape(&e.outcome.statistic)
        );
        for col in columns {
            match col.evaluation.claims.iter().find(|x| x.claim.id == c.id) {
                Some(x) => {
                    let _ = write!(s, " {} |", cell(x));
                }
                None => s.push_str(" - | - | not evaluated |"),
            }
        }
        s.push('\n');
    }
    s.push_str("\n## Details\n\n");
    for e in &first.evaluation.claims {
        let _ = writeln!(
            s,
            "- `{}`: {} Numbers: {}.{}{}",
            e.claim.id,
            escape(&e.claim.why),
            escape(&e.outcome.detail),
            match &e.corrected {
                Some(k) => format!(" Corrected: {}.", escape(&k.detail)),
                None => String::new(),
            },
            if e.weak.is_empty() {
                String::new()
            } else {
                format!(
                    " Weak class(es) on the held-out round: {}.",
                    e.weak
                        .iter()
                        .map(|w| w.describe())
                        .collect::<Vec<_>>()
                        .join("; ")
                )
            }
        );
    }
    s
}

/// The CSV of one evaluation: every claim's numbers.
pub fn csv(e: &Evaluation) -> String {
    let mut s = String::from(
        "id,statistic,estimate,lo,hi,n,p_support,p_contra,p_support_holm,p_contra_holm,verdict,corrected_estimate,corrected_lo,corrected_hi,corrected_p_support,corrected_p_contra,uncorrected_verdict,family,weak_classes\n",
    );
    for x in &e.claims {
        let o = &x.outcome;
        let q = |t: &str| format!("\"{}\"", t.replace('"', "\"\""));
        let k = x.corrected.as_ref();
        let kf = |f: fn(&crate::Outcome) -> f64| k.map_or(String::new(), |k| f(k).to_string());
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            x.claim.id,
            q(&o.statistic),
            o.estimate,
            o.interval.0,
            o.interval.1,
            o.n,
            o.p_support,
            o.p_contra,
            x.p_support_holm,
            x.p_contra_holm,
            x.verdict.word(),
            kf(|k| k.estimate),
            kf(|k| k.interval.0),
            kf(|k| k.interval.1),
            kf(|k| k.p_support),
            kf(|k| k.p_contra),
            x.raw_verdict.word(),
            x.claim.family.word(),
            q(&x.weak
                .iter()
                .map(|w| format!("{} {}", w.classifier, w.class))
                .collect::<Vec<_>>()
                .join("; "))
        );
    }
    s
}

/// Writes `text` to `path` through a temporary file, so a failed write leaves the old report.
pub fn write(path: &Path, text: &str) -> Result<(), Error> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|source| Error::Write {
            path: dir.to_path_buf(),
            source,
        })?;
    }
    let tmp = path.with_extension("partial");
    std::fs::write(&tmp, text)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|source| Error::Write {
            path: path.to_path_buf(),
            source,
        })
}
