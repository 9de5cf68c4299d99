//! linkbots-claims: does the model do what the paper says?
//!
//! `pipelines/claims.toml` holds every claim of the paper's Results and captions as a
//! pre-registered statement over the analysis tables ([`spec`]). Each is tested
//! ([`evaluate`]): a probability against a threshold (exact binomial tails, Clopper-Pearson
//! interval), an ordering of two conditions (z test), a monotone trend along a swept parameter
//! (Jonckheere-Terpstra; a weighted slope for point-level amplitudes), an equivalence within a
//! margin (two one-sided tests), or an MSD statistic inside a range. Every test gives two
//! one-sided p-values, one against the claim and one for it; Holm's correction over the whole
//! family turns them into verdicts ([`Verdict`]) with a family-wise error rate of at most alpha
//! for "reproduced" and, separately, for "contradicted". [`report`] writes the table.
//!
//! The rules, their error rates and the log of changes to claims are in docs/claims.md.

pub mod condition;
pub mod error;
pub mod evaluate;
pub mod report;
pub mod spec;
pub mod tables;

#[cfg(test)]
mod tests;

pub use error::Error;
pub use evaluate::Outcome;
pub use spec::{Claim, Spec, Statement, load, parse};

use std::path::Path;

/// What the data say about a claim, at the family's error rate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The claim holds: its Holm-adjusted support p-value is at most alpha.
    Reproduced,
    /// The claim fails: its Holm-adjusted contradiction p-value is at most alpha.
    Contradicted,
    /// Neither, at this ensemble size.
    NotResolved,
}

impl Verdict {
    /// The word in the report.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::Contradicted => "contradicted",
            Verdict::NotResolved => "not resolved",
        }
    }
}

/// One evaluated claim.
#[derive(Debug, Clone)]
pub struct Evaluated {
    /// The claim.
    pub claim: Claim,
    /// Its test.
    pub outcome: Outcome,
    /// Holm-adjusted support p-value.
    pub p_support_holm: f64,
    /// Holm-adjusted contradiction p-value.
    pub p_contra_holm: f64,
    /// The verdict.
    pub verdict: Verdict,
}

/// Every evaluated claim of a spec over one tables directory.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// Family-wise error rate.
    pub alpha: f64,
    /// The claims in file order.
    pub claims: Vec<Evaluated>,
}

impl Evaluation {
    /// (reproduced, contradicted, not resolved).
    pub fn counts(&self) -> (usize, usize, usize) {
        let c = |v: Verdict| self.claims.iter().filter(|e| e.verdict == v).count();
        (
            c(Verdict::Reproduced),
            c(Verdict::Contradicted),
            c(Verdict::NotResolved),
        )
    }
}

/// Evaluates the claims of `spec` (only those in `only` when it is not empty; the Holm family
/// is then that subset) over the tables under `tables`.
pub fn evaluate(spec: &Spec, tables: &Path, only: &[String]) -> Result<Evaluation, Error> {
    for id in only {
        if !spec.claims.iter().any(|c| &c.id == id) {
            return Err(Error::UnknownClaim {
                id: id.clone(),
                known: spec.claims.iter().map(|c| c.id.clone()).collect(),
            });
        }
    }
    let mut store = tables::Store::new(tables);
    let mut done = Vec::new();
    for c in &spec.claims {
        if only.is_empty() || only.contains(&c.id) {
            let o = evaluate::evaluate(&c.statement, &mut store, spec.alpha, &c.id)?;
            done.push((c.clone(), o));
        }
    }
    Ok(verdicts(done, spec.alpha))
}

/// Holm over the family, separately for support and contradiction, then the verdicts.
pub fn verdicts(done: Vec<(Claim, Outcome)>, alpha: f64) -> Evaluation {
    let ps: Vec<f64> = done.iter().map(|(_, o)| o.p_support).collect();
    let pc: Vec<f64> = done.iter().map(|(_, o)| o.p_contra).collect();
    let (hs, hc) = (linkbots_stats::holm(&ps), linkbots_stats::holm(&pc));
    let claims = done
        .into_iter()
        .enumerate()
        .map(|(i, (claim, outcome))| {
            let verdict = if hs[i] <= alpha {
                Verdict::Reproduced
            } else if hc[i] <= alpha {
                Verdict::Contradicted
            } else {
                Verdict::NotResolved
            };
            Evaluated {
                claim,
                outcome,
                p_support_holm: hs[i],
                p_contra_holm: hc[i],
                verdict,
            }
        })
        .collect();
    Evaluation { alpha, claims }
}
