//! Work-precision diagram (DiffEqDevTools style): error against wall time, both logarithmic, one
//! curve per method with each point labelled by its dt, and a horizontal band for the Monte Carlo
//! error floor so no method appears more accurate than the sampling noise allows.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::data::{Axis, Corner};
use crate::error::Fail;
use crate::render::{
    self, Area, Draw, Extent, decades, draw_line, drawable, font, loglog_chart, nonempty,
    pick_corner, positive, same_len,
};
use crate::style::Metrics;

/// One method's curve.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WorkCurve {
    /// Method name (legend).
    pub label: String,
    /// Wall time per point (e.g. median of repeats), > 0.
    pub time: Vec<f64>,
    /// Error per point, > 0.
    pub error: Vec<f64>,
    /// Text next to each point (e.g. "dt=1e-3"); empty, or one per point.
    pub point_labels: Vec<String>,
}

/// The Monte Carlo error floor, drawn as a band across the whole time axis.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ErrorFloor {
    /// Text in the band (e.g. "Monte Carlo floor (1000 runs)").
    pub label: String,
    /// Lower edge (> 0).
    pub lower: f64,
    /// Upper edge.
    pub upper: f64,
}

/// Input of [`crate::work_precision`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WorkPrecision {
    /// Figure title.
    pub title: String,
    /// Time axis (e.g. `Axis::new("wall time", "s")`).
    pub x: Axis,
    /// Error axis (e.g. `Axis::new("error of ⟨x²⟩", "cm²")`).
    pub y: Axis,
    /// Curves, one per method.
    pub curves: Vec<WorkCurve>,
    /// Optional error floor.
    pub floor: Option<ErrorFloor>,
    /// Legend placement.
    pub legend: Corner,
}

impl Draw for WorkPrecision {
    fn title(&self) -> &str {
        &self.title
    }

    fn check(&self) -> Result<(), Fail> {
        let mut n = 0;
        for c in &self.curves {
            n += drawable(&format!("curve {:?}", c.label), &c.time, &c.error, positive)?;
            if !c.point_labels.is_empty() {
                same_len(
                    &format!("curve {:?} (point labels)", c.label),
                    c.time.len(),
                    c.point_labels.len(),
                )?;
            }
        }
        nonempty(n, "no positive finite (time, error) point in any curve")
    }

    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, m: &Metrics) -> Result<(), Fail> {
        let (mut ex, mut ey) = (Extent::default(), Extent::default());
        for c in &self.curves {
            for (&t, &e) in c.time.iter().zip(&c.error) {
                if positive(t, e) {
                    ex.add(t);
                    ey.add(e);
                }
            }
        }
        if let Some(f) = &self.floor {
            ey.add_positive(f.lower);
            ey.add_positive(f.upper);
        }
        // Extra room on the right for the dt labels of the slowest points.
        let xr = ex.padded_log(0.04);
        let xr = (xr.0, xr.1 * 10f64.powf(0.1 * (xr.1 / xr.0).log10()));
        let yr = ey.padded_log(0.06);
        let dx = decades(xr);
        let mut chart = loglog_chart(area, m, xr, yr, (&self.x, &self.y))?;

        if let Some(f) = &self.floor {
            let lo = if f.lower > 0.0 {
                f.lower.max(yr.0)
            } else {
                yr.0
            };
            let hi = f.upper.min(yr.1);
            if hi > lo {
                let grey = RGBColor(120, 120, 120);
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(xr.0, lo), (xr.1, hi)],
                    grey.mix(0.22).filled(),
                )))?;
                if !f.label.is_empty() {
                    let st = font(m.annotation(), m)
                        .color(&RGBColor(60, 60, 60))
                        .pos(Pos::new(HPos::Left, VPos::Center));
                    let at = (xr.0 * 10f64.powf(0.02 * dx), (lo * hi).sqrt());
                    chart.draw_series(std::iter::once(Text::new(f.label.clone(), at, st)))?;
                }
            }
        }

        let mut labelled = false;
        let r = m.marker() as i32 + 1;
        for (i, c) in self.curves.iter().enumerate() {
            let color = m.style.color(i);
            let style = color.stroke_width(m.line());
            labelled |= draw_line(
                &mut chart,
                (&c.time, &c.error),
                positive,
                style,
                &c.label,
                m,
                |chart, run| {
                    // Methods differ by marker shape as well as colour.
                    match i % 3 {
                        0 => {
                            chart.draw_series(
                                run.iter().map(|p| Circle::new(*p, r, color.filled())),
                            )?;
                        }
                        1 => {
                            chart.draw_series(
                                run.iter()
                                    .map(|p| TriangleMarker::new(*p, r + 1, color.filled())),
                            )?;
                        }
                        _ => {
                            chart.draw_series(run.iter().map(|p| {
                                EmptyElement::at(*p)
                                    + Rectangle::new([(-r, -r), (r, r)], color.filled())
                            }))?;
                        }
                    }
                    Ok(())
                },
            )?;
            // dt labels where the curve is not: error falls with time, so the segments leave
            // each point towards the lower right and arrive from the upper left. Even curves label
            // upper right, odd curves lower left, so two close curves do not print on each other.
            let (pos, off) = if i % 2 == 0 {
                (Pos::new(HPos::Left, VPos::Bottom), (r + 2, -(r + 1)))
            } else {
                (Pos::new(HPos::Right, VPos::Top), (-(r + 2), r + 1))
            };
            let st = font(m.annotation(), m).color(&color).pos(pos);
            for ((&t, &e), l) in c.time.iter().zip(&c.error).zip(&c.point_labels) {
                if positive(t, e) && !l.is_empty() {
                    chart.draw_series(std::iter::once(
                        EmptyElement::at((t, e)) + Text::new(l.clone(), off, st.clone()),
                    ))?;
                }
            }
        }
        let pts = self.curves.iter().flat_map(|c| c.time.iter().zip(&c.error));
        let corner = pick_corner(self.legend, pts, xr, yr, true);
        render::draw_legend(&mut chart, m, corner, labelled)?;
        Ok(())
    }
}
