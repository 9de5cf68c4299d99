//! Fig 4B: two link-bots at one gap, competitive and cooperative.

use crate::caption::*;
use crate::error::Error;
use crate::inputs::*;
use crate::parts::*;
use crate::scene_draw::clip_walls;
use crate::{Figure, Inputs};
use linkbots_analysis::stats::wilson;
use linkbots_report::{Axis, Condition, Plot, StackedProbabilities, Trajectories};

/// The runs table's `two_chain_outcome` of (point, seed): which chains ended through the gap
/// (`both`, `chain 0 only`, `chain 1 only`, `neither`; `docs/analysis.md`).
fn two_outcome(t: &Tables, point: i64, seed: i64) -> Option<String> {
    run_row(t, point, seed).map(|r| t.runs.text(r, "two_chain_outcome").to_string())
}

fn chain_label(p: &Point, chain: usize) -> String {
    let n = p.data.scene.linkbots.get(chain).map_or(0, |l| l.n);
    format!("N = {n}")
}

/// One named case of the `two-linkbots` sweep: its point is found by the name the sweep gives it
/// (`[[point]] name = "cooperative"`), so the sweep file is the one place that says which is
/// which.
fn two_case(c: &Inputs, case: &str) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    t.runs.need("two_chain_outcome")?;
    let dir = c.input(1)?;
    let p = load_all(dir)?
        .into_iter()
        .find(|p| p.data.name == case)
        .ok_or_else(|| {
            Error::Data(format!(
                "{}: no point named \"{case}\" in the sweep",
                dir.display()
            ))
        })?;
    let r = 0;
    let t_max = 15.0;
    let outcome = two_outcome(&t, p.data.index, p.data.seed_index[r]).unwrap_or_default();
    let mut tracks = Vec::new();
    for chain in 0..p.data.chains.min(2) {
        let passed = outcome == "both" || outcome == format!("chain {chain} only");
        tracks.push(p.centre_track(
            r,
            chain,
            t_max,
            format!(
                "{} centre ({})",
                chain_label(&p, chain),
                if passed {
                    "ends through the gap"
                } else {
                    "not through at the end"
                }
            ),
        ));
    }
    let mut snapshots = Vec::new();
    for t in [0.0, 5.0] {
        if let Some(s) = p.snapshot(
            r,
            t,
            format!("{} at t = {} s", chain_label(&p, 0), fmt_num(t)),
        ) {
            snapshots.push(s);
        }
    }
    let bx = extent(&tracks, &snapshots, 2.0);
    let fig = Trajectories {
        title: format!(
            "Two link-bots at a gap: {case} (seed {})",
            p.data.seed_index[r]
        ),
        tracks,
        walls: clip_walls(p.walls(), bx),
        snapshots,
        ..plane()
    };
    let plot = Plot::Trajectories(fig);
    let how = if case == "cooperative" {
        "the small chain comes from the other side of the wall (the paper's cooperative case)"
    } else {
        "the small chain comes from behind, on the blocker's side (the paper's competitive case)"
    };
    Ok(Figure::new(
        plot,
        format!(
            "Centre tracks (first {} s, seed 0) of a large (N = {}) and a small (N = {}) link-bot at \
         a gap of {} cm, with the large chain at 0 and 5 s: {how}. One run of the {}.",
            fmt_num(t_max),
            p.data.scene.linkbots.first().map_or(0, |l| l.n),
            p.data.scene.linkbots.get(1).map_or(0, |l| l.n),
            fmt_num(p.gap_width()),
            p.data.runs
        ),
    ))
}

/// The competitive case: the small chain from the blocker's side. Inputs:
/// `[tables/two-linkbots, runs/two-linkbots]`.
pub fn two_competitive(c: &Inputs) -> Result<Figure, Error> {
    two_case(c, "competitive")
}

/// The cooperative case: the small chain from the far side. Inputs:
/// `[tables/two-linkbots, runs/two-linkbots]`.
pub fn two_cooperative(c: &Inputs) -> Result<Figure, Error> {
    two_case(c, "cooperative")
}

/// Which chains end through the gap, per case. Inputs:
/// `[tables/two-linkbots, runs/two-linkbots]`.
pub fn two_outcomes(c: &Inputs) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    t.runs.need("two_chain_outcome")?;
    let pts = load_all(c.input(1)?)?;
    let mut conditions = Vec::new();
    let mut outcomes = Vec::new();
    for (k, p) in pts.iter().enumerate() {
        let (a, b) = (chain_label(p, 0), chain_label(p, 1));
        outcomes = vec![
            "both through".to_string(),
            format!("only {a} through"),
            format!("only {b} through"),
            "neither through".to_string(),
        ];
        let mut cnt = [0usize; 4];
        let mut n = 0;
        for r in 0..p.data.runs {
            if p.data.status[r] != 0 {
                continue;
            }
            let outcome = two_outcome(&t, p.data.index, p.data.seed_index[r]);
            let Some(i) = ["both", "chain 0 only", "chain 1 only", "neither"]
                .iter()
                .position(|o| outcome.as_deref() == Some(*o))
            else {
                continue;
            };
            n += 1;
            cnt[i] += 1;
        }
        let w: Vec<(f64, f64, f64)> = cnt.iter().map(|&k| wilson(k, n)).collect();
        conditions.push(Condition {
            label: if p.data.name.is_empty() {
                format!("point {k}")
            } else {
                p.data.name.clone()
            },
            probabilities: w.iter().map(|x| x.0).collect(),
            lower: w.iter().map(|x| x.1).collect(),
            upper: w.iter().map(|x| x.2).collect(),
            n: Some(n),
        });
    }
    bottom_whiskers(&mut conditions);
    let runs = pts.iter().map(|p| p.data.runs).min().unwrap_or(0);
    let fig = StackedProbabilities {
        title: format!("Two link-bots at a gap: who ends through ({runs} runs each)"),
        x: Axis::dimensionless("case"),
        y: prob_axis(),
        outcomes,
        conditions,
    };
    Ok(Figure::new(
        Plot::StackedProbabilities(fig),
        format!(
            "Which chains ended wholly through the gap (every bot on the far side of the wall at the \
         end of the run: the runs table's two_chain_outcome; a chain that got through and came \
         back, e.g. round the end of the {} cm wall, is not through), in the cases the sweep \
         names (cooperative: the small chain from the other side; competitive: from the blocker's \
         side); whiskers: Wilson 95 % interval of \"both through\". {}",
            fmt_num(pts.first().map_or(f64::NAN, Point::longest_wall)),
            size_note(runs, pts.len(), true)
        ),
    ))
}
