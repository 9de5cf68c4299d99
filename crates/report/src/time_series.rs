//! y(t) lines in one panel or several stacked panels sharing the time axis (e.g. the centre-bot
//! velocity of the three gaits, one gait per panel).

use std::collections::HashMap;

use plotters::prelude::*;

use crate::data::{Axis, Corner, Series};
use crate::error::Fail;
use crate::render::{
    self, Area, Draw, Extent, chart_builder, draw_line, draw_mesh, drawable, finite, font,
    nonempty, pick_corner, plain_label,
};
use crate::style::{Metrics, Style};

/// One panel of a [`TimeSeries`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Panel {
    /// Panel title (e.g. the gait name); empty for none.
    pub title: String,
    /// The panel's y axis.
    pub y: Axis,
    /// Lines; `Series::x` is the time.
    pub lines: Vec<Series>,
    /// Legend placement.
    pub legend: Corner,
}

/// Input of [`crate::time_series`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TimeSeries {
    /// Figure title.
    pub title: String,
    /// The shared time axis (e.g. `Axis::new("time t", "s")`).
    pub x: Axis,
    /// Panels, stacked top to bottom, all over the same time range.
    pub panels: Vec<Panel>,
}

impl Draw for TimeSeries {
    fn title(&self) -> &str {
        &self.title
    }

    fn check(&self) -> Result<(), Fail> {
        if self.panels.is_empty() {
            return Err(Fail::Empty("no panel".into()));
        }
        let mut n = 0;
        for p in &self.panels {
            for l in &p.lines {
                n += drawable(&format!("line {:?}", l.label), &l.x, &l.y, finite)?;
            }
        }
        nonempty(n, "no finite point in any line")
    }

    /// Stacked panels get a taller canvas so each keeps a readable height.
    fn style(&self, style: &Style) -> Style {
        let n = self.panels.len() as u32;
        if n <= 1 {
            return style.clone();
        }
        let (w, h) = style.svg_size;
        style.clone().with_svg_size(w, (h / 2 * n + h / 6).max(h))
    }

    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, m: &Metrics) -> Result<(), Fail> {
        let mut ex = Extent::default();
        for l in self.panels.iter().flat_map(|p| &p.lines) {
            for (&x, &y) in l.x.iter().zip(&l.y) {
                if finite(x, y) {
                    ex.add(x);
                }
            }
        }
        let (x0, x1) = ex.padded(0.0);

        // The same label gets the same colour in every panel (one gait, one colour).
        let mut colours: HashMap<&str, usize> = HashMap::new();
        let mut next = 0;
        for l in self.panels.iter().flat_map(|p| &p.lines) {
            colours.entry(l.label.as_str()).or_insert_with(|| {
                next += 1;
                next - 1
            });
        }

        let panels = area.split_evenly((self.panels.len(), 1));
        let last = self.panels.len() - 1;
        for (k, (p, pa)) in self.panels.iter().zip(&panels).enumerate() {
            let mut ey = Extent::default();
            for l in &p.lines {
                for (&x, &y) in l.x.iter().zip(&l.y) {
                    if finite(x, y) {
                        ey.add(y);
                    }
                }
            }
            let (y0, y1) = ey.padded(0.08);
            let mut b = chart_builder(pa, m);
            if !p.title.is_empty() {
                b.caption(&p.title, font(m.axis_title(), m));
            }
            let mut chart = b.build_cartesian_2d(x0..x1, y0..y1)?;
            // Only the bottom panel names the shared time axis; the others keep their ticks.
            let x_axis = if k == last {
                self.x.clone()
            } else {
                Axis::default()
            };
            let y_labels = if self.panels.len() > 2 { 5 } else { 7 };
            draw_mesh(
                &mut chart,
                m,
                (&x_axis, &p.y),
                false,
                (&plain_label, &plain_label),
                |mesh| {
                    mesh.y_labels(y_labels);
                },
            )?;

            let mut labelled = false;
            for (i, l) in p.lines.iter().enumerate() {
                let ci = colours.get(l.label.as_str()).copied().unwrap_or(i);
                let style = m.style.color(ci).stroke_width(m.line());
                labelled |= draw_line(
                    &mut chart,
                    (&l.x, &l.y),
                    finite,
                    style,
                    &l.label,
                    m,
                    |_, _| Ok(()),
                )?;
            }
            let pts = p.lines.iter().flat_map(|l| l.x.iter().zip(&l.y));
            let corner = pick_corner(p.legend, pts, (x0, x1), (y0, y1), false);
            render::draw_legend(&mut chart, m, corner, labelled)?;
        }
        Ok(())
    }
}
