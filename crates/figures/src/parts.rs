//! Plot pieces several figures share: grouped error series, dodging, stacked-bar whiskers, the
//! passage-against-length figure, bounding boxes.

use crate::Figure;
use crate::caption::{cm, fmt_num, size_note};
use crate::error::Error;
use crate::inputs::{Csv, Tables};
use linkbots_report::{
    Axis, ChainSnapshot, Condition, Corner, ErrorSeries, Plot, Series, Trajectories,
};

/// Bounding box of tracks and snapshots, padded by `pad` cm.
pub(crate) fn extent(tracks: &[Series], snaps: &[ChainSnapshot], pad: f64) -> (f64, f64, f64, f64) {
    let mut b = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    let pts = tracks
        .iter()
        .flat_map(|t| t.x.iter().zip(&t.y))
        .chain(snaps.iter().flat_map(|s| s.x.iter().zip(&s.y)));
    for (&x, &y) in pts {
        if x.is_finite() && y.is_finite() {
            b = (b.0.min(x), b.1.max(x), b.2.min(y), b.3.max(y));
        }
    }
    (b.0 - pad, b.1 + pad, b.2 - pad, b.3 + pad)
}

/// Bot positions as points, from their coordinate columns.
pub(crate) fn xy(x: &[f64], y: &[f64]) -> Vec<[f64; 2]> {
    x.iter().zip(y).map(|(&a, &b)| [a, b]).collect()
}

/// One error series per distinct value of `group`, x = `xcol`, y = `ycol` with bounds
/// `ycol_lo/_hi` (or `ycol_se` when `se`).
pub(crate) fn grouped_series(
    t: &Csv,
    group: &str,
    label: impl Fn(f64) -> String,
    xcol: &str,
    ycol: &str,
    se: bool,
) -> Vec<ErrorSeries> {
    let mut groups: Vec<f64> = (0..t.height()).map(|r| t.num(r, group)).collect();
    groups.sort_by(|a, b| a.total_cmp(b));
    groups.dedup();
    groups
        .into_iter()
        .map(|g| {
            let mut rows: Vec<usize> = (0..t.height())
                .filter(|&r| t.num(r, group) == g || (g.is_nan() && t.num(r, group).is_nan()))
                .collect();
            rows.sort_by(|&a, &b| t.num(a, xcol).total_cmp(&t.num(b, xcol)));
            let x = rows.iter().map(|&r| t.num(r, xcol)).collect();
            let y: Vec<f64> = rows.iter().map(|&r| t.num(r, ycol)).collect();
            if se {
                let e: Vec<f64> = rows
                    .iter()
                    .map(|&r| t.num(r, &format!("{ycol}_se")))
                    .collect();
                ErrorSeries::symmetric(label(g), x, y, &e)
            } else {
                let lo = rows
                    .iter()
                    .map(|&r| t.num(r, &format!("{ycol}_lo")))
                    .collect();
                let hi = rows
                    .iter()
                    .map(|&r| t.num(r, &format!("{ycol}_hi")))
                    .collect();
                ErrorSeries::new(label(g), x, y, lo, hi)
            }
        })
        .collect()
}

/// Shifts series k of n by a small fraction of the x range, so intervals at the same x do not
/// hide each other (the caption says so).
pub(crate) fn dodge(series: &mut [ErrorSeries]) {
    let xs = series.iter().flat_map(|s| s.x.iter().copied());
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let step = if hi > lo { 0.012 * (hi - lo) } else { 0.0 };
    let n = series.len() as f64;
    for (k, s) in series.iter_mut().enumerate() {
        let off = (k as f64 - (n - 1.0) / 2.0) * step;
        for x in s.x.iter_mut() {
            *x += off;
        }
    }
}

/// Keeps the interval of the bottom outcome only: stacked whiskers of every segment crowd a bar
/// chart with many bars, and the bottom segment's whisker reads on the absolute scale.
pub(crate) fn bottom_whiskers(conds: &mut [Condition]) {
    for c in conds {
        for v in c.lower.iter_mut().skip(1).chain(c.upper.iter_mut().skip(1)) {
            *v = f64::NAN;
        }
    }
}

/// Stacked outcome bars from the points table: one condition per point, `p_<class>` with its
/// Wilson bounds.
pub(crate) fn class_conditions(
    t: &Tables,
    classes: &[&str],
    label: impl Fn(usize) -> String,
) -> Vec<Condition> {
    (0..t.points.height())
        .map(|r| Condition {
            label: label(r),
            probabilities: classes
                .iter()
                .map(|k| t.points.num(r, &format!("p_{k}")))
                .collect(),
            lower: classes
                .iter()
                .map(|k| t.points.num(r, &format!("p_{k}_lo")))
                .collect(),
            upper: classes
                .iter()
                .map(|k| t.points.num(r, &format!("p_{k}_hi")))
                .collect(),
            n: Some(t.points.num(r, "transport_runs").max(0.0) as usize),
        })
        .collect()
}

/// Names a series from its group value (and the tables, for companion columns).
pub(crate) type GroupLabel = dyn Fn(&Tables, f64) -> String;

/// The defaults of a figure in the plane: x and y in cm, legend placed automatically. Figures
/// write `Trajectories { title, tracks, walls, ..plane() }`.
pub(crate) fn plane() -> Trajectories {
    Trajectories {
        x: cm("x"),
        y: cm("y"),
        legend: Corner::Auto,
        ..Default::default()
    }
}

/// Where a passage figure puts its legend.
pub(crate) enum LegendAt {
    Auto,
    LowerRight,
}

/// Passage probability (Kaplan-Meier, `passage_prob` with its interval) against a swept length
/// `xcol` (cm, drawn in bot diameters), one series per value of `group.0` labelled by `group.1`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn passage_against_length(
    t: &Tables,
    group: (&str, &GroupLabel),
    xcol: &str,
    title: &str,
    xlabel: &str,
    legend: LegendAt,
    what: &str,
    against: &str,
    per: &str,
) -> Result<Figure, Error> {
    t.points.need("passage_prob")?;
    t.points.need(xcol)?;
    let d = t.points.num(0, "physics.d");
    let mut series = grouped_series(
        &t.points,
        group.0,
        |v| (group.1)(t, v),
        xcol,
        "passage_prob",
        false,
    );
    for s in &mut series {
        for v in s.x.iter_mut() {
            *v /= d;
        }
    }
    dodge(&mut series);
    let runs = t.runs_per_point();
    let fig = linkbots_report::SeriesWithErrors {
        title: format!("{title} ({runs} runs per point)"),
        x: Axis::dimensionless(xlabel),
        y: Axis::dimensionless("passage probability"),
        series,
        y_range: Some((0.0, 1.05)),
        legend: match legend {
            LegendAt::Auto => Corner::Auto,
            LegendAt::LowerRight => Corner::LowerRight,
        },
        x_whole: false,
    };
    Ok(Figure::new(
        Plot::SeriesWithErrors(fig),
        format!(
            "{what} within {} s (Kaplan-Meier, censored runs kept) {against} (d = {} cm), {per}, with \
         95 % intervals (series shifted slightly along x so the whiskers do not overlap). {}",
            fmt_num(t.points.num(0, "duration_s")),
            fmt_num(d),
            size_note(runs, t.points.height(), true)
        ),
    ))
}
