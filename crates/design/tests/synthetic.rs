//! The search's guarantees on a synthetic objective with known probabilities (no simulation),
//! over 1000 repeated searches (issue 28's proof): the certified bounds hold at least at their
//! stated rate, they are not trivially loose, and the answer is within one grid step of the
//! optimum in at least 90 % of searches; an infeasible goal is answered "no design meets this".

use linkbots_design::search::Evaluator;
use linkbots_design::synthetic::Synthetic;
use linkbots_design::{Options, goal, run};
use std::path::Path;

/// The phase-diagram-full grid: 18 theta_c x 17 alpha_s = 306 designs.
fn goal_text(threshold: f64, seed: u64) -> String {
    format!(
        r#"
description = "synthetic bump"
seed = {seed}
[space]
linkbot.0.theta_c = {{ from = 10, to = 180, step = 10 }}
linkbot.0.alpha_s = {{ from = 10, to = 90, step = 5 }}
[[scene]]
name = "s"
scene = "none.toml"
duration = 1
[[target]]
id = "hit"
event = ["ended_through == 1"]
above = {threshold}
why = "synthetic"
[objective]
maximize = "hit"
"#
    )
}

/// p(design): a Gaussian bump of height `peak` and width `width` grid steps at (theta_c 12,
/// alpha_s 5) in grid coordinates (alpha_s is the first parameter in path order).
fn model(g: &goal::Goal, peak: f64, width: f64) -> (Synthetic, usize) {
    let (i0, j0) = (5usize, 12usize);
    let p = (0..g.space.len())
        .map(|d| {
            let c = g.space.coords(d);
            let r2 = (c[0] as f64 - i0 as f64).powi(2) + (c[1] as f64 - j0 as f64).powi(2);
            vec![peak * (-r2 / (2.0 * width * width)).exp()]
        })
        .collect();
    (Synthetic { p, cost: 1 }, g.space.index(&[i0, j0]))
}

const SEARCHES: u64 = 1000;

#[test]
fn certified_bounds_hold_and_the_optimum_is_found() {
    searches(3.0);
}

/// A bump half as wide: the optimum falls between the first round's designs.
#[test]
fn a_narrow_optimum_is_found_too() {
    searches(1.5);
}

fn searches(width: f64) {
    let mut misses = 0u64;
    let mut near = 0u64;
    let mut gap = 0.0;
    let mut answered = 0u64;
    let mut spent = 0.0;
    for seed in 0..SEARCHES {
        let g = goal::parse(&goal_text(0.7, seed), Path::new("synthetic.toml")).expect("goal");
        let (mut ev, best) = model(&g, 0.9, width);
        let grid = g.space.len() as u64 * 1000;
        let opts = Options {
            budget: grid / 5,
            error_model: None,
            code_version: String::new(),
        };
        let o = run(&g, &opts, &mut ev).expect("search");
        spent += (o.search.bot_steps + o.certify_bot_steps) as f64 / grid as f64;
        // Family-wise: a search misses when any certified bound is above its design's truth.
        if o.certified
            .iter()
            .any(|c| c.targets[0].bound > ev.p[c.design][0])
        {
            misses += 1;
        }
        if let Some(a) = o.answer() {
            answered += 1;
            gap += ev.p[a.design][0] - a.targets[0].bound;
            if g.space.steps(a.design, best) <= 1 {
                near += 1;
            }
        }
        assert_eq!(ev.cost_per_seed(0).expect("cost"), Some(1));
    }
    let rate = misses as f64 / SEARCHES as f64;
    // One-sided binomial test of "miss rate <= 5 %" at 1 %: the observed misses must not be
    // improbably many for a 5 % rate.
    let p_value = linkbots_stats::binomial_at_least(misses, SEARCHES, 0.05);
    assert!(
        p_value > 0.01,
        "certified bounds missed in {misses} of {SEARCHES} searches (p = {p_value})"
    );
    assert_eq!(answered, SEARCHES, "every search answers a feasible goal");
    let mean_gap = gap / answered as f64;
    // At 1000 certification seeds and p near 0.9 a one-sided 95/3 % Clopper-Pearson bound sits
    // about 2.1 sd = 0.02 below the estimate; 0.035 leaves room for the winner's own spread.
    assert!(
        mean_gap > 0.0 && mean_gap < 0.035,
        "mean gap between truth and bound {mean_gap}"
    );
    assert!(
        near * 10 >= SEARCHES * 9,
        "within one grid step in {near} of {SEARCHES}"
    );
    let mean_spent = spent / SEARCHES as f64;
    assert!(mean_spent <= 0.2, "mean cost {mean_spent} of the grid");
    println!(
        "width {width}: misses {misses} ({rate:.3}), p = {p_value:.3}; mean gap {mean_gap:.4}; near {near}; mean cost {:.1} % of the grid",
        100.0 * mean_spent
    );
}

#[test]
fn an_infeasible_goal_is_answered_no_design() {
    let mut none = 0u64;
    for seed in 0..SEARCHES {
        let g = goal::parse(&goal_text(0.7, seed), Path::new("synthetic.toml")).expect("goal");
        let (mut ev, _) = model(&g, 0.6, 3.0);
        let opts = Options {
            budget: g.space.len() as u64 * 200,
            error_model: None,
            code_version: String::new(),
        };
        let o = run(&g, &opts, &mut ev).expect("search");
        if o.answer().is_none() {
            none += 1;
        }
        // The nearest designs are certified and bounded even so, and with no design met
        // the rest of the space is screened too: the answer covers every design.
        assert!(!o.certified.is_empty());
        assert!(
            o.search.designs.iter().all(|r| r.seeds > 0),
            "search {seed} left designs unrun"
        );
    }
    // A "meets" needs a 95 %-level bound above 0.7 for a design whose truth is at most 0.6.
    assert!(
        none * 100 >= SEARCHES * 99,
        "no design in {none} of {SEARCHES}"
    );
}
