//! A contact sheet of one run: the chain in the plane (tracks, snapshots, walls, objects) beside
//! the signals a classifier reads from it, stacked over time. It is what a person labels a run
//! from (`linkbots inspect`), so it shows the run and never a classifier's verdict.

use plotters::prelude::*;

use crate::error::Fail;
use crate::render::{Area, Draw};
use crate::style::{Metrics, Style};
use crate::time_series::TimeSeries;
use crate::trajectories::Trajectories;

/// Input of [`crate::contact_sheet`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ContactSheet {
    /// Sheet title (which run: sweep, point, seed).
    pub title: String,
    /// The plane, on the left.
    pub plane: Trajectories,
    /// The signals, on the right, one panel each.
    pub signals: TimeSeries,
}

impl Draw for ContactSheet {
    fn title(&self) -> &str {
        &self.title
    }

    fn check(&self) -> Result<(), Fail> {
        self.plane.check()?;
        self.signals.check()
    }

    fn style(&self, style: &Style) -> Style {
        let right = self.signals.style(style).svg_size;
        let (w, h) = style.svg_size;
        style.clone().with_svg_size(w + right.0, h.max(right.1))
    }

    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, m: &Metrics) -> Result<(), Fail> {
        let (w, _) = area.dim_in_pixel();
        let (left, right) = area.split_horizontally(w / 2);
        self.plane.draw_titled(&left, m)?;
        self.signals.draw_titled(&right, m)
    }
}
