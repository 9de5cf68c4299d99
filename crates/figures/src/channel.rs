//! Fig 3B: moving along a narrow channel.

use crate::caption::*;
use crate::error::Error;
use crate::inputs::*;
use crate::parts::*;
use crate::{Figure, Inputs};
use linkbots_report::{Axis, Corner, Panel, Plot, Series, TimeSeries};

/// Distance travelled along the channel against time, one run per alpha_s. Inputs:
/// `[runs/channel-n7]`.
pub fn channel_trajectories(c: &Inputs) -> Result<Figure, Error> {
    let pts = load_all(c.input(0)?)?;
    if pts.is_empty() {
        return Err(Error::Data("channel: no point files".into()));
    }
    // Position along the channel against time (its slope is the speed), seed 0 of every alpha_s
    // (common random numbers: the curves differ by alpha_s only). A picture of the channel
    // itself would be a 400 x 3 cm strip; the distance travelled is what differs.
    let mut lines = Vec::new();
    let mut speeds = Vec::new();
    for p in &pts {
        let a = p.data.param("linkbot0.alpha_s");
        let Some(last) = last_frame(p, 0) else {
            continue;
        };
        let dt = p.data.frame_dt();
        let x0 = p.data.centre_at(0, 0, 0)[0];
        let (t, x): (Vec<f64>, Vec<f64>) = (0..=last)
            .map(|f| (f as f64 * dt, p.data.centre_at(0, f, 0)[0] - x0))
            .unzip();
        let v = x.last().copied().unwrap_or(f64::NAN) / (last as f64 * dt).max(1e-9);
        speeds.push(format!("{}: {} cm/s", deg(a), fmt_num(v)));
        lines.push(Series::new(format!("αs = {}, seed 0", deg(a)), t, x));
    }
    let first = &pts[0];
    let width = first.wall_span_y();
    let fig = TimeSeries {
        title: format!(
            "Channel x = {}d, N = {}: distance travelled along the channel",
            fmt_num(width / first.d()),
            fmt_num(first.data.param("linkbot0.n"))
        ),
        x: Axis::new("time t", "s"),
        panels: vec![Panel {
            y: Axis::new("centre-bot x - x(0)", "cm"),
            lines,
            legend: Corner::UpperLeft,
            ..Default::default()
        }],
    };
    Ok(Figure::new(
        Plot::TimeSeries(fig),
        format!(
            "Distance travelled by the centre bot of an N = {} link-bot moving vertex first along a \
         channel of width x = {}d = {} cm, seed 0 for every side spread angle of the sweep; mean \
         speeds: {}. Larger alpha_s turns more bots into the walls and slows the chain (paper Fig \
         3B). One run per alpha_s of the {} of each point; the speeds with error bars for every N \
         are in the next figure.",
            fmt_num(first.data.param("linkbot0.n")),
            fmt_num(width / first.d()),
            fmt_num(width),
            speeds.join("; "),
            first.data.runs
        ),
    ))
}

/// Inputs: `[tables/channel-n7, tables/channel-n9, tables/channel-n11, runs/channel-n7]`: every
/// tables directory is one series per N; the ensemble (any input without a points.csv) gives the
/// channel's width.
pub fn channel_speed(c: &Inputs) -> Result<Figure, Error> {
    let mut series = Vec::new();
    let mut sizes = Vec::new();
    let mut points = Vec::new();
    let mut width = f64::NAN;
    for dir in c.paths {
        if !dir.join("points.csv").exists() {
            let p = load_index(dir, 0)?;
            width = p.wall_span_y() / p.d();
            continue;
        }
        let t = Tables::read(dir)?;
        points.push(t.points.height());
        t.points.need("channel_speed")?;
        let mut s = grouped_series(
            &t.points,
            "linkbot0.n",
            |n| format!("N = {}", fmt_num(n)),
            "linkbot0.alpha_s",
            "channel_speed",
            true,
        );
        sizes.push(t.runs_per_point());
        series.append(&mut s);
    }
    if series.is_empty() {
        return Err(Error::Data("channel speed: no tables given".into()));
    }
    let runs = sizes.iter().copied().min().unwrap_or(0);
    let ns: Vec<String> = series.iter().map(|s| s.label.clone()).collect();
    points.sort_unstable();
    points.dedup();
    let per = points
        .iter()
        .map(|n| n.to_string())
        .collect::<Vec<_>>()
        .join(" or ");
    let fig = linkbots_report::SeriesWithErrors {
        title: format!(
            "Speed through a channel of width {}d ({runs} runs per point)",
            fmt_num(width)
        ),
        x: Axis::new("side spread αs", "deg"),
        y: Axis::new("speed along the channel", "cm/s"),
        series,
        y_range: None,
        legend: Corner::Auto,
        x_whole: false,
    };
    Ok(Figure::new(
        Plot::SeriesWithErrors(fig),
        format!(
            "Mean speed along a channel of width {}d against the side spread αs ({}), ±1 standard \
         error across runs. Ensemble: {runs} runs per point, {per} points per N. The speeds vary \
         little between runs (the channel fixes the heading), so the trend is resolved even at \
         this size.",
            fmt_num(width),
            ns.join(", ")
        ),
    ))
}
