//! Figures for the link-bot reports, on plotters, independent of the rest of linkbots.
//!
//! Callers pass plain data (columns as `Vec<f64>`, labels, axis titles with units); [`render`]
//! writes `NAME.png` and `NAME.svg` into a directory and returns their paths. The crate
//! knows nothing of scenes, ensembles or analysis tables, so it can be wired to any of them and
//! tested with synthetic data.
//!
//! - One [`Style`] for every figure (Okabe-Ito colours, font sizes, line widths, canvas sizes).
//! - Text is drawn with DejaVu Sans compiled into the binary (the `dejavu` crate) and registered
//!   with plotters' ab_glyph backend at first use: no fontconfig, no system fonts needed.
//! - Files are written atomically (`.partial` then rename): an interrupted pipeline never leaves
//!   a truncated figure that looks finished.
//! - Bad data never panics: NaN / infinite points are skipped (lines break there), entirely empty
//!   input is an [`ErrorKind::EmptyData`] error naming the output file.
//!
//! ```no_run
//! use linkbots_report::{Axis, ErrorSeries, Plot, SeriesWithErrors, Style, render};
//! let fig = SeriesWithErrors {
//!     title: "Channel speed".into(),
//!     x: Axis::new("spring angle α_s", "deg"),
//!     y: Axis::new("speed along the channel", "cm/s"),
//!     series: vec![ErrorSeries::symmetric("N = 7", vec![10.0, 20.0], vec![1.2, 1.9], &[0.1, 0.2])],
//!     ..Default::default()
//! };
//! let files = render(&Plot::SeriesWithErrors(fig), &Style::default(), "reports/fig3b".as_ref(), "speed")?;
//! # Ok::<(), linkbots_report::ReportError>(())
//! ```

mod contact_sheet;
mod data;
mod error;
mod errors;
mod msd;
mod phase;
mod render;
mod stacked;
mod style;
mod time_series;
mod trajectories;
mod work_precision;

#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};

pub use contact_sheet::ContactSheet;
pub use data::{Axis, Corner, ErrorSeries, IntervalStyle, Series};
pub use error::{ErrorKind, ReportError};
pub use errors::SeriesWithErrors;
pub use msd::LogLogMsd;
pub use phase::{PhaseCell, PhaseDiagram};
pub use stacked::{Condition, StackedProbabilities};
pub use style::{FONT_FAMILY, OKABE_ITO, Style};
pub use time_series::{Panel, TimeSeries};
pub use trajectories::{ChainSnapshot, Trajectories, arc_polyline};
pub use work_precision::{ErrorFloor, WorkCurve, WorkPrecision};

/// Every kind of figure this crate draws, as data. A caller builds one of these and hands it to
/// [`render`]; tests compare the value instead of pixels.
#[derive(Debug, Clone, PartialEq)]
pub enum Plot {
    /// 2-D tracks at equal aspect with walls, objects and chain snapshots (paper Fig 2A, 2B, 3).
    Trajectories(Trajectories),
    /// One run's contact sheet: the plane beside the signals a classifier reads.
    ContactSheet(ContactSheet),
    /// y(t) lines in one or several stacked panels sharing the time axis (Fig 2A speed, 2C ii).
    TimeSeries(TimeSeries),
    /// MSD against lag on log-log axes with error bars, guides and an optional analytic curve.
    LogLogMsd(LogLogMsd),
    /// y against x with error bars or interval bands, several series (Fig 3A, 3B).
    SeriesWithErrors(SeriesWithErrors),
    /// Class probabilities over a 2-parameter grid, one stacked bar per cell (Fig 2C iii).
    PhaseDiagram(PhaseDiagram),
    /// Error against wall time (log-log) per method, points labelled by dt, Monte Carlo floor.
    WorkPrecision(WorkPrecision),
    /// Outcome probabilities per condition as stacked bars with interval whiskers (Fig 3C, 4A).
    StackedProbabilities(StackedProbabilities),
}

impl Plot {
    /// The figure's title.
    pub fn title(&self) -> &str {
        match self {
            Plot::Trajectories(f) => &f.title,
            Plot::ContactSheet(f) => &f.title,
            Plot::TimeSeries(f) => &f.title,
            Plot::LogLogMsd(f) => &f.title,
            Plot::SeriesWithErrors(f) => &f.title,
            Plot::PhaseDiagram(f) => &f.title,
            Plot::WorkPrecision(f) => &f.title,
            Plot::StackedProbabilities(f) => &f.title,
        }
    }
}

/// Writes `dir/name.png` and `dir/name.svg` of any figure and returns their paths: the one entry
/// point, so every figure goes through the same checks, font setup and atomic writes.
pub fn render(
    plot: &Plot,
    style: &Style,
    dir: &Path,
    name: &str,
) -> Result<Vec<PathBuf>, ReportError> {
    match plot {
        Plot::Trajectories(f) => render::write_figure(f, style, dir, name),
        Plot::ContactSheet(f) => render::write_figure(f, style, dir, name),
        Plot::TimeSeries(f) => render::write_figure(f, style, dir, name),
        Plot::LogLogMsd(f) => render::write_figure(f, style, dir, name),
        Plot::SeriesWithErrors(f) => render::write_figure(f, style, dir, name),
        Plot::PhaseDiagram(f) => render::write_figure(f, style, dir, name),
        Plot::WorkPrecision(f) => render::write_figure(f, style, dir, name),
        Plot::StackedProbabilities(f) => render::write_figure(f, style, dir, name),
    }
}

/// Registers the embedded DejaVu Sans with plotters, once per process, for crates that draw
/// with plotters themselves (the movie frames of `linkbots-movie`), so their text needs no system
/// fonts either.
pub fn ensure_font() -> Result<(), String> {
    render::ensure_font().map_err(|e| format!("registering the embedded font: {e:?}"))
}
