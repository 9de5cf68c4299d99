//! 2-D tracks in the plane (x, y in cm) at equal aspect, with walls, object outlines and chain
//! snapshots (bot centres joined by the chain, a circle of the bot diameter at each centre).

use plotters::prelude::*;

use crate::data::{Axis, Corner, Series};
use crate::error::Fail;
use crate::render::{
    self, Area, Draw, Extent, chart_builder, draw_line, draw_mesh, drawable, finite, nonempty,
    pick_corner, plain_label, runs,
};
use crate::style::Metrics;

/// One picture of a chain: the bot centres in chain order and the bot diameter.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ChainSnapshot {
    /// Legend entry, e.g. "t = 2 s"; empty = not in the legend.
    pub label: String,
    /// Bot centre x, in chain order.
    pub x: Vec<f64>,
    /// Bot centre y.
    pub y: Vec<f64>,
    /// Bot diameter d (same unit as x, y); circles are drawn in data units.
    pub diameter: f64,
}

/// Input of [`crate::trajectories`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectories {
    /// Figure title.
    pub title: String,
    /// x axis (e.g. `Axis::new("x", "cm")`).
    pub x: Axis,
    /// y axis; drawn at the same scale as x.
    pub y: Axis,
    /// The tracks, one colour each; the start of each is marked with a dot.
    pub tracks: Vec<Series>,
    /// Walls: straight segments and arcs, each given as a polyline (see [`arc_polyline`]).
    pub walls: Vec<Vec<(f64, f64)>>,
    /// Closed outlines of objects (discs, ellipses, ...), filled light grey.
    pub objects: Vec<Vec<(f64, f64)>>,
    /// Chain snapshots, coloured from light to dark in the given (time) order.
    pub snapshots: Vec<ChainSnapshot>,
    /// Legend placement.
    pub legend: Corner,
}

/// A circular arc as a polyline (angles in degrees, counter-clockwise from +x), so walls given
/// as `arc = { center, radius, start, sweep }` in a scene can be drawn like segments.
pub fn arc_polyline(
    center: (f64, f64),
    radius: f64,
    start_deg: f64,
    sweep_deg: f64,
    segments: usize,
) -> Vec<(f64, f64)> {
    let n = segments.max(2);
    (0..=n)
        .map(|i| {
            let a = (start_deg + sweep_deg * i as f64 / n as f64).to_radians();
            (center.0 + radius * a.cos(), center.1 + radius * a.sin())
        })
        .collect()
}

/// Circle of radius `r` as a closed polygon in data coordinates (plotters' `Circle` has a pixel
/// radius, which would not be the bot size).
fn circle(cx: f64, cy: f64, r: f64) -> Vec<(f64, f64)> {
    arc_polyline((cx, cy), r, 0.0, 360.0, 36)
}

impl Trajectories {
    fn extent(&self) -> (Extent, Extent) {
        let (mut ex, mut ey) = (Extent::default(), Extent::default());
        for t in &self.tracks {
            for (&x, &y) in t.x.iter().zip(&t.y) {
                if finite(x, y) {
                    ex.add(x);
                    ey.add(y);
                }
            }
        }
        for s in &self.snapshots {
            let r = if s.diameter.is_finite() {
                s.diameter.abs() / 2.0
            } else {
                0.0
            };
            for (&x, &y) in s.x.iter().zip(&s.y) {
                if finite(x, y) {
                    ex.add(x - r);
                    ex.add(x + r);
                    ey.add(y - r);
                    ey.add(y + r);
                }
            }
        }
        for p in self.walls.iter().chain(&self.objects).flatten() {
            if finite(p.0, p.1) {
                ex.add(p.0);
                ey.add(p.1);
            }
        }
        (ex, ey)
    }
}

impl Draw for Trajectories {
    fn title(&self) -> &str {
        &self.title
    }

    fn check(&self) -> Result<(), Fail> {
        let mut n = 0;
        for t in &self.tracks {
            n += drawable(&format!("track {:?}", t.label), &t.x, &t.y, finite)?;
        }
        for s in &self.snapshots {
            n += drawable(&format!("snapshot {:?}", s.label), &s.x, &s.y, finite)?;
        }
        nonempty(n, "no finite point in any track or chain snapshot")
    }

    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, m: &Metrics) -> Result<(), Fail> {
        let (ex, ey) = self.extent();
        let (mut x0, mut x1) = ex.padded(0.05);
        let (mut y0, mut y1) = ey.padded(0.05);

        // Equal aspect: the plot area's pixel size follows from the label areas and margins set
        // in `chart_builder`; widen the data range along the axis that has room to spare.
        let (w, h) = area.dim_in_pixel();
        let pw = w as f64 - 3.0 * m.margin() as f64 - render::y_label_area(m) as f64;
        let ph = h as f64 - 2.0 * m.margin() as f64 - render::x_label_area(m) as f64;
        if pw > 1.0 && ph > 1.0 {
            let (dx, dy) = (x1 - x0, y1 - y0);
            let target = pw / ph;
            if dx / dy < target {
                let grow = (dy * target - dx) / 2.0;
                x0 -= grow;
                x1 += grow;
            } else {
                let grow = (dx / target - dy) / 2.0;
                y0 -= grow;
                y1 += grow;
            }
        }

        let mut chart = chart_builder(area, m).build_cartesian_2d(x0..x1, y0..y1)?;
        draw_mesh(
            &mut chart,
            m,
            (&self.x, &self.y),
            false,
            (&plain_label, &plain_label),
            |_| {},
        )?;

        let fg = m.style.foreground;
        for obj in &self.objects {
            let pts: Vec<_> = obj.iter().copied().filter(|p| finite(p.0, p.1)).collect();
            if pts.len() >= 3 {
                chart.draw_series(std::iter::once(Polygon::new(
                    pts.clone(),
                    RGBColor(200, 200, 200).mix(0.7).filled(),
                )))?;
                let mut closed = pts;
                closed.push(closed[0]);
                chart.draw_series(std::iter::once(PathElement::new(
                    closed,
                    fg.stroke_width(m.thin()),
                )))?;
            }
        }
        for wall in &self.walls {
            let xs: Vec<f64> = wall.iter().map(|p| p.0).collect();
            let ys: Vec<f64> = wall.iter().map(|p| p.1).collect();
            for run in runs(&xs, &ys, finite) {
                chart.draw_series(std::iter::once(PathElement::new(
                    run,
                    fg.stroke_width(m.ipx(3.0)),
                )))?;
            }
        }

        let mut labelled = false;
        for (i, t) in self.tracks.iter().enumerate() {
            let style = m.style.color(i).stroke_width(m.line());
            let line = (&t.x[..], &t.y[..]);
            labelled |= draw_line(&mut chart, line, finite, style, &t.label, m, |_, _| Ok(()))?;
            if let Some((x, y)) = t.x.iter().zip(&t.y).find(|(a, b)| finite(**a, **b)) {
                chart.draw_series(std::iter::once(Circle::new(
                    (*x, *y),
                    m.marker() + 1,
                    m.style.color(i).filled(),
                )))?;
            }
        }

        let ns = self.snapshots.len();
        for (k, s) in self.snapshots.iter().enumerate() {
            // Light to dark in time order, so the sequence reads without a legend.
            let h = if ns > 1 {
                0.75 * (1.0 - k as f64 / (ns - 1) as f64)
            } else {
                0.0
            };
            let c = ViridisRGB.get_color(h as f32);
            let r = if s.diameter.is_finite() {
                s.diameter.abs() / 2.0
            } else {
                0.0
            };
            for (&x, &y) in s.x.iter().zip(&s.y) {
                if finite(x, y) && r > 0.0 {
                    chart.draw_series(std::iter::once(Polygon::new(
                        circle(x, y, r),
                        c.mix(0.25).filled(),
                    )))?;
                    chart.draw_series(std::iter::once(PathElement::new(
                        circle(x, y, r),
                        c.stroke_width(m.thin()),
                    )))?;
                }
            }
            let style = c.stroke_width(m.line());
            let line = (&s.x[..], &s.y[..]);
            labelled |= draw_line(&mut chart, line, finite, style, &s.label, m, |_, _| Ok(()))?;
        }

        let pts = self
            .tracks
            .iter()
            .flat_map(|t| t.x.iter().zip(&t.y))
            .chain(self.snapshots.iter().flat_map(|s| s.x.iter().zip(&s.y)));
        let pos = pick_corner(self.legend, pts, (x0, x1), (y0, y1), false);
        render::draw_legend(&mut chart, m, pos, labelled)?;
        Ok(())
    }
}
