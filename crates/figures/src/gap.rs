//! Fig 3A: passing a gap in a wall.

use crate::caption::*;
use crate::error::Error;
use crate::inputs::*;
use crate::parts::*;
use crate::scene_draw::clip_walls;
use crate::{Figure, Inputs};
use linkbots_report::{Plot, Series, Trajectories};

/// Inputs: `[tables/gap-width, runs/gap-width]`.
pub fn gap_trajectories(c: &Inputs) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    // The point whose passage probability is nearest 1/2 shows both outcomes side by side.
    let row = (0..t.points.height())
        .min_by(|&a, &b| {
            let d = |r: usize| (t.points.num(r, "passage_prob") - 0.5).abs();
            d(a).total_cmp(&d(b))
        })
        .ok_or_else(|| Error::Data("gap: empty points table".into()))?;
    let point = t.points.num(row, "point") as usize;
    let p = load_index(c.input(1)?, point)?;
    let t_max = 6.0;
    // Up to three runs that passed within t_max and three that did not, in seed order.
    // Passage time from the runs table (the first time the whole chain was through).
    let crossed = |r: usize| {
        run_row(&t, point as i64, p.data.seed_index[r])
            .map_or(f64::NAN, |row| t.runs.num(row, "passage_time_s"))
    };
    let passed_in = |r: usize| crossed(r) <= t_max;
    let mut chosen: Vec<usize> = (0..p.data.runs).filter(|&r| passed_in(r)).take(3).collect();
    chosen.extend((0..p.data.runs).filter(|&r| !passed_in(r)).take(3));
    chosen.sort_unstable();
    let k = chosen.len();
    let mut passed = 0;
    let tracks: Vec<Series> = chosen
        .iter()
        .map(|&r| {
            let what = if passed_in(r) {
                passed += 1;
                format!("passed at {} s", fmt_num(crossed(r)))
            } else {
                "not through".to_string()
            };
            p.centre_track(
                r,
                0,
                t_max,
                format!("seed {}: {what}", p.data.seed_index[r]),
            )
        })
        .collect();
    let mut snapshots = Vec::new();
    if let Some(s) = p.snapshot(0, 0.0, "seed 0 at t = 0".into()) {
        snapshots.push(s);
    }
    // No snapshot at the crossing: the chain would hide the gap it is passing.
    let bx = extent(&tracks, &snapshots, 2.0);
    let gap = t.points.num(row, "wall.0.gap");
    let fig = Trajectories {
        title: format!(
            "Gap passage, b = {} cm = {}d, N = {}",
            fmt_num(gap),
            fmt_num(gap / p.d()),
            fmt_num(p.data.param("linkbot0.n"))
        ),
        tracks,
        walls: clip_walls(p.walls(), bx),
        snapshots,
        ..plane()
    };
    Ok(Figure::new(
        Plot::Trajectories(fig),
        format!(
            "Centre-bot tracks (first {} s) of {k} of the {} runs of a link-bot (N = {}) meeting a \
                  wall with a gap of b = {} cm (the gap width and N of the ensemble whose passage \
         probability is nearest 1/2, {}), with seed 0's chain at the start: a chain that arrives aligned with the gap goes through, one that arrives \
         off-axis slides along the wall. {passed} of these {k} runs passed within {} s, picked \
         to show both outcomes.",
            fmt_num(t_max),
            p.data.runs,
            fmt_num(p.data.param("linkbot0.n")),
            fmt_num(gap),
            fmt_num(t.points.num(row, "passage_prob")),
            fmt_num(t_max)
        ),
    ))
}

/// Passage probability against the gap width, per chain length. Inputs: `[tables/gap-width]`.
pub fn gap_passage(c: &Inputs) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    passage_against_length(
        &t,
        ("linkbot0.n", &|_, n| format!("N = {}", fmt_num(n))),
        "wall.0.gap",
        "Gap passage within the run",
        "gap width b / d",
        LegendAt::LowerRight,
        "Probability that the link-bot passes the gap",
        "against the gap width in bot diameters",
        "for each chain length",
    )
}
