//! Mean squared displacement against lag time on log-log axes, with slope-2 (ballistic) and
//! slope-1 (diffusive) guides and an optional analytic curve (e.g. the active Brownian particle
//! MSD with the fitted v0, D_r, D_t).

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::data::{Axis, Corner, ErrorSeries, Series};
use crate::error::Fail;
use crate::errors::{check_series, draw_error_series, extend};
use crate::render::{
    self, Area, Draw, Extent, decades, font, line_glyph, loglog_chart, nonempty, pick_corner,
    positive, runs, same_len,
};
use crate::style::Metrics;

/// Input of [`crate::loglog_msd`].
#[derive(Debug, Clone, PartialEq)]
pub struct LogLogMsd {
    /// Figure title.
    pub title: String,
    /// Lag axis (e.g. `Axis::new("lag time τ", "s")`).
    pub x: Axis,
    /// MSD axis (e.g. `Axis::new("MSD ⟨Δr²⟩", "cm²")`).
    pub y: Axis,
    /// Measured MSDs with their errors; points <= 0 cannot be shown on log axes and are skipped.
    pub series: Vec<ErrorSeries>,
    /// Optional analytic curve, drawn dashed in black.
    pub analytic: Option<Series>,
    /// Draw the slope-2 guide at short lags and the slope-1 guide at long lags, anchored at 0.4 x
    /// the first series' first and last points so they run parallel to the data without hiding it.
    pub guides: bool,
    /// Legend placement.
    pub legend: Corner,
}

impl Default for LogLogMsd {
    fn default() -> Self {
        Self {
            title: String::new(),
            x: Axis::default(),
            y: Axis::default(),
            series: Vec::new(),
            analytic: None,
            guides: true,
            legend: Corner::Auto,
        }
    }
}

/// A guide y = a x^k drawn over `(x0, x1)`.
struct Guide {
    k: f64,
    a: f64,
    x0: f64,
    x1: f64,
}

impl LogLogMsd {
    /// The guides, anchored at the first series that has >= 2 positive points: slope 2 over the
    /// first 40 % of its lag decades, slope 1 over the last 40 %, both at 0.4 x the data.
    fn guides(&self) -> Vec<Guide> {
        if !self.guides {
            return Vec::new();
        }
        let Some(pts) = self
            .series
            .iter()
            .map(|s| {
                s.x.iter()
                    .zip(&s.y)
                    .filter(|(a, b)| positive(**a, **b))
                    .map(|(a, b)| (*a, *b))
                    .collect::<Vec<_>>()
            })
            .find(|p| p.len() >= 2)
        else {
            return Vec::new();
        };
        let (Some(&first), Some(&last)) = (
            pts.iter().min_by(|a, b| a.0.total_cmp(&b.0)),
            pts.iter().max_by(|a, b| a.0.total_cmp(&b.0)),
        ) else {
            return Vec::new();
        };
        let span = (last.0 / first.0).log10();
        if span.is_nan() || span <= 0.0 {
            return Vec::new();
        }
        let f = 10f64.powf(0.4 * span);
        vec![
            Guide {
                k: 2.0,
                a: 0.4 * first.1 / first.0.powi(2),
                x0: first.0,
                x1: first.0 * f,
            },
            Guide {
                k: 1.0,
                a: 0.4 * last.1 / last.0,
                x0: last.0 / f,
                x1: last.0,
            },
        ]
    }
}

impl Draw for LogLogMsd {
    fn title(&self) -> &str {
        &self.title
    }

    fn check(&self) -> Result<(), Fail> {
        let n = check_series(&self.series, positive)?;
        if let Some(a) = &self.analytic {
            same_len("analytic curve", a.x.len(), a.y.len())?;
        }
        nonempty(n, "no positive finite (lag, MSD) point in any series")
    }

    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, m: &Metrics) -> Result<(), Fail> {
        let (mut ex, mut ey) = (Extent::default(), Extent::default());
        extend(&self.series, &mut ex, &mut ey, true);
        let guides = self.guides();
        for g in &guides {
            for x in [g.x0, g.x1] {
                ey.add_positive(g.a * x.powf(g.k));
            }
        }
        if let Some(a) = &self.analytic {
            // The analytic curve may extend past the data in x; keep y within its x range only.
            for (&x, &y) in a.x.iter().zip(&a.y) {
                if positive(x, y) && x >= ex.lo && x <= ex.hi {
                    ey.add(y);
                }
            }
        }
        let xr = ex.padded_log(0.04);
        let yr = ey.padded_log(0.06);
        let dy = decades(yr);
        let mut chart = loglog_chart(area, m, xr, yr, (&self.x, &self.y))?;

        let fg = m.style.foreground;
        let mut labelled = false;
        if let Some(a) = &self.analytic {
            let inside =
                |x: f64, y: f64| positive(x, y) && x >= xr.0 && x <= xr.1 && y >= yr.0 && y <= yr.1;
            let style = fg.stroke_width(m.thin());
            let mut first = true;
            for run in runs(&a.x, &a.y, inside) {
                let anno =
                    chart.draw_series(DashedLineSeries::new(run, m.ipx(6.0), m.ipx(4.0), style))?;
                if first && !a.label.is_empty() {
                    anno.label(a.label.clone()).legend(line_glyph(style, m));
                    labelled = true;
                }
                first = false;
            }
        }
        for (i, s) in self.series.iter().enumerate() {
            labelled |=
                draw_error_series(&mut chart, s, m.style.color(i), m, positive, yr.0, yr.1)?;
        }
        let grey = RGBColor(90, 90, 90);
        for g in &guides {
            let pts: Vec<(f64, f64)> = (0..=16)
                .map(|j| g.x0 * (g.x1 / g.x0).powf(j as f64 / 16.0))
                .map(|x| (x, g.a * x.powf(g.k)))
                .collect();
            let mid = pts[pts.len() / 2];
            chart.draw_series(DashedLineSeries::new(
                pts,
                m.ipx(4.0),
                m.ipx(4.0),
                grey.stroke_width(m.thin()),
            ))?;
            let text = if g.k == 2.0 { "slope 2" } else { "slope 1" };
            let style = font(m.annotation(), m)
                .color(&grey)
                .pos(Pos::new(HPos::Left, VPos::Top));
            // Under the guide's midpoint: the guide rises to the right, so text hanging from
            // there to the right stays clear of it (and of the data, which lies above).
            let at = (mid.0, mid.1 * 10f64.powf(-0.02 * dy));
            chart.draw_series(std::iter::once(Text::new(text.to_string(), at, style)))?;
        }
        let pts = self.series.iter().flat_map(|s| s.x.iter().zip(&s.y));
        let corner = pick_corner(self.legend, pts, xr, yr, true);
        render::draw_legend(&mut chart, m, corner, labelled)?;
        Ok(())
    }
}
