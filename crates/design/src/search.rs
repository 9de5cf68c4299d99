//! The search: racing adaptive ensembles over the design grid.
//!
//! 1. **Screen.** The first round runs a coarse sub-grid ([`crate::space::Space::coarse`]) at
//!    `initial_seeds` each.
//! 2. **Race.** After every round each run design gets, per target, a Wilson interval at the
//!    racing level `alpha / (designs x targets x looks)` (Bonferroni over every test the
//!    search can make, so every exclusion it makes holds family-wise at the goal's
//!    confidence). A design is *excluded* when some target's interval lies on the wrong side of
//!    its threshold, *met* when every target's lies on the right side, and *beaten* when its
//!    objective's upper bound is below the `certify_top`-th best lower bound of the met ones
//!    (it cannot be among the designs certified).
//! 3. **Refine where a decision is close.** A design neither excluded nor beaten whose decision
//!    is still open doubles its seeds, up to `max_seeds`.
//! 4. **Explore where the surrogate allows.** A design never run gets, per target, a
//!    Beta-Bernoulli estimate from its run neighbours' counts, weighted by exp(-d^2/2) in grid
//!    steps and capped at `initial_seeds` pseudo-runs (it may not know more than one screen of
//!    its own). It is run in the next round when that estimate's optimistic 95 % Wilson bound
//!    does not exclude it and its objective could beat the current certified contenders.
//! 5. Stop when nothing is open or the budget (less the certification's reserve) is spent.
//!
//! The search is a pure function of the goal and the tallies its batches return, and every
//! batch is a pure function of (design, engine seed, seed indices): a resumed search replays
//! the same decisions, at any thread count.

use crate::error::Error;
use crate::goal::{Goal, Objective, Target};
use crate::space::Space;
use linkbots_claims::runs::Side;
use std::collections::BTreeMap;

/// Counts of one target over some runs of one design.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Count {
    /// Runs in the denominator (`among` held).
    pub among: u64,
    /// Of those, runs where the event held.
    pub hits: u64,
    /// Runs in the denominator by the cell of the event's column, when the event is one
    /// condition (what the classifier correction needs).
    pub cells: BTreeMap<String, u64>,
    /// A mean target's values (its `among` counts the runs with a finite value).
    pub moments: Moments,
}

/// Running moments of the objective's column.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Moments {
    /// Runs with a finite value.
    pub n: u64,
    /// Sum of values.
    pub sum: f64,
    /// Sum of squared values.
    pub sum2: f64,
}

impl Moments {
    /// Adds one value.
    pub fn add(&mut self, x: f64) {
        self.n += 1;
        self.sum += x;
        self.sum2 += x * x;
    }

    /// Mean and its standard error (NaN without two values).
    pub fn mean_se(&self) -> (f64, f64) {
        if self.n == 0 {
            return (f64::NAN, f64::NAN);
        }
        let n = self.n as f64;
        let m = self.sum / n;
        if self.n < 2 {
            return (m, f64::NAN);
        }
        let var = ((self.sum2 - n * m * m) / (n - 1.0)).max(0.0);
        (m, (var / n).sqrt())
    }
}

/// What one design's runs of one batch gave.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Tally {
    /// Per target of the goal.
    pub targets: Vec<Count>,
    /// The objective's column ([`Objective::Mean`] only).
    pub moments: Moments,
}

impl Tally {
    /// An empty tally for `targets` targets.
    pub fn empty(targets: usize) -> Tally {
        Tally {
            targets: vec![Count::default(); targets],
            moments: Moments::default(),
        }
    }

    /// Adds another tally of the same design.
    pub fn add(&mut self, o: &Tally) {
        for (a, b) in self.targets.iter_mut().zip(&o.targets) {
            a.among += b.among;
            a.hits += b.hits;
            a.moments.n += b.moments.n;
            a.moments.sum += b.moments.sum;
            a.moments.sum2 += b.moments.sum2;
            for (k, v) in &b.cells {
                *a.cells.entry(k.clone()).or_default() += v;
            }
        }
        self.moments.n += o.moments.n;
        self.moments.sum += o.moments.sum;
        self.moments.sum2 += o.moments.sum2;
    }
}

/// A batch: seed indices `0..seeds` of engine seed `base_seed`, for each of `designs`.
#[derive(Debug, Clone, PartialEq)]
pub struct Batch {
    /// Its name (`r003-n16`, `certify`, `grid`): the directory and tally file it lives in.
    pub key: String,
    /// Engine seed (the `base_seed` of the generated sweeps).
    pub base_seed: u64,
    /// Seeds per design.
    pub seeds: u64,
    /// Designs, ascending.
    pub designs: Vec<usize>,
}

/// Runs batches: the engine ([`crate::engine::Engine`]) or a synthetic model
/// ([`crate::synthetic::Synthetic`]).
pub trait Evaluator {
    /// Bot-steps one seed of `design` costs over every scene of the goal; `None` when the
    /// scene reader rejects the design (bots that overlap at the start, say): such a design is
    /// not a link-bot of the model and is never run.
    fn cost_per_seed(&mut self, design: usize) -> Result<Option<u64>, Error>;
    /// One tally per design of the batch, in its order.
    fn run(&mut self, batch: &Batch) -> Result<Vec<Tally>, Error>;
}

/// Engine seeds: search round `r`, sub-batch `b` uses `seed * 2^32 + r * 256 + b`; the
/// certification `seed * 2^32 + 2^31`, the reference grid `seed * 2^32 + 2^31 + 2^30`: disjoint
/// ranges, so no certified run reuses a search run's random numbers.
pub fn search_seed(seed: u64, round: usize, sub: usize) -> u64 {
    (seed << 32) + ((round as u64) << 8) + sub as u64
}

/// The certification's engine seed (see [`search_seed`]).
pub fn certify_seed(seed: u64) -> u64 {
    (seed << 32) + (1 << 31)
}

/// The reference grid's engine seed (see [`search_seed`]).
pub fn grid_seed(seed: u64) -> u64 {
    (seed << 32) + (1 << 31) + (1 << 30)
}

/// Where a design stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// The scene reader rejects it.
    Invalid,
    /// Never run.
    NotRun,
    /// Some target's bound lies on the wrong side of its threshold.
    Excluded,
    /// Its objective cannot reach the certified contenders'.
    Beaten,
    /// Run, undecided.
    Open,
    /// Every target's bound lies on the right side.
    Met,
}

impl Status {
    /// The word the report and the table use.
    pub fn word(self) -> &'static str {
        match self {
            Status::Invalid => "invalid",
            Status::NotRun => "not run",
            Status::Excluded => "excluded",
            Status::Beaten => "beaten",
            Status::Open => "open",
            Status::Met => "met",
        }
    }
}

/// One design's record.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Seeds run in the search.
    pub seeds: u64,
    /// Summed tallies.
    pub tally: Tally,
    /// Where it stands.
    pub status: Status,
    /// Per target (lo, hi) at the racing level.
    pub bounds: Vec<(f64, f64)>,
    /// Objective (estimate, lo, hi) at the racing level.
    pub objective: (f64, f64, f64),
    /// Rounds it was run in.
    pub rounds: Vec<usize>,
}

/// Why the search stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// Every design is decided or at `max_seeds`, and the surrogate proposes nothing new.
    Decided,
    /// The next round did not fit in the budget.
    Budget,
}

/// One round of the search.
#[derive(Debug, Clone, PartialEq)]
pub struct Round {
    /// Its batches.
    pub batches: Vec<Batch>,
    /// Bot-steps.
    pub bot_steps: u64,
    /// Designs run for the first time.
    pub new: usize,
    /// Designs given more seeds.
    pub refined: usize,
}

/// The search's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Search {
    /// One record per design of the space.
    pub designs: Vec<Record>,
    /// Rounds in order.
    pub rounds: Vec<Round>,
    /// Bot-steps spent by the search.
    pub bot_steps: u64,
    /// Why it stopped.
    pub stop: Stop,
    /// The racing level (per test).
    pub alpha_race: f64,
    /// Designs never run that the surrogate proposed but the budget cut off (the rest of the
    /// never-run designs it ruled out).
    pub cut_by_budget: usize,
    /// Designs to certify, best first.
    pub candidates: Vec<usize>,
}

/// The Wilson score interval of k of n (fractional counts allowed) at normal quantile `z`;
/// (0, 1) without runs.
pub fn wilson(k: f64, n: f64, z: f64) -> (f64, f64) {
    if n <= 0.0 {
        return (0.0, 1.0);
    }
    let p = k / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = z / denom * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).max(0.0).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// The smaller of two margins, a NaN (a target with no runs to count) counting as the worst:
/// a design cannot meet a target nobody measured.
pub fn worst(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NEG_INFINITY
    } else {
        a.min(b)
    }
}

/// Tests the search can make per target and design: one per doubling of seeds.
fn looks(goal: &Goal) -> u64 {
    let s = &goal.settings;
    let mut n = s.initial_seeds;
    let mut l = 1;
    while n < s.max_seeds {
        n = (2 * n).min(s.max_seeds);
        l += 1;
    }
    l
}

/// The racing level: the goal's error rate split over every design, target and look.
pub fn alpha_race(goal: &Goal) -> f64 {
    let m = goal.targets.len().max(1) as f64;
    (1.0 - goal.settings.confidence) / (goal.space.len() as f64 * m * looks(goal) as f64)
}

/// A target's (estimate, lo, hi) at quantile `z`: a probability with its Wilson interval, or
/// a mean with mean +- z se (unbounded below two values). The estimate is NaN without runs.
pub fn target_interval(g: &Target, c: &Count, z: f64) -> (f64, f64, f64) {
    if g.mean.is_some() {
        return mean_interval(&c.moments, z);
    }
    let (lo, hi) = wilson(c.hits as f64, c.among as f64, z);
    let p = if c.among == 0 {
        f64::NAN
    } else {
        c.hits as f64 / c.among as f64
    };
    (p, lo, hi)
}

/// Mean +- z se; (NaN, -inf, inf) without values, unbounded with one.
fn mean_interval(m: &Moments, z: f64) -> (f64, f64, f64) {
    let (mean, se) = m.mean_se();
    if mean.is_nan() {
        (f64::NAN, f64::NEG_INFINITY, f64::INFINITY)
    } else if se.is_nan() {
        (mean, f64::NEG_INFINITY, f64::INFINITY)
    } else {
        (mean, mean - z * se, mean + z * se)
    }
}

/// The smallest margin over the targets of a tally, as (estimate, lo, hi) at quantile `z`.
pub fn margin_interval(goal: &Goal, t: &Tally, z: f64) -> (f64, f64, f64) {
    goal.targets.iter().zip(&t.targets).fold(
        (f64::INFINITY, f64::INFINITY, f64::INFINITY),
        |acc, (g, c)| {
            let (p, lo, hi) = target_interval(g, c, z);
            let (a, b) = match g.side {
                Side::Above(_) => (g.side.margin(lo), g.side.margin(hi)),
                Side::Below(_) => (g.side.margin(hi), g.side.margin(lo)),
            };
            (
                worst(acc.0, g.side.margin(p)),
                worst(acc.1, a),
                worst(acc.2, b),
            )
        },
    )
}

/// The objective of a tally, as (estimate, lo, hi) at quantile `z`.
pub fn objective_interval(goal: &Goal, t: &Tally, z: f64) -> (f64, f64, f64) {
    match &goal.objective {
        Objective::Probability(j) => target_interval(&goal.targets[*j], &t.targets[*j], z),
        Objective::Margin => margin_interval(goal, t, z),
        Objective::Mean { .. } => mean_interval(&t.moments, z),
    }
}

/// Recomputes every run design's bounds and status.
fn judge(goal: &Goal, recs: &mut [Record], z: f64) {
    for r in recs.iter_mut().filter(|r| r.seeds > 0) {
        r.bounds = goal
            .targets
            .iter()
            .zip(&r.tally.targets)
            .map(|(g, c)| {
                let (_, lo, hi) = target_interval(g, c, z);
                (lo, hi)
            })
            .collect();
        r.objective = objective_interval(goal, &r.tally, z);
        let mut excluded = false;
        let mut met = true;
        for (g, &(lo, hi)) in goal.targets.iter().zip(&r.bounds) {
            match g.side {
                Side::Above(t) => {
                    excluded |= hi < t;
                    met &= lo >= t;
                }
                Side::Below(t) => {
                    excluded |= lo > t;
                    met &= hi <= t;
                }
            }
        }
        r.status = if excluded {
            Status::Excluded
        } else if met {
            Status::Met
        } else {
            Status::Open
        };
    }
    let bar = contender_bar(goal, recs);
    for r in recs.iter_mut() {
        if matches!(r.status, Status::Open | Status::Met) && r.objective.2 < bar {
            r.status = Status::Beaten;
        }
    }
}

/// The `certify_top`-th best objective lower bound among met designs (-inf with fewer).
fn contender_bar(goal: &Goal, recs: &[Record]) -> f64 {
    let mut los: Vec<f64> = recs
        .iter()
        .filter(|r| r.status == Status::Met)
        .map(|r| r.objective.1)
        .collect();
    los.sort_by(|a, b| b.total_cmp(a));
    los.get(goal.settings.certify_top - 1)
        .copied()
        .unwrap_or(f64::NEG_INFINITY)
}

/// Whether a met design's place among the contenders is still open: its interval overlaps
/// another contender's.
fn contested(recs: &[Record], d: usize) -> bool {
    let (_, lo, hi) = recs[d].objective;
    recs.iter().enumerate().any(|(e, r)| {
        e != d
            && matches!(r.status, Status::Open | Status::Met)
            && r.objective.2 >= lo
            && r.objective.1 <= hi
    })
}

/// The surrogate's optimistic view of a design never run: per target a Wilson interval of its
/// neighbours' kernel-weighted counts (at most `initial_seeds` pseudo-runs), and the
/// objective's optimistic value. `None` when it rules the design out.
fn promising(goal: &Goal, space: &Space, recs: &[Record], u: usize, bar: f64) -> Option<f64> {
    const Z_EXPLORE: f64 = 1.96;
    let near: Vec<(usize, f64)> = recs
        .iter()
        .enumerate()
        .filter(|(_, r)| r.seeds > 0)
        .filter_map(|(d, _)| {
            let d2 = space.distance2(u, d);
            (d2 <= 4.5).then(|| (d, (-d2 / 2.0).exp()))
        })
        .collect();
    let cap = goal.settings.initial_seeds as f64;
    let mut bounds = Vec::new();
    // Run neighbours within one grid step: a mean has no Beta model, so its optimistic bounds
    // are the widest of theirs.
    let step: Vec<usize> = near
        .iter()
        .map(|&(d, _)| d)
        .filter(|&d| space.steps(u, d) <= 1)
        .collect();
    for (j, g) in goal.targets.iter().enumerate() {
        let (lo, hi) = if g.mean.is_some() {
            if step.is_empty() {
                (f64::NEG_INFINITY, f64::INFINITY)
            } else {
                step.iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &d| {
                        let (a, b) = recs[d].bounds[j];
                        (lo.min(a), hi.max(b))
                    })
            }
        } else {
            let (mut k, mut n) = (0.0, 0.0);
            for &(d, w) in &near {
                let c = &recs[d].tally.targets[j];
                k += w * c.hits as f64;
                n += w * c.among as f64;
            }
            if n > cap {
                k *= cap / n;
                n = cap;
            }
            wilson(k, n, Z_EXPLORE)
        };
        let out = match g.side {
            Side::Above(t) => hi < t,
            Side::Below(t) => lo > t,
        };
        if out {
            return None;
        }
        bounds.push((lo, hi));
    }
    let best = match &goal.objective {
        Objective::Probability(j) => bounds[*j].1,
        Objective::Margin => goal
            .targets
            .iter()
            .zip(&bounds)
            .map(|(g, &(lo, hi))| match g.side {
                Side::Above(_) => g.side.margin(hi),
                Side::Below(_) => g.side.margin(lo),
            })
            .fold(f64::INFINITY, f64::min),
        // A mean has no Beta model: the best upper bound among run neighbours within a step.
        Objective::Mean { .. } => near
            .iter()
            .filter(|(d, _)| space.steps(u, *d) <= 1)
            .map(|(d, _)| recs[*d].objective.2)
            .fold(f64::NEG_INFINITY, f64::max),
    };
    let best = if near.is_empty() { f64::INFINITY } else { best };
    (best >= bar).then_some(best)
}

/// Runs the search within `budget` bot-steps (the certification's reserve already taken off).
pub fn search(goal: &Goal, ev: &mut dyn Evaluator, budget: u64) -> Result<Search, Error> {
    let space = &goal.space;
    let s = &goal.settings;
    let nd = space.len();
    let alpha = alpha_race(goal);
    let z = linkbots_stats::normal_quantile(1.0 - alpha);
    let mut costs = Vec::with_capacity(nd);
    for d in 0..nd {
        costs.push(ev.cost_per_seed(d)?);
    }
    let mut recs: Vec<Record> = costs
        .iter()
        .map(|c| Record {
            seeds: 0,
            tally: Tally::empty(goal.targets.len()),
            status: if c.is_some() {
                Status::NotRun
            } else {
                Status::Invalid
            },
            bounds: Vec::new(),
            objective: (f64::NAN, f64::NEG_INFINITY, f64::INFINITY),
            rounds: Vec::new(),
        })
        .collect();
    // (design, extra seeds) in priority order.
    let mut plan: Vec<(usize, u64)> = space
        .coarse(s.coarse)
        .into_iter()
        .filter(|&d| costs[d].is_some())
        .map(|d| (d, s.initial_seeds))
        .collect();
    let mut rounds = Vec::new();
    let mut spent = 0u64;
    let mut cut_by_budget;
    let mut screened_all = false;
    let stop = loop {
        // Keep the prefix of the plan that fits.
        let mut cost = 0u64;
        let mut keep = Vec::new();
        for &(d, extra) in &plan {
            let c = extra * costs[d].unwrap_or(0);
            if spent + cost + c > budget {
                break;
            }
            cost += c;
            keep.push((d, extra));
        }
        // What the budget cuts off of designs never run (the rest of the plan, after `keep`).
        cut_by_budget = plan[keep.len()..]
            .iter()
            .filter(|(d, _)| recs[*d].seeds == 0)
            .count();
        if keep.is_empty() {
            break if plan.is_empty() {
                Stop::Decided
            } else {
                Stop::Budget
            };
        }
        let truncated = keep.len() < plan.len();
        let r = rounds.len();
        let mut by_seeds: BTreeMap<u64, Vec<usize>> = BTreeMap::new();
        for &(d, extra) in &keep {
            by_seeds.entry(extra).or_default().push(d);
        }
        let mut batches = Vec::new();
        let (mut new, mut refined) = (0, 0);
        for (b, (seeds, mut designs)) in by_seeds.into_iter().enumerate() {
            designs.sort_unstable();
            let batch = Batch {
                key: format!("r{r:03}-n{seeds}"),
                base_seed: search_seed(s.seed, r, b),
                seeds,
                designs,
            };
            let tallies = ev.run(&batch)?;
            for (&d, t) in batch.designs.iter().zip(&tallies) {
                if recs[d].seeds == 0 {
                    new += 1;
                } else {
                    refined += 1;
                }
                recs[d].seeds += seeds;
                recs[d].tally.add(t);
                recs[d].rounds.push(r);
            }
            batches.push(batch);
        }
        spent += cost;
        rounds.push(Round {
            batches,
            bot_steps: cost,
            new,
            refined,
        });
        judge(goal, &mut recs, z);
        if truncated {
            break Stop::Budget;
        }
        // Refinement first (closest contenders first), then exploration.
        let mut refine: Vec<(usize, f64)> = (0..nd)
            .filter(|&d| recs[d].seeds > 0 && recs[d].seeds < s.max_seeds)
            .filter(|&d| match recs[d].status {
                Status::Open => true,
                Status::Met => contested(&recs, d),
                _ => false,
            })
            .map(|d| (d, recs[d].objective.2))
            .collect();
        refine.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        let bar = contender_bar(goal, &recs);
        let mut explore: Vec<(usize, f64)> = (0..nd)
            .filter(|&u| recs[u].status == Status::NotRun)
            .filter_map(|u| promising(goal, space, &recs, u, bar).map(|b| (u, b)))
            .collect();
        explore.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        plan = refine
            .iter()
            .map(|&(d, _)| (d, recs[d].seeds.min(s.max_seeds - recs[d].seeds)))
            .chain(explore.iter().map(|&(u, _)| (u, s.initial_seeds)))
            .collect();
        // No design met and nothing left to try: screen the designs the surrogate ruled out
        // too, once, so "no design meets this" rests on every design's own runs and not only
        // on the designs the search happened to run.
        let none_left = !recs.iter().any(|r| r.status == Status::Met);
        if plan.is_empty() && none_left && !screened_all {
            screened_all = true;
            plan = (0..nd)
                .filter(|&u| recs[u].status == Status::NotRun)
                .map(|u| (u, s.initial_seeds))
                .collect();
        }
        if plan.is_empty() {
            break Stop::Decided;
        }
    };
    let candidates = candidates(goal, &recs);
    Ok(Search {
        designs: recs,
        rounds,
        bot_steps: spent,
        stop,
        alpha_race: alpha,
        cut_by_budget,
        candidates,
    })
}

/// The designs to certify: the best `certify_top` that are neither excluded nor beaten (met
/// ones first, then by objective estimate); when every run design is excluded, the ones nearest
/// to meeting the targets (largest smallest margin), so the report can bound them.
fn candidates(goal: &Goal, recs: &[Record]) -> Vec<usize> {
    let score = |d: usize| {
        let o = recs[d].objective.0;
        if o.is_nan() { f64::NEG_INFINITY } else { o }
    };
    let mut alive: Vec<usize> = (0..recs.len())
        .filter(|&d| matches!(recs[d].status, Status::Met | Status::Open))
        .collect();
    alive.sort_by(|&a, &b| {
        (recs[b].status == Status::Met)
            .cmp(&(recs[a].status == Status::Met))
            .then(score(b).total_cmp(&score(a)))
            .then(a.cmp(&b))
    });
    if alive.is_empty() {
        let margin = |d: usize| {
            goal.targets
                .iter()
                .zip(&recs[d].tally.targets)
                .map(|(g, c)| g.side.margin(target_interval(g, c, 0.0).0))
                .fold(f64::INFINITY, worst)
        };
        alive = (0..recs.len()).filter(|&d| recs[d].seeds > 0).collect();
        alive.sort_by(|&a, &b| margin(b).total_cmp(&margin(a)).then(a.cmp(&b)));
    }
    alive.truncate(goal.settings.certify_top);
    alive
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_agrees_with_the_stats_crate_and_handles_no_runs() {
        for (k, n) in [(0, 10), (3, 10), (10, 10), (512, 1000)] {
            let (_, lo, hi) = linkbots_stats::wilson(k, n, 2.5);
            let (a, b) = wilson(k as f64, n as f64, 2.5);
            assert!((a - lo).abs() < 1e-12 && (b - hi).abs() < 1e-12, "{k}/{n}");
        }
        assert_eq!(wilson(0.0, 0.0, 2.0), (0.0, 1.0));
        // Fractional pseudo-counts lie between their integer neighbours.
        let (lo, _) = wilson(4.5, 10.0, 1.96);
        assert!(lo > wilson(4.0, 10.0, 1.96).0 && lo < wilson(5.0, 10.0, 1.96).0);
    }

    #[test]
    fn engine_seed_ranges_are_disjoint() {
        let s = 3;
        let last_search = search_seed(s, (1 << 23) - 1, 255);
        assert!(last_search < certify_seed(s) && certify_seed(s) < grid_seed(s));
        assert!(grid_seed(s) < search_seed(s + 1, 0, 0));
    }
}
