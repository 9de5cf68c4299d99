//! Certification: the designs the search ranked best (and the paper's own design, when the goal
//! names it) are rerun on fresh seeds, from an engine seed no search batch used
//! ([`crate::search::certify_seed`]), and each target's probability gets a one-sided
//! Clopper-Pearson bound at level `alpha / (designs certified x targets)`: Bonferroni, so every
//! bound of the report holds together at the goal's confidence. Where the claims layer corrects
//! a class probability for classifier error (an event that is one condition on a classified
//! column, with an error model), the corrected estimate is bounded instead, as an effective
//! binomial count (`linkbots_claims::correction::effective`), and the verdict uses it.

use crate::goal::{Goal, Objective};
use crate::search::{Count, Tally, worst};
use linkbots_claims::correction::{self, ErrorModel};
use linkbots_claims::runs::Side;

/// One target's certified numbers for one design.
#[derive(Debug, Clone, PartialEq)]
pub struct Bound {
    /// Runs counted and hits.
    pub among: u64,
    /// Hits.
    pub hits: u64,
    /// The raw share.
    pub p: f64,
    /// Its one-sided bound (a lower bound for `above`, an upper one for `below`).
    pub bound: f64,
    /// The corrected share and its bound, where the claims layer corrects this event.
    pub corrected: Option<(f64, f64)>,
    /// Whether the bound (the corrected one where there is one) is on the required side.
    pub meets: bool,
    /// Whether the uncorrected bound is.
    pub meets_raw: bool,
}

/// One certified design.
#[derive(Debug, Clone, PartialEq)]
pub struct Certified {
    /// The design.
    pub design: usize,
    /// Per target.
    pub targets: Vec<Bound>,
    /// Objective estimate and its one-sided lower bound (`Mean` and `Probability` objectives).
    pub objective: (f64, f64),
    /// The objective's estimate by the classifier's labels, uncorrected: what breaks a tie of
    /// corrected estimates (a correction can push several designs to the same 1.0).
    pub objective_raw: f64,
    /// Every target met (by the corrected bound where there is one).
    pub meets: bool,
    /// Every target met by the classifier's own labels, uncorrected.
    pub meets_raw: bool,
    /// Whether this is the paper's design (certified for comparison).
    pub paper: bool,
}

/// The one-sided Clopper-Pearson bound of `k` of `n` at level `alpha` on `side`.
pub fn one_sided(k: u64, n: u64, alpha: f64, side: Side) -> f64 {
    let (lo, hi) = linkbots_stats::clopper_pearson(k, n, 2.0 * alpha);
    match side {
        Side::Above(_) => lo,
        Side::Below(_) => hi,
    }
}

/// Certifies each design of `designs` from its tally on fresh seeds; `level` is the per-bound
/// level (the goal's alpha over designs x targets).
pub fn certify(
    goal: &Goal,
    designs: &[usize],
    tallies: &[Tally],
    paper: Option<usize>,
    level: f64,
    model: Option<&ErrorModel>,
) -> Vec<Certified> {
    designs
        .iter()
        .zip(tallies)
        .map(|(&d, t)| {
            let targets: Vec<Bound> = goal
                .targets
                .iter()
                .zip(&t.targets)
                .enumerate()
                .map(|(j, (g, c))| {
                    if g.mean.is_some() {
                        return mean_bound(g.side, c, level);
                    }
                    bound(
                        g.side,
                        c,
                        level,
                        model.and_then(|m| m.target(&g.statement.event)),
                        d,
                        j,
                    )
                })
                .collect();
            let objective = match &goal.objective {
                // The corrected value where the claims layer corrects the target, as its verdict.
                Objective::Probability(j) if goal.targets[*j].mean.is_some() => {
                    let b = &targets[*j];
                    (
                        b.p,
                        mean_bound(Side::Above(0.0), &t.targets[*j], level).bound,
                    )
                }
                Objective::Probability(j) => {
                    let b = &targets[*j];
                    let lower = match goal.targets[*j].side {
                        Side::Above(_) => b.corrected.map_or(b.bound, |c| c.1),
                        Side::Below(_) => one_sided(b.hits, b.among, level, Side::Above(0.0)),
                    };
                    (b.corrected.map_or(b.p, |c| c.0), lower)
                }
                Objective::Mean { .. } => {
                    let (m, se) = t.moments.mean_se();
                    (m, m - linkbots_stats::normal_quantile(1.0 - level) * se)
                }
                Objective::Margin => {
                    let e = goal
                        .targets
                        .iter()
                        .zip(&targets)
                        .map(|(g, b)| g.side.margin(b.corrected.map_or(b.p, |c| c.0)))
                        .fold(f64::INFINITY, worst);
                    let lo = goal
                        .targets
                        .iter()
                        .zip(&targets)
                        .map(|(g, b)| g.side.margin(b.corrected.map_or(b.bound, |c| c.1)))
                        .fold(f64::INFINITY, worst);
                    (e, lo)
                }
            };
            let objective_raw = match &goal.objective {
                Objective::Probability(j) => targets[*j].p,
                Objective::Mean { .. } => objective.0,
                Objective::Margin => goal
                    .targets
                    .iter()
                    .zip(&targets)
                    .map(|(g, b)| g.side.margin(b.p))
                    .fold(f64::INFINITY, worst),
            };
            Certified {
                design: d,
                objective_raw,
                meets: targets.iter().all(|b| b.meets),
                meets_raw: targets.iter().all(|b| b.meets_raw),
                targets,
                objective,
                paper: paper == Some(d),
            }
        })
        .collect()
}

/// A mean target's one-sided normal bound (mean -/+ z se; -inf/+inf below two values): `p` is
/// the mean, `among` the runs with a value, `hits` 0.
fn mean_bound(side: Side, c: &Count, level: f64) -> Bound {
    let (m, se) = c.moments.mean_se();
    let z = linkbots_stats::normal_quantile(1.0 - level);
    let b = match (side, se.is_finite()) {
        (Side::Above(_), true) => m - z * se,
        (Side::Below(_), true) => m + z * se,
        (Side::Above(_), false) => f64::NEG_INFINITY,
        (Side::Below(_), false) => f64::INFINITY,
    };
    let meets = match side {
        Side::Above(t) => b >= t,
        Side::Below(t) => b <= t,
    };
    Bound {
        among: c.among,
        hits: 0,
        p: m,
        bound: b,
        corrected: None,
        meets,
        meets_raw: meets,
    }
}

fn bound(
    side: Side,
    c: &Count,
    level: f64,
    target: Option<correction::Target<'_>>,
    design: usize,
    j: usize,
) -> Bound {
    let p = if c.among == 0 {
        f64::NAN
    } else {
        c.hits as f64 / c.among as f64
    };
    let raw = if c.among == 0 {
        match side {
            Side::Above(_) => 0.0,
            Side::Below(_) => 1.0,
        }
    } else {
        one_sided(c.hits, c.among, level, side)
    };
    let corrected = target.and_then(|t| {
        let cells = c
            .cells
            .iter()
            .flat_map(|(v, &k)| std::iter::repeat_n(v.as_str(), k as usize));
        let counts = t.counts(cells);
        let (est, reps) = t.bootstrap(
            &[counts],
            correction::seed("design", (design * 64 + j) as u64),
        );
        let est = *est.first()?;
        let se = correction::std_error(reps.first()?);
        // No estimate, or no spread to carry the labels' uncertainty: no correction (a NaN
        // standard error would count the classifier as perfectly known).
        if !est.is_finite() || !se.is_finite() {
            return None;
        }
        let (k, n) = correction::effective(est, se, c.among as usize);
        Some((est, one_sided(k, n, level, side)))
    });
    let on_side = |b: f64| match side {
        Side::Above(t) => b >= t,
        Side::Below(t) => b <= t,
    };
    let meets = on_side(corrected.map_or(raw, |c| c.1));
    Bound {
        among: c.among,
        hits: c.hits,
        p,
        bound: raw,
        corrected,
        meets,
        meets_raw: on_side(raw),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_sided_bounds_are_the_two_sided_interval_at_twice_the_level() {
        let lo = one_sided(950, 1000, 0.025, Side::Above(0.9));
        let (l2, h2) = linkbots_stats::clopper_pearson(950, 1000, 0.05);
        assert_eq!(lo, l2);
        assert_eq!(one_sided(950, 1000, 0.025, Side::Below(0.9)), h2);
        // The exact test: the lower bound exceeds p0 exactly when P(X >= k | p0) < level.
        assert!(linkbots_stats::binomial_at_least(950, 1000, lo - 1e-6) < 0.025);
        assert!(linkbots_stats::binomial_at_least(950, 1000, lo + 1e-6) >= 0.025);
    }
}
