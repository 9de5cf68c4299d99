//! Categorical outcomes per condition (push / pull / pass / wrap) as stacked bars with interval
//! whiskers. Each outcome's whisker sits on its own segment: it spans
//! `below + lower ..= below + upper`, where `below` is the stacked height of the earlier outcomes,
//! so the whisker shows where that segment's top could lie.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::data::Axis;
use crate::error::Fail;
use crate::phase::{draw_class_legend, legend_width};
use crate::render::{self, Area, Draw, chart_builder, draw_mesh, font};
use crate::style::Metrics;

/// One bar: a condition and its outcome probabilities with intervals.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Condition {
    /// Tick label (e.g. "N=7, α=30°"); keep it short, long labels are shrunk or rotated.
    pub label: String,
    /// One probability per outcome, in the order of [`StackedProbabilities::outcomes`].
    pub probabilities: Vec<f64>,
    /// Lower interval bounds per outcome (NaN = no whisker), or empty for none.
    pub lower: Vec<f64>,
    /// Upper interval bounds per outcome, or empty for none.
    pub upper: Vec<f64>,
    /// Ensemble size, written above the bar when given.
    pub n: Option<usize>,
}

/// Input of [`crate::stacked_probabilities`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StackedProbabilities {
    /// Figure title.
    pub title: String,
    /// Axis under the bars (what the conditions vary, e.g. `Axis::dimensionless("condition")`).
    pub x: Axis,
    /// Probability axis (e.g. `Axis::dimensionless("probability")`).
    pub y: Axis,
    /// Outcome names, legend order = stacking order (bottom first).
    pub outcomes: Vec<String>,
    /// Bars, left to right.
    pub conditions: Vec<Condition>,
}

impl Draw for StackedProbabilities {
    fn title(&self) -> &str {
        &self.title
    }

    fn check(&self) -> Result<(), Fail> {
        if self.outcomes.is_empty() {
            return Err(Fail::Invalid("no outcome names".into()));
        }
        let k = self.outcomes.len();
        for c in &self.conditions {
            let bad = |v: &Vec<f64>, empty_ok: bool| !(v.len() == k || (empty_ok && v.is_empty()));
            if bad(&c.probabilities, false) || bad(&c.lower, true) || bad(&c.upper, true) {
                return Err(Fail::Invalid(format!(
                    "condition {:?}: probabilities/lower/upper must have one value per outcome ({k})",
                    c.label
                )));
            }
        }
        if !self
            .conditions
            .iter()
            .any(|c| c.probabilities.iter().any(|p| p.is_finite()))
        {
            return Err(Fail::Empty("no condition with a finite probability".into()));
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, m: &Metrics) -> Result<(), Fail> {
        let note = ["whisker: interval", "of each segment"];
        let lw = legend_width(&self.outcomes, &note, m);
        let (w, _) = area.dim_in_pixel();
        let (plot_area, legend_area) = area.split_horizontally(w.saturating_sub(lw));

        // Tick labels must fit their slot: shrink down to 75 %, else draw them vertically
        // ourselves. (plotters centres a rotated tick label on the tick, so half of it ends up
        // inside the plot and is clipped; see the crate README.)
        let nc = self.conditions.len().max(1);
        let slot = (plot_area.dim_in_pixel().0 as f64
            - render::y_label_area(m) as f64
            - 3.0 * m.margin() as f64)
            / nc as f64;
        let widest = |size: f64| -> Result<f64, Fail> {
            let st = font(size, m);
            let mut w = 0.0f64;
            for c in &self.conditions {
                w = w.max(plot_area.estimate_text_size(&c.label, &st)?.0 as f64);
            }
            Ok(w)
        };
        let mut tick = m.tick();
        let mut rotate = false;
        let full = widest(tick)?;
        if full > 0.95 * slot {
            tick = (tick * 0.95 * slot / full).max(0.75 * m.tick());
            if widest(tick)? > 0.95 * slot {
                tick = m.tick();
                rotate = true;
            }
        }
        let mut builder = chart_builder(&plot_area, m);
        if rotate {
            builder.x_label_area_size((full + m.axis_title() + m.px(26.0)).round() as u32);
        }
        let mut chart = builder.build_cartesian_2d(render::CategoryAxis { n: nc }, 0.0..1.1)?;
        let labels: Vec<String> = self.conditions.iter().map(|c| c.label.clone()).collect();
        let label = |v: f64| {
            if rotate {
                return String::new();
            }
            render::category(v)
                .and_then(|i| labels.get(i).cloned())
                .unwrap_or_default()
        };
        let probability = |v: &f64| {
            if *v <= 1.0 + 1e-9 {
                render::plain(*v)
            } else {
                String::new()
            }
        };
        let condition = |v: &f64| label(*v);
        draw_mesh(
            &mut chart,
            m,
            (&self.x, &self.y),
            false,
            (&condition, &probability),
            |mesh| {
                mesh.disable_x_mesh()
                    .x_labels(nc)
                    .x_label_style(font(tick, m));
            },
        )?;
        if rotate {
            // Top-to-bottom text hanging from each tick: with Rotate90 the text's left edge
            // becomes its top, so anchoring Left/Center at the tick puts it below the axis.
            let st = font(tick, m)
                .transform(FontTransform::Rotate90)
                .pos(Pos::new(HPos::Left, VPos::Center));
            let base = plot_area.get_base_pixel();
            for (i, l) in labels.iter().enumerate() {
                let (bx, by) = chart.backend_coord(&(i as f64 + 0.5, 0.0));
                let at = (bx - base.0, by - base.1 + m.ipx(8.0) as i32);
                plot_area.draw(&Text::new(l.clone(), at, st.clone()))?;
            }
        }

        let k = self.outcomes.len();
        let fg = m.style.foreground;
        for (i, c) in self.conditions.iter().enumerate() {
            let (x0, x1) = (i as f64 + 0.2, i as f64 + 0.8);
            let mut below = 0.0;
            let mut whiskers = Vec::new();
            for (j, p) in c.probabilities.iter().enumerate() {
                if !p.is_finite() || *p <= 0.0 {
                    continue;
                }
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(x0, below), (x1, below + p)],
                    m.style.color(j).filled(),
                )))?;
                let (lo, hi) = (c.lower.get(j).copied(), c.upper.get(j).copied());
                if let (Some(lo), Some(hi)) = (lo, hi)
                    && lo.is_finite()
                    && hi.is_finite()
                {
                    // Spread the whiskers across the bar so neighbouring ones do not overlap.
                    let wx = x0 + (x1 - x0) * (j as f64 + 1.0) / (k as f64 + 1.0);
                    whiskers.push((wx, below + lo, below + hi));
                }
                below += p;
            }
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x0, 0.0), (x1, below.min(1.1))],
                fg.mix(0.6).stroke_width(m.thin()),
            )))?;
            let top = whiskers.iter().map(|w| w.2).fold(below, f64::max).min(1.05);
            for (wx, lo, hi) in whiskers {
                let st = fg.stroke_width(m.thin());
                render::draw_whisker(
                    &mut chart,
                    wx,
                    lo.clamp(0.0, 1.1),
                    hi.clamp(0.0, 1.1),
                    st,
                    m.ipx(6.0) as i32,
                )?;
            }
            if let Some(n) = c.n {
                let st = font(m.annotation(), m).pos(Pos::new(HPos::Center, VPos::Bottom));
                chart.draw_series(std::iter::once(Text::new(
                    format!("n={n}"),
                    (i as f64 + 0.5, top + 0.015),
                    st,
                )))?;
            }
        }
        draw_class_legend(&legend_area, &self.outcomes, &note, m)?;
        Ok(())
    }
}
