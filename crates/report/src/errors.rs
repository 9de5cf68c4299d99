//! y vs x with error bars or interval bands, several series (channel speed against alpha_s for
//! N = 7, 9, 11; passage probability against gap width), and the shared routine that draws an
//! [`ErrorSeries`] on linear or log axes.

use plotters::chart::ChartContext;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::ranged1d::Ranged;
use plotters::prelude::*;

use crate::data::{Axis, Corner, ErrorSeries, IntervalStyle};
use crate::error::Fail;
use crate::render::{
    self, Area, Draw, Extent, chart_builder, draw_line, draw_mesh, drawable, finite, nonempty,
    pick_corner, plain_label, same_len,
};
use crate::style::Metrics;

/// Input of [`crate::series_with_errors`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SeriesWithErrors {
    /// Figure title.
    pub title: String,
    /// x axis.
    pub x: Axis,
    /// y axis.
    pub y: Axis,
    /// Series, one colour each.
    pub series: Vec<ErrorSeries>,
    /// Fixed y range (e.g. `Some((0.0, 1.0))` for probabilities); `None` fits the data.
    pub y_range: Option<(f64, f64)>,
    /// Legend placement.
    pub legend: Corner,
    /// The x values are counts (threads, bots): ticks only at whole numbers.
    pub x_whole: bool,
}

/// Checks column lengths and counts drawable points of error series.
pub(crate) fn check_series(
    series: &[ErrorSeries],
    ok: fn(f64, f64) -> bool,
) -> Result<usize, Fail> {
    let mut n = 0;
    for s in series {
        let what = format!("series {:?}", s.label);
        n += drawable(&what, &s.x, &s.y, ok)?;
        same_len(&format!("{what} (lower bounds)"), s.y.len(), s.lower.len())?;
        same_len(&format!("{what} (upper bounds)"), s.y.len(), s.upper.len())?;
    }
    Ok(n)
}

/// Adds the drawable points and bounds of `series` to the extents.
pub(crate) fn extend(series: &[ErrorSeries], ex: &mut Extent, ey: &mut Extent, log: bool) {
    for s in series {
        for i in 0..s.x.len().min(s.y.len()) {
            let (x, y) = (s.x[i], s.y[i]);
            let ok = if log {
                render::positive(x, y)
            } else {
                finite(x, y)
            };
            if !ok {
                continue;
            }
            ex.add(x);
            ey.add(y);
            for b in [s.lower.get(i), s.upper.get(i)].into_iter().flatten() {
                if log {
                    ey.add_positive(*b);
                } else {
                    ey.add(*b);
                }
            }
        }
    }
}

/// Draws one series (band or whiskers, then line and markers). `floor` is the lowest drawable y
/// (the bottom of a log axis), where a lower bound <= 0 is clamped. Returns whether a legend
/// entry was added.
pub(crate) fn draw_error_series<DB, X, Y>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    s: &ErrorSeries,
    color: RGBColor,
    m: &Metrics,
    ok: fn(f64, f64) -> bool,
    floor: f64,
    ceil: f64,
) -> Result<bool, Fail>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let n =
        s.x.len()
            .min(s.y.len())
            .min(s.lower.len())
            .min(s.upper.len());
    let clamp = |v: f64| v.max(floor).min(ceil);
    match s.interval {
        IntervalStyle::Band => {
            // One polygon per run of points whose bounds are all defined.
            let mut run: Vec<(f64, f64, f64)> = Vec::new();
            let mut flush = |run: &mut Vec<(f64, f64, f64)>| -> Result<(), Fail> {
                if run.len() >= 2 {
                    let mut poly: Vec<(f64, f64)> = run.iter().map(|p| (p.0, clamp(p.1))).collect();
                    poly.extend(run.iter().rev().map(|p| (p.0, clamp(p.2))));
                    chart.draw_series(std::iter::once(Polygon::new(
                        poly,
                        color.mix(0.22).filled(),
                    )))?;
                }
                run.clear();
                Ok(())
            };
            for i in 0..n {
                let (x, lo, hi) = (s.x[i], s.lower[i], s.upper[i]);
                if ok(x, s.y[i]) && lo.is_finite() && hi.is_finite() {
                    run.push((x, lo, hi));
                } else {
                    flush(&mut run)?;
                }
            }
            flush(&mut run)?;
        }
        IntervalStyle::Bars => {
            for i in 0..n {
                if ok(s.x[i], s.y[i]) && s.lower[i].is_finite() && s.upper[i].is_finite() {
                    let st = color.stroke_width(m.thin());
                    render::draw_whisker(
                        chart,
                        s.x[i],
                        clamp(s.lower[i]),
                        clamp(s.upper[i]),
                        st,
                        m.ipx(7.0) as i32,
                    )?;
                }
            }
        }
    }
    let style = color.stroke_width(m.line());
    let line = (&s.x[..n], &s.y[..n]);
    draw_line(chart, line, ok, style, &s.label, m, |chart, run| {
        let r = if run.len() == 1 {
            m.marker() + 1
        } else {
            m.marker()
        };
        chart.draw_series(run.iter().map(|p| Circle::new(*p, r, color.filled())))?;
        Ok(())
    })
}

impl Draw for SeriesWithErrors {
    fn title(&self) -> &str {
        &self.title
    }

    fn check(&self) -> Result<(), Fail> {
        let n = check_series(&self.series, finite)?;
        nonempty(n, "no finite (x, y) point in any series")?;
        if let Some((a, b)) = self.y_range
            && !(a.is_finite() && b.is_finite() && a < b)
        {
            return Err(Fail::Invalid(format!(
                "y_range ({a}, {b}) is not an increasing finite range"
            )));
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, m: &Metrics) -> Result<(), Fail> {
        let (mut ex, mut ey) = (Extent::default(), Extent::default());
        extend(&self.series, &mut ex, &mut ey, false);
        let xr = ex.padded(0.05);
        let yr = self.y_range.unwrap_or_else(|| ey.padded(0.08));
        let mut chart = chart_builder(area, m).build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
        let whole = |v: &f64| {
            if *v == v.round() {
                render::plain(*v)
            } else {
                String::new()
            }
        };
        let x_label: &dyn Fn(&f64) -> String = if self.x_whole { &whole } else { &plain_label };
        draw_mesh(
            &mut chart,
            m,
            (&self.x, &self.y),
            false,
            (x_label, &plain_label),
            |mesh| {
                if self.x_whole {
                    // One tick per whole number in range (at most 10), none between them.
                    let span = (xr.1.floor() - xr.0.ceil()).max(0.0) as usize + 1;
                    mesh.x_labels(span.min(10));
                }
            },
        )?;
        let mut labelled = false;
        for (i, s) in self.series.iter().enumerate() {
            labelled |= draw_error_series(&mut chart, s, m.style.color(i), m, finite, yr.0, yr.1)?;
        }
        let pts = self.series.iter().flat_map(|s| s.x.iter().zip(&s.y));
        let corner = pick_corner(self.legend, pts, xr, yr, false);
        render::draw_legend(&mut chart, m, corner, labelled)?;
        Ok(())
    }
}
