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
pub mod correction;
pub mod error;
pub mod evaluate;
pub mod reliability;
pub mod report;
pub mod runs;
pub mod spec;
pub mod tables;

#[cfg(test)]
mod tests;

pub use error::Error;
pub use evaluate::Outcome;
pub use spec::{Claim, Family, Spec, Statement, load, parse};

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
    /// Its test on the classifiers' labels as they are.
    pub outcome: Outcome,
    /// Its test on probabilities corrected for classifier error ([`correction`]), where the
    /// claim is about a classifier's classes and an error model was given. The verdict is
    /// drawn from this test where there is one.
    pub corrected: Option<Outcome>,
    /// The verdict the uncorrected test would give (Holm over the uncorrected family).
    pub raw_verdict: Verdict,
    /// Holm-adjusted support p-value (of the corrected test where there is one).
    pub p_support_holm: f64,
    /// Holm-adjusted contradiction p-value.
    pub p_contra_holm: f64,
    /// The verdict.
    pub verdict: Verdict,
    /// The classes it reads that miss the recall or precision floor on the held-out labelled
    /// round ([`reliability`]); empty when none does or no reliability file was given.
    pub weak: Vec<reliability::Weak>,
    /// Runs of the points it reads that failed (a non-finite state, a broken link, no initial
    /// condition: `status != 0` in runs.csv; they are in no class, and the default `among`
    /// leaves them out of every sample). The report shows the count wherever it is not zero, so
    /// a claim never rests silently on fewer runs than its points ran.
    pub failed: usize,
}

/// Every evaluated claim of a spec over one tables directory.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// Family-wise error rate.
    pub alpha: f64,
    /// The claims in file order.
    pub claims: Vec<Evaluated>,
    /// The error model's file, when probabilities were corrected.
    pub model: Option<String>,
    /// The reliability file, when claims were marked ([`Evaluation::mark`]).
    pub reliability: Option<String>,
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

    /// (reproduced, contradicted, not resolved) of one family.
    pub fn family_counts(&self, f: Family) -> (usize, usize, usize) {
        let c = |v: Verdict| {
            self.claims
                .iter()
                .filter(|e| e.claim.family == f && e.verdict == v)
                .count()
        };
        (
            c(Verdict::Reproduced),
            c(Verdict::Contradicted),
            c(Verdict::NotResolved),
        )
    }

    /// The same counts for the uncorrected verdicts.
    pub fn raw_counts(&self) -> (usize, usize, usize) {
        let c = |v: Verdict| self.claims.iter().filter(|e| e.raw_verdict == v).count();
        (
            c(Verdict::Reproduced),
            c(Verdict::Contradicted),
            c(Verdict::NotResolved),
        )
    }

    /// Marks every claim that reads a class below the floor of `r`.
    pub fn mark(&mut self, r: &reliability::Reliability) {
        for e in &mut self.claims {
            e.weak = r.weak(&e.claim.statement);
        }
        self.reliability = Some(r.source.clone());
    }

    /// (reproduced, contradicted, not resolved) of the claims that read no class below the
    /// floor, and of those that do.
    pub fn reliable_counts(&self) -> [(usize, usize, usize); 2] {
        let c = |weak: bool, v: Verdict| {
            self.claims
                .iter()
                .filter(|e| e.weak.is_empty() != weak && e.verdict == v)
                .count()
        };
        [false, true].map(|w| {
            (
                c(w, Verdict::Reproduced),
                c(w, Verdict::Contradicted),
                c(w, Verdict::NotResolved),
            )
        })
    }

    /// Claims whose verdict the correction changed.
    pub fn changed(&self) -> Vec<&Evaluated> {
        self.claims
            .iter()
            .filter(|e| e.verdict != e.raw_verdict)
            .collect()
    }
}

/// Evaluates the claims of `spec` (only those in `only` when it is not empty; the Holm family
/// is then that subset) over the tables under `tables`; with an error model, claims about a
/// classifier's classes are also tested on corrected probabilities, and those tests decide.
pub fn evaluate(
    spec: &Spec,
    tables: &Path,
    only: &[String],
    model: Option<&correction::ErrorModel>,
) -> Result<Evaluation, Error> {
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
    let mut failed = Vec::new();
    for c in &spec.claims {
        if only.is_empty() || only.contains(&c.id) {
            let o = evaluate::evaluate(&c.statement, &mut store, spec.alpha, &c.id)?;
            let k = match model {
                Some(m) => evaluate::corrected(&c.statement, &mut store, spec.alpha, &c.id, m)?,
                None => None,
            };
            done.push((c.clone(), o, k));
            failed.push(store.take_failed());
        }
    }
    let mut e = verdicts(done, spec.alpha);
    for (x, f) in e.claims.iter_mut().zip(failed) {
        x.failed = f;
    }
    e.model = model.map(|m| m.source.clone());
    Ok(e)
}

fn verdict(support: f64, contra: f64, alpha: f64) -> Verdict {
    if support <= alpha {
        Verdict::Reproduced
    } else if contra <= alpha {
        Verdict::Contradicted
    } else {
        Verdict::NotResolved
    }
}

/// Holm over the family, separately for support and contradiction, then the verdicts: once
/// over the deciding tests (corrected where there is one), once over the uncorrected ones.
pub fn verdicts(done: Vec<(Claim, Outcome, Option<Outcome>)>, alpha: f64) -> Evaluation {
    let deciding = |(_, o, k): &(Claim, Outcome, Option<Outcome>)| k.as_ref().unwrap_or(o).clone();
    let ps: Vec<f64> = done.iter().map(|d| deciding(d).p_support).collect();
    let pc: Vec<f64> = done.iter().map(|d| deciding(d).p_contra).collect();
    let rs: Vec<f64> = done.iter().map(|(_, o, _)| o.p_support).collect();
    let rc: Vec<f64> = done.iter().map(|(_, o, _)| o.p_contra).collect();
    let (hs, hc) = (linkbots_stats::holm(&ps), linkbots_stats::holm(&pc));
    let (hrs, hrc) = (linkbots_stats::holm(&rs), linkbots_stats::holm(&rc));
    let claims = done
        .into_iter()
        .enumerate()
        .map(|(i, (claim, outcome, corrected))| Evaluated {
            claim,
            outcome,
            corrected,
            raw_verdict: verdict(hrs[i], hrc[i], alpha),
            p_support_holm: hs[i],
            p_contra_holm: hc[i],
            verdict: verdict(hs[i], hc[i], alpha),
            weak: Vec::new(),
            failed: 0,
        })
        .collect();
    Evaluation {
        alpha,
        claims,
        model: None,
        reliability: None,
    }
}
