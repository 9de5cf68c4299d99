//! Phase diagram over a grid of two parameters (theta_c, alpha_s) where each cell shows the whole
//! class distribution, not only the dominant class: the cell is one bar stacked from the class
//! probabilities (bottom to top, in class order), with the dominant probability written on it.
//! A diagram whose every cell holds one class is drawn as a map of classes, without numbers.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::data::Axis;
use crate::error::Fail;
use crate::render::{self, Area, Draw, chart_builder, draw_mesh, font};
use crate::style::Metrics;

/// One grid cell: its coordinates and the probability of each class.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PhaseCell {
    /// x coordinate (e.g. theta_c in degrees).
    pub x: f64,
    /// y coordinate (e.g. alpha_s in degrees).
    pub y: f64,
    /// One probability per class, in the order of [`PhaseDiagram::classes`]. Normalised by their
    /// sum when drawn; a cell with a NaN or an all-zero vector is drawn as "no data".
    pub probabilities: Vec<f64>,
}

/// Input of [`crate::phase_diagram`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PhaseDiagram {
    /// Figure title (say the ensemble size here, e.g. "... (1000 runs per cell)").
    pub title: String,
    /// x axis.
    pub x: Axis,
    /// y axis.
    pub y: Axis,
    /// Class names (e.g. the three gaits), shown in the legend.
    pub classes: Vec<String>,
    /// Cells; the grid is the set of distinct x and distinct y values, which need not be evenly
    /// spaced. Missing cells are left blank.
    pub cells: Vec<PhaseCell>,
}

/// Distinct sorted values (within a relative 1e-9), so 30.000000001 and 30 share a column.
pub(crate) fn distinct(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    v.sort_by(|a, b| a.total_cmp(b));
    v.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0));
    v
}

fn index_of(values: &[f64], x: f64) -> Option<usize> {
    values
        .iter()
        .position(|v| (v - x).abs() <= 1e-9 * v.abs().max(x.abs()).max(1.0))
}

/// Rough text width in pixels (DejaVu Sans averages ~0.6 em per character), for layout
/// decisions made before drawing.
pub(crate) fn text_width(text: &str, size: f64) -> f64 {
    0.6 * size * text.chars().count() as f64
}

/// Legend of colour classes in a side panel: a filled box and the name per class, then an
/// optional note line (how to read the cells).
pub(crate) fn draw_class_legend<DB: DrawingBackend>(
    area: &Area<DB>,
    classes: &[String],
    note: &[&str],
    m: &Metrics,
) -> Result<(), Fail> {
    let (_, h) = area.dim_in_pixel();
    let line = (m.legend() * 1.7) as i32;
    let bx = m.ipx(8.0) as i32;
    let n = classes.len() as i32;
    let top = (h as i32 / 2 - (n * line) / 2).max(0);
    let style = font(m.legend(), m).pos(Pos::new(HPos::Left, VPos::Center));
    for (k, c) in classes.iter().enumerate() {
        let y = top + k as i32 * line;
        let x = m.ipx(6.0) as i32;
        area.draw(&Rectangle::new(
            [(x, y - bx), (x + 2 * bx, y + bx)],
            m.style.color(k).filled(),
        ))?;
        area.draw(&Text::new(c.clone(), (x + 3 * bx, y), style.clone()))?;
    }
    let small = font(m.annotation(), m).pos(Pos::new(HPos::Left, VPos::Center));
    for (j, t) in note.iter().enumerate() {
        let y = top + n * line + (j as i32) * (m.annotation() * 1.4) as i32 + line / 2;
        area.draw(&Text::new(
            t.to_string(),
            (m.ipx(6.0) as i32, y),
            small.clone(),
        ))?;
    }
    Ok(())
}

/// Width of a side legend for these entries.
pub(crate) fn legend_width(classes: &[String], note: &[&str], m: &Metrics) -> u32 {
    let names = classes
        .iter()
        .map(|c| text_width(c, m.legend()) + m.px(40.0))
        .fold(0.0, f64::max);
    let notes = note
        .iter()
        .map(|t| text_width(t, m.annotation()) + m.px(14.0))
        .fold(0.0, f64::max);
    names.max(notes).max(m.px(90.0)).round() as u32
}

impl Draw for PhaseDiagram {
    fn title(&self) -> &str {
        &self.title
    }

    fn check(&self) -> Result<(), Fail> {
        if self.classes.is_empty() {
            return Err(Fail::Invalid("no class names".into()));
        }
        for c in &self.cells {
            if c.probabilities.len() != self.classes.len() {
                return Err(Fail::Invalid(format!(
                    "cell ({}, {}) has {} probabilities for {} classes",
                    c.x,
                    c.y,
                    c.probabilities.len(),
                    self.classes.len()
                )));
            }
        }
        if !self
            .cells
            .iter()
            .any(|c| c.x.is_finite() && c.y.is_finite())
        {
            return Err(Fail::Empty("no cell with finite coordinates".into()));
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, m: &Metrics) -> Result<(), Fail> {
        let xs = distinct(self.cells.iter().map(|c| c.x));
        let ys = distinct(self.cells.iter().map(|c| c.y));
        let note = ["bar: class probabilities", "number: P(dominant class)"];
        let lw = legend_width(&self.classes, &note, m);
        let (w, _) = area.dim_in_pixel();
        let (plot_area, legend_area) = area.split_horizontally(w.saturating_sub(lw));

        let (nx, ny) = (xs.len() as f64, ys.len() as f64);
        let mut chart = chart_builder(&plot_area, m).build_cartesian_2d(
            render::CategoryAxis { n: xs.len() },
            render::CategoryAxis { n: ys.len() },
        )?;
        let label = |vals: &[f64], v: f64| {
            render::category(v)
                .and_then(|i| vals.get(i))
                .map(|x| render::plain(*x))
                .unwrap_or_default()
        };
        let (x_label, y_label) = (|v: &f64| label(&xs, *v), |v: &f64| label(&ys, *v));
        let axes = (&self.x, &self.y);
        draw_mesh(&mut chart, m, axes, false, (&x_label, &y_label), |mesh| {
            mesh.disable_mesh().x_labels(xs.len()).y_labels(ys.len());
        })?;

        let (pw, ph) = chart.plotting_area().dim_in_pixel();
        let cell_px = (pw as f64 / nx, ph as f64 / ny);
        let text_size = m.annotation().min(cell_px.1 * 0.35);
        // A map of classes (every cell one class, as a design search's conclusions) has no
        // proportions to read: no numbers, and a legend note that says so.
        let one_class = self
            .cells
            .iter()
            .all(|c| c.probabilities.iter().filter(|p| **p > 0.0).count() == 1);
        let show_text =
            !one_class && text_width("0.00", text_size) < 0.8 * cell_px.0 && text_size >= m.px(7.0);
        let pad = 0.04;
        for c in &self.cells {
            let (Some(i), Some(j)) = (index_of(&xs, c.x), index_of(&ys, c.y)) else {
                continue;
            };
            let (x0, y0) = (i as f64 + pad, j as f64 + pad);
            let (x1, y1) = (i as f64 + 1.0 - pad, j as f64 + 1.0 - pad);
            let sum: f64 = c.probabilities.iter().sum();
            let valid = sum.is_finite() && sum > 0.0 && c.probabilities.iter().all(|p| *p >= 0.0);
            if !valid {
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(x0, y0), (x1, y1)],
                    RGBColor(235, 235, 235).filled(),
                )))?;
                if show_text {
                    let st = font(text_size, m).pos(Pos::new(HPos::Center, VPos::Center));
                    let at = (i as f64 + 0.5, j as f64 + 0.5);
                    chart.draw_series(std::iter::once(Text::new("n/a".to_string(), at, st)))?;
                }
                continue;
            }
            let mut y = y0;
            for (k, p) in c.probabilities.iter().enumerate() {
                let h = (y1 - y0) * p / sum;
                if h > 0.0 {
                    chart.draw_series(std::iter::once(Rectangle::new(
                        [(x0, y), (x1, y + h)],
                        m.style.color(k).filled(),
                    )))?;
                }
                y += h;
            }
            if show_text {
                let best = c.probabilities.iter().copied().fold(0.0, f64::max) / sum;
                let t = format!("{best:.2}");
                // A white tag behind the number keeps it legible on any class colour.
                let tw = (text_width(&t, text_size) + m.px(6.0)) / cell_px.0;
                let th = (text_size * 1.25) / cell_px.1;
                let (cx, cy) = (i as f64 + 0.5, j as f64 + 0.5);
                chart.draw_series(std::iter::once(Rectangle::new(
                    [
                        (cx - tw / 2.0, cy - th / 2.0),
                        (cx + tw / 2.0, cy + th / 2.0),
                    ],
                    m.style.background.mix(0.85).filled(),
                )))?;
                let st = font(text_size, m).pos(Pos::new(HPos::Center, VPos::Center));
                chart.draw_series(std::iter::once(Text::new(t, (cx, cy), st)))?;
            }
        }
        // The number line of the legend only where numbers were drawn (cells too small for them
        // show the bars alone).
        let shown: &[&str] = if one_class {
            &["cell: its one class"]
        } else if show_text {
            &note[..]
        } else {
            &note[..1]
        };
        draw_class_legend(&legend_area, &self.classes, shown, m)?;
        Ok(())
    }
}
