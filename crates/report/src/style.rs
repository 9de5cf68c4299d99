//! One house style for every figure, so a report reads as one document.
//!
//! Sizes are given for the SVG canvas (CSS pixels); the PNG is drawn with the same layout scaled
//! by `png_size.0 / svg_size.0`, so both files look the same and the PNG is sharp enough for a
//! slide (1200 x 900 px by default).

use plotters::style::RGBColor;

/// Okabe-Ito colour-blind-safe palette (Okabe & Ito 2008), reordered so the first colours have
/// the most contrast on white: blue, vermillion, bluish green, orange, reddish purple, sky blue,
/// black, yellow. Yellow is last because thin yellow lines are hard to see on white.
pub const OKABE_ITO: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(230, 159, 0),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(240, 228, 66),
];

/// The font family the embedded DejaVu Sans is registered under (see [`crate::font`]).
pub const FONT_FAMILY: &str = "DejaVu Sans";

/// Sizes, colours and canvas sizes shared by every figure.
#[derive(Debug, Clone)]
pub struct Style {
    /// PNG canvas in pixels (width, height).
    pub png_size: (u32, u32),
    /// SVG canvas in CSS pixels; all other sizes below are in these units.
    pub svg_size: (u32, u32),
    /// Figure title.
    pub title_size: f64,
    /// Axis titles ("time t (s)").
    pub axis_title_size: f64,
    /// Tick labels.
    pub tick_size: f64,
    /// Legend entries.
    pub legend_size: f64,
    /// Small annotations (dt labels, probabilities inside phase-diagram cells).
    pub annotation_size: f64,
    /// Data lines.
    pub line_width: f64,
    /// Guide / reference lines and outlines.
    pub thin_line_width: f64,
    /// Marker radius.
    pub marker_size: f64,
    /// Space around the chart.
    pub margin: f64,
    /// Series colours, used in order and cycled.
    pub palette: Vec<RGBColor>,
    /// Background.
    pub background: RGBColor,
    /// Axes, text, walls.
    pub foreground: RGBColor,
    /// Grid lines.
    pub grid: RGBColor,
}

impl Default for Style {
    fn default() -> Self {
        Self {
            png_size: (1200, 900),
            svg_size: (800, 600),
            title_size: 20.0,
            axis_title_size: 16.0,
            tick_size: 13.0,
            legend_size: 13.0,
            annotation_size: 10.5,
            line_width: 1.6,
            thin_line_width: 1.0,
            marker_size: 3.0,
            margin: 12.0,
            palette: OKABE_ITO.to_vec(),
            background: RGBColor(255, 255, 255),
            foreground: RGBColor(0, 0, 0),
            grid: RGBColor(225, 225, 225),
        }
    }
}

impl Style {
    /// Colour of series `i` (cycled through the palette; black if the palette is empty).
    pub fn color(&self, i: usize) -> RGBColor {
        if self.palette.is_empty() {
            return self.foreground;
        }
        self.palette[i % self.palette.len()]
    }

    /// The same style on a canvas of another aspect (e.g. tall stacked panels), keeping the PNG
    /// resolution per SVG pixel.
    pub fn with_svg_size(mut self, width: u32, height: u32) -> Self {
        let s = self.png_size.0 as f64 / self.svg_size.0.max(1) as f64;
        self.svg_size = (width, height);
        self.png_size = (
            (width as f64 * s).round() as u32,
            (height as f64 * s).round() as u32,
        );
        self
    }
}

/// A [`Style`] resolved to one canvas: every size in backend pixels.
#[derive(Debug, Clone)]
pub(crate) struct Metrics {
    pub style: Style,
    pub scale: f64,
}

impl Metrics {
    pub fn new(style: &Style, size: (u32, u32)) -> Self {
        let scale = size.0 as f64 / style.svg_size.0.max(1) as f64;
        Self {
            style: style.clone(),
            scale,
        }
    }
    /// A length in SVG units scaled to this canvas.
    pub fn px(&self, v: f64) -> f64 {
        v * self.scale
    }
    /// Like [`Self::px`], rounded to whole pixels, at least 1.
    pub fn ipx(&self, v: f64) -> u32 {
        (v * self.scale).round().max(1.0) as u32
    }
    pub fn title(&self) -> f64 {
        self.px(self.style.title_size)
    }
    pub fn axis_title(&self) -> f64 {
        self.px(self.style.axis_title_size)
    }
    pub fn tick(&self) -> f64 {
        self.px(self.style.tick_size)
    }
    pub fn legend(&self) -> f64 {
        self.px(self.style.legend_size)
    }
    pub fn annotation(&self) -> f64 {
        self.px(self.style.annotation_size)
    }
    pub fn line(&self) -> u32 {
        self.ipx(self.style.line_width)
    }
    pub fn thin(&self) -> u32 {
        self.ipx(self.style.thin_line_width)
    }
    pub fn marker(&self) -> u32 {
        self.ipx(self.style.marker_size)
    }
    pub fn margin(&self) -> u32 {
        self.ipx(self.style.margin)
    }
}
