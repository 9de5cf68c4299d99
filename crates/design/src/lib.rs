//! linkbots-design: inverse design. Given a task as targets in the claims' language (the
//! probability of an event above or below a threshold, all of which must hold) and an
//! objective, which link parameters make a link-bot do it, and how sure are we?
//!
//! - [`goal`]: the goal file (design space, scenes, targets, objective, settings).
//! - [`space`]: the design grid, its coordinates and distances.
//! - [`search`]: racing adaptive ensembles with a Beta-Bernoulli surrogate on the grid.
//! - [`certify`]: fresh-seed reruns of the best designs with family-wise one-sided bounds.
//! - [`engine`]: batches run by the ensemble runner and read by the analysis crate.
//! - [`synthetic`]: designs with known probabilities, for proving the guarantees.
//! - [`report`]: `design.md`, the tables and the figure.
//!
//! The method, its guarantees and their limits are in docs/design.md. The crate prints
//! nothing: progress lines go to a callback, errors come back as one-line [`Error`]s.

pub mod certify;
pub mod engine;
mod error;
pub mod goal;
pub mod report;
pub mod search;
pub mod space;
pub mod synthetic;

pub use error::Error;
pub use goal::{Goal, load};

use certify::Certified;
use linkbots_claims::correction::ErrorModel;
use search::{Batch, Evaluator, Search, Tally};
use std::path::Path;

/// What `linkbots design` was asked to do.
#[derive(Debug, Default)]
pub struct Options {
    /// Bot-steps the search and the certification may spend together.
    pub budget: u64,
    /// The classifiers' error model, for certifying corrected class probabilities.
    pub error_model: Option<ErrorModel>,
    /// The version of the code that decides a batch's tally (the engine, the analysis, the
    /// claims' conditions): stored tallies of another version are cleared, as ensembles are.
    pub code_version: String,
}

/// The reference grid: every design at the same seeds, for checking the search against.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Seeds per design.
    pub seeds: u64,
    /// One tally per design (empty for a design the scene reader rejects).
    pub tallies: Vec<Tally>,
    /// Bot-steps.
    pub bot_steps: u64,
}

/// Everything a design run found.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The search.
    pub search: Search,
    /// The certified designs, in the search's order (the paper's design last when it was not
    /// among them).
    pub certified: Vec<Certified>,
    /// Bot-steps of the certification.
    pub certify_bot_steps: u64,
    /// What the certification was reserved before the search started.
    pub reserve: u64,
    /// The per-bound level of the certification.
    pub certify_level: f64,
    /// Cost of one seed of the costliest design (bot-steps).
    pub max_cost: u64,
    /// Bot-steps of running every design at `grid_seeds` seeds, by arithmetic.
    pub grid_cost: u64,
}

impl Outcome {
    /// The answer: the best certified design meeting every target (by its certified objective
    /// estimate), if any.
    pub fn answer(&self) -> Option<&Certified> {
        self.certified.iter().filter(|c| c.meets).max_by(|a, b| {
            a.objective
                .0
                .total_cmp(&b.objective.0)
                .then(a.objective_raw.total_cmp(&b.objective_raw))
                .then(b.design.cmp(&a.design))
        })
    }

    /// The same by the classifier's own labels, uncorrected (what a grid of point estimates is
    /// compared with).
    pub fn answer_uncorrected(&self) -> Option<&Certified> {
        self.certified
            .iter()
            .filter(|c| c.meets_raw)
            .max_by(|a, b| {
                a.objective_raw
                    .total_cmp(&b.objective_raw)
                    .then(b.design.cmp(&a.design))
            })
    }
}

/// Seeds per design the grid the search is compared with would use (the paper profile's).
pub const GRID_SEEDS: u64 = 1000;

/// Searches, then certifies. The budget covers both: the certification's cost (the designs
/// certified x `certify_seeds` x the costliest design) is reserved first.
pub fn run(goal: &Goal, opts: &Options, ev: &mut dyn Evaluator) -> Result<Outcome, Error> {
    let s = &goal.settings;
    let mut max_cost = 0;
    let mut all_cost = 0u64;
    for d in 0..goal.space.len() {
        let c = ev.cost_per_seed(d)?.unwrap_or(0);
        max_cost = max_cost.max(c);
        all_cost += c;
    }
    if max_cost == 0 {
        return Err(Error::Goal {
            file: goal.file.clone(),
            field: "space".into(),
            problem: "the scene reader rejects every design (check the scene and the scenes' `set` values with `linkbots validate`)".into(),
        });
    }
    if let Some(p) = goal.paper
        && ev.cost_per_seed(p)?.is_none()
    {
        return Err(Error::Goal {
            file: goal.file.clone(),
            field: "paper".into(),
            problem: format!(
                "the scene reader rejects the paper's design ({})",
                goal.space.label(p)
            ),
        });
    }
    let certified_n = s.certify_top as u64 + u64::from(goal.paper.is_some());
    let reserve = certified_n * s.certify_seeds * max_cost;
    let mut first = 0;
    for d in goal.space.coarse(s.coarse) {
        first += s.initial_seeds * ev.cost_per_seed(d)?.unwrap_or(0);
    }
    if opts.budget < reserve + first {
        return Err(Error::Budget {
            budget: opts.budget,
            needed: reserve + first,
            what: format!(
                "the first round ({first}) and the certification ({certified_n} designs x {} seeds: {reserve})",
                s.certify_seeds
            ),
        });
    }
    let search = search::search(goal, ev, opts.budget - reserve)?;
    let mut designs = search.candidates.clone();
    if let Some(p) = goal.paper
        && !designs.contains(&p)
    {
        designs.push(p);
    }
    let mut sorted = designs.clone();
    sorted.sort_unstable();
    let batch = Batch {
        key: "certify".into(),
        base_seed: search::certify_seed(s.seed),
        seeds: s.certify_seeds,
        designs: sorted.clone(),
    };
    let tallies = ev.run(&batch)?;
    let mut certify_bot_steps = 0;
    for &d in &sorted {
        certify_bot_steps += s.certify_seeds * ev.cost_per_seed(d)?.unwrap_or(0);
    }
    let in_order: Vec<Tally> = designs
        .iter()
        .map(|d| tallies[sorted.iter().position(|x| x == d).unwrap_or(0)].clone())
        .collect();
    // Bonferroni over every bound the report states: each target's, and a mean objective's.
    let bounds =
        goal.targets.len() + usize::from(matches!(goal.objective, goal::Objective::Mean { .. }));
    let level = (1.0 - s.confidence) / (designs.len() * bounds.max(1)) as f64;
    let certified = certify::certify(
        goal,
        &designs,
        &in_order,
        goal.paper,
        level,
        opts.error_model.as_ref(),
    );
    Ok(Outcome {
        search,
        certified,
        certify_bot_steps,
        reserve,
        certify_level: level,
        max_cost,
        grid_cost: all_cost * GRID_SEEDS,
    })
}

/// Designs per batch of the reference grid (so its point files never pile up on disk).
const GRID_CHUNK: usize = 16;

/// Runs every design of the space at `seeds` seeds (the reference the search is checked
/// against), in batches of 16 designs sharing one engine seed.
pub fn grid(goal: &Goal, seeds: u64, ev: &mut dyn Evaluator) -> Result<Grid, Error> {
    let n = goal.space.len();
    let mut bot_steps = 0;
    let mut valid = Vec::new();
    for d in 0..n {
        if let Some(c) = ev.cost_per_seed(d)? {
            valid.push(d);
            bot_steps += seeds * c;
        }
    }
    let mut tallies = vec![Tally::empty(goal.targets.len()); n];
    for (c, chunk) in valid.chunks(GRID_CHUNK).enumerate() {
        let designs = chunk.to_vec();
        let batch = Batch {
            key: format!("grid-n{seeds}-{c:03}"),
            base_seed: search::grid_seed(goal.settings.seed),
            seeds,
            designs,
        };
        for (d, t) in batch.designs.iter().zip(ev.run(&batch)?) {
            tallies[*d] = t;
        }
    }
    Ok(Grid {
        seeds,
        tallies,
        bot_steps,
    })
}

/// The grid's own answer, by the classifier's labels: whether some design's point estimates
/// meet every target, and the designs tied for best by the objective (those whose 95 % upper
/// bound reaches the best one's 95 % lower bound; ties are common where many designs block or
/// pass in every run), best first. When none meets, the designs nearest to meeting instead.
pub fn grid_answer(goal: &Goal, g: &Grid) -> (bool, Vec<usize>) {
    const Z: f64 = 1.96;
    let margin = |t: &Tally| search::margin_interval(goal, t, Z).0;
    // (estimate, lo, hi) of what is maximised.
    let bounds = |t: &Tally, by_margin: bool| {
        if by_margin {
            search::margin_interval(goal, t, Z)
        } else {
            search::objective_interval(goal, t, Z)
        }
    };
    let run = |d: &usize| {
        g.tallies[*d].targets.iter().any(|c| c.among > 0) || g.tallies[*d].moments.n > 0
    };
    let meets: Vec<usize> = (0..g.tallies.len())
        .filter(run)
        .filter(|&d| goal.targets.is_empty() || margin(&g.tallies[d]) >= 0.0)
        .collect();
    let feasible = !meets.is_empty();
    let pool: Vec<usize> = if feasible {
        meets
    } else {
        (0..g.tallies.len()).filter(run).collect()
    };
    let by_margin = !feasible;
    let b: Vec<(usize, (f64, f64, f64))> = pool
        .iter()
        .map(|&d| (d, bounds(&g.tallies[d], by_margin)))
        .collect();
    let Some(&(_, best)) = b
        .iter()
        .max_by(|x, y| x.1.0.total_cmp(&y.1.0).then(y.0.cmp(&x.0)))
    else {
        return (false, Vec::new());
    };
    let mut tied: Vec<(usize, f64)> = b
        .iter()
        .filter(|(_, v)| v.2 >= best.1)
        .map(|&(d, v)| (d, v.0))
        .collect();
    tied.sort_by(|x, y| y.1.total_cmp(&x.1).then(x.0.cmp(&y.0)));
    (feasible, tied.into_iter().map(|x| x.0).collect())
}

/// What decides a tally besides its goal text and batch: the code version and every scene
/// file's text (a scene edit changes every run).
fn results_version(goal: &Goal, code: &str) -> Result<String, Error> {
    let mut h = linkbots_fingerprint::Hasher::new();
    for sc in &goal.scenes {
        let text =
            std::fs::read(&sc.file).map_err(error::io(&sc.file, "reading the scene file"))?;
        h.write(&text);
        h.write(b"\0");
    }
    Ok(format!("code {code}\nscenes {}\n", h.hex()))
}

/// Clears `out/batches` when its tallies were made by another code version or from other
/// scene files (`out/code-version` says which), like a stale ensemble directory.
fn clear_stale(
    goal: &Goal,
    out: &Path,
    code: &str,
    on_line: &(dyn Fn(&str) + Sync),
) -> Result<(), Error> {
    let want = results_version(goal, code)?;
    let marker = out.join("code-version");
    let batches = out.join("batches");
    let same = std::fs::read_to_string(&marker).is_ok_and(|m| m == want);
    if !same && batches.exists() {
        std::fs::remove_dir_all(&batches).map_err(error::io(
            &batches,
            "clearing the tallies of another code version or scene",
        ))?;
        on_line(&format!(
            "{}: cleared: made by another code version or from other scene files",
            batches.display()
        ));
    }
    if same {
        return Ok(());
    }
    // Whole or not at all (temporary name, then rename): a marker cut short by a kill would
    // read as another code version and clear every finished tally.
    let part = marker.with_extension("partial");
    std::fs::write(&part, want)
        .and_then(|()| std::fs::rename(&part, &marker))
        .map_err(error::io(&marker, "writing"))
}

/// Runs a goal with the engine under `out` and writes its report there.
pub fn run_engine(
    goal: &Goal,
    out: &Path,
    opts: &Options,
    threads: Option<usize>,
    grid_seeds: Option<u64>,
    on_line: &(dyn Fn(&str) + Sync),
) -> Result<(Outcome, Option<Grid>), Error> {
    std::fs::create_dir_all(out).map_err(error::io(out, "creating the output directory"))?;
    clear_stale(goal, out, &opts.code_version, on_line)?;
    let mut ev = engine::Engine::new(goal, out, threads, on_line);
    let outcome = run(goal, opts, &mut ev)?;
    let g = match grid_seeds {
        Some(n) => Some(grid(goal, n, &mut ev)?),
        None => None,
    };
    report::write(goal, &outcome, g.as_ref(), out)?;
    Ok((outcome, g))
}
