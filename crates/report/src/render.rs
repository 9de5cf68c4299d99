//! Rendering machinery shared by all figures: the [`Draw`] trait (title, checks, drawing), font
//! registration, the PNG + SVG writer with atomic renames, and the helpers every figure kind
//! would otherwise repeat (column checks, finite runs, ranges, the mesh, data lines, legend
//! placement, log ticks).

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::chart::{ChartContext, MeshStyle, SeriesLabelPosition};
use plotters::coord::Shift;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::prelude::*;

use crate::data::{Axis, Corner};
use crate::error::{ErrorKind, Fail, ReportError, font_problem};
use crate::style::{FONT_FAMILY, Metrics, Style};

/// A drawing area in backend pixels, as every figure and helper receives it.
pub(crate) type Area<DB> = DrawingArea<DB, Shift>;

/// A figure that can draw itself on any plotters backend. Private so plotters stays out of the
/// public API: callers only see the data structs and the `fn figure(&data, &style, dir, name)`.
pub(crate) trait Draw {
    /// The figure title, drawn above the figure by [`Draw::draw_titled`].
    fn title(&self) -> &str;
    /// Rejects empty or inconsistent input before any file is touched.
    fn check(&self) -> Result<(), Fail>;
    /// Draws the figure on `area`, the part of the canvas below its title.
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, m: &Metrics) -> Result<(), Fail>;
    /// The style actually used (a figure may need another canvas aspect, e.g. stacked panels).
    fn style(&self, style: &Style) -> Style {
        style.clone()
    }
    /// Draws the title and the figure below it on `root`, already filled with the background:
    /// one place for the title, so every figure (and a figure inside a contact sheet) gets the
    /// same one.
    fn draw_titled<DB: DrawingBackend>(&self, root: &Area<DB>, m: &Metrics) -> Result<(), Fail> {
        self.draw(&titled(root, self.title(), m)?, m)
    }
}

/// Registers DejaVu Sans (from the `dejavu` crate, compiled into the binary) with plotters'
/// ab_glyph text backend, once per process. Without this the first text panics or fails with
/// `FontUnavailable`, and with the default font feature it would need fontconfig and system fonts,
/// which a bare compute node does not have. Registered also as "sans-serif" so any plotters
/// default text (which asks for "sans-serif") resolves to the same font.
pub(crate) fn ensure_font() -> Result<(), Fail> {
    static REGISTERED: OnceLock<Result<(), &'static str>> = OnceLock::new();
    let registered = *REGISTERED.get_or_init(|| {
        let faces: [(FontStyle, &str, &'static [u8]); 4] = [
            (FontStyle::Normal, "regular", dejavu::sans::regular()),
            (FontStyle::Bold, "bold", dejavu::sans::bold()),
            (FontStyle::Oblique, "oblique", dejavu::sans::oblique()),
            (FontStyle::Italic, "italic", dejavu::sans::oblique()),
        ];
        for family in [FONT_FAMILY, "sans-serif"] {
            for (style, what, bytes) in faces {
                plotters::style::register_font(family, style, bytes).map_err(|_| what)?;
            }
        }
        Ok(())
    });
    registered.map_err(Fail::Font)
}

/// Checks that a figure name is a plain file stem, so `dir/name.png` stays inside `dir`.
fn check_name(dir: &Path, name: &str) -> Result<(), ReportError> {
    let bad = name.is_empty()
        || name.contains(['/', '\\'])
        || name == "."
        || name == ".."
        || name.ends_with(".partial");
    if bad {
        return Err(ReportError::new(
            &dir.join(format!("{name}.png")),
            ErrorKind::InvalidInput(format!(
                "figure name {name:?} must be a plain file stem (no path separators)"
            )),
        ));
    }
    Ok(())
}

/// Renders into an RGB buffer (3 bytes per pixel, row-major) at the PNG size.
pub(crate) fn render_rgb<P: Draw>(plot: &P, style: &Style) -> Result<(Vec<u8>, (u32, u32)), Fail> {
    // Met here (outside `write_figure`), a font failure has always read as a drawing failure.
    ensure_font().map_err(|e| match e {
        Fail::Font(face) => Fail::Draw(font_problem(face)),
        other => other,
    })?;
    plot.check()?;
    let style = plot.style(style);
    let size = style.png_size;
    let mut buf = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
        root.fill(&style.background)?;
        plot.draw_titled(&root, &Metrics::new(&style, size))?;
        root.present()?;
    }
    Ok((buf, size))
}

/// Renders the SVG text.
fn render_svg<P: Draw>(plot: &P, style: &Style) -> Result<String, Fail> {
    let style = plot.style(style);
    let size = style.svg_size;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&style.background)?;
        plot.draw_titled(&root, &Metrics::new(&style, size))?;
        root.present()?;
    }
    // The SVG names the font but cannot ship it (embedding 700 kB per file is too much): give
    // viewers without DejaVu a generic fallback instead of their serif default.
    Ok(svg.replace(
        &format!("font-family=\"{FONT_FAMILY}\""),
        &format!("font-family=\"{FONT_FAMILY}, Verdana, sans-serif\""),
    ))
}

/// Writes `dir/name.png` and `dir/name.svg`, each first to a `.partial` file and then renamed, so
/// a reader (or an interrupted pipeline) never sees a half-written figure.
pub(crate) fn write_figure<P: Draw>(
    plot: &P,
    style: &Style,
    dir: &Path,
    name: &str,
) -> Result<Vec<PathBuf>, ReportError> {
    check_name(dir, name)?;
    let png = dir.join(format!("{name}.png"));
    let svg = dir.join(format!("{name}.svg"));
    ensure_font().map_err(|e| e.at(&png))?;
    plot.check().map_err(|e| e.at(&png))?;
    std::fs::create_dir_all(dir).map_err(|e| ReportError::new(&png, ErrorKind::Io(e)))?;

    let (pixels, size) = render_rgb(plot, style).map_err(|e| e.at(&png))?;
    // Encoded in memory (the encoder plotters' bitmap backend calls, with its defaults: the
    // same bytes) and written with one call, so a write error is the file system's own and
    // reaches the message as itself; the backend's buffered file writer would drop an error of
    // its last write and leave a PNG cut short.
    let mut encoded = Vec::new();
    image::ImageEncoder::write_image(
        image::codecs::png::PngEncoder::new(&mut encoded),
        &pixels,
        size.0,
        size.1,
        image::ColorType::Rgb8,
    )
    .map_err(|e| Fail::Draw(e.to_string()).at(&png))?;
    let png_partial = dir.join(format!("{name}.png.partial"));
    if let Err(e) = std::fs::write(&png_partial, &encoded) {
        let _ = std::fs::remove_file(&png_partial);
        return Err(ReportError::new(&png, ErrorKind::Io(e)));
    }
    rename(&png_partial, &png)?;

    let text = render_svg(plot, style).map_err(|e| e.at(&svg))?;
    let svg_partial = dir.join(format!("{name}.svg.partial"));
    if let Err(e) = std::fs::write(&svg_partial, text) {
        let _ = std::fs::remove_file(&svg_partial);
        return Err(ReportError::new(&svg, ErrorKind::Io(e)));
    }
    rename(&svg_partial, &svg)?;
    Ok(vec![png, svg])
}

fn rename(from: &Path, to: &Path) -> Result<(), ReportError> {
    std::fs::rename(from, to).map_err(|e| {
        let _ = std::fs::remove_file(from);
        ReportError::new(to, ErrorKind::Io(e))
    })
}

// ---------------------------------------------------------------------------------------------
// Data helpers

/// Maximal runs of consecutive points where both coordinates pass `ok` (finite, and positive on
/// log axes). A line is drawn per run, so a NaN breaks it instead of joining across the gap.
pub(crate) fn runs(x: &[f64], y: &[f64], ok: impl Fn(f64, f64) -> bool) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    for (&a, &b) in x.iter().zip(y) {
        if ok(a, b) {
            cur.push((a, b));
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// Both coordinates finite.
pub(crate) fn finite(x: f64, y: f64) -> bool {
    x.is_finite() && y.is_finite()
}

/// Both coordinates finite and positive (log-log axes).
pub(crate) fn positive(x: f64, y: f64) -> bool {
    finite(x, y) && x > 0.0 && y > 0.0
}

/// Checks that two columns have the same length.
pub(crate) fn same_len(what: &str, a: usize, b: usize) -> Result<(), Fail> {
    if a != b {
        return Err(Fail::Invalid(format!(
            "{what}: columns have different lengths ({a} and {b})"
        )));
    }
    Ok(())
}

/// Checks that the columns `x` and `y` of the part named `what` have the same length and counts
/// the points passing `ok`: the validation every figure with (x, y) columns does per series.
pub(crate) fn drawable(
    what: &str,
    x: &[f64],
    y: &[f64],
    ok: fn(f64, f64) -> bool,
) -> Result<usize, Fail> {
    same_len(what, x.len(), y.len())?;
    Ok(x.iter().zip(y).filter(|(a, b)| ok(**a, **b)).count())
}

/// Rejects a figure with no drawable point (`n == 0`) as empty, saying `what` was missing.
pub(crate) fn nonempty(n: usize, what: &str) -> Result<(), Fail> {
    if n == 0 {
        return Err(Fail::Empty(what.into()));
    }
    Ok(())
}

/// Running min/max of finite values.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Extent {
    pub lo: f64,
    pub hi: f64,
}

impl Default for Extent {
    fn default() -> Self {
        Self {
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
        }
    }
}

impl Extent {
    pub fn add(&mut self, v: f64) {
        if v.is_finite() {
            self.lo = self.lo.min(v);
            self.hi = self.hi.max(v);
        }
    }
    pub fn add_positive(&mut self, v: f64) {
        if v.is_finite() && v > 0.0 {
            self.add(v);
        }
    }
    pub fn is_empty(&self) -> bool {
        self.lo > self.hi
    }
    /// Linear range padded by `frac` of its width on each side; a single value gets +-1 (or
    /// +-10 % of it), so plotters never sees an empty range.
    pub fn padded(&self, frac: f64) -> (f64, f64) {
        if self.is_empty() {
            return (0.0, 1.0);
        }
        let w = self.hi - self.lo;
        if w <= f64::EPSILON * self.hi.abs().max(1.0) {
            let d = if self.lo == 0.0 {
                1.0
            } else {
                0.1 * self.lo.abs()
            };
            return (self.lo - d, self.hi + d);
        }
        (self.lo - frac * w, self.hi + frac * w)
    }
    /// Log range padded by `frac` of its width in decades.
    pub fn padded_log(&self, frac: f64) -> (f64, f64) {
        if self.is_empty() {
            return (1.0, 10.0);
        }
        let (a, b) = (self.lo.log10(), self.hi.log10());
        let w = (b - a).max(1.0);
        let mid = 0.5 * (a + b);
        let (a, b) = (mid.min(a).min(mid - w / 2.0), mid.max(b).max(mid + w / 2.0));
        (10f64.powf(a - frac * w), 10f64.powf(b + frac * w))
    }
}

// ---------------------------------------------------------------------------------------------
// Drawing helpers

/// The house text style at `size` backend pixels.
pub(crate) fn font(size: f64, m: &Metrics) -> TextStyle<'static> {
    (FONT_FAMILY, size).into_font().color(&m.style.foreground)
}

/// Draws the figure title and returns the area below it.
fn titled<DB: DrawingBackend>(root: &Area<DB>, title: &str, m: &Metrics) -> Result<Area<DB>, Fail> {
    let top = root.margin(m.margin() / 2, 0, 0, 0);
    if title.is_empty() {
        return Ok(top);
    }
    Ok(top.titled(title, font(m.title(), m))?)
}

/// Formats the tick labels of one axis.
type TickLabel<'f, V> = &'f dyn Fn(&V) -> String;

/// A chart with logarithmic x and y axes.
type LogLogChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<LogCoord<f64>, LogCoord<f64>>>;

/// Draws the chart's mesh in the house style: axis titles with units, tick fonts, light grid,
/// the tick labels `labels` (x, y), then whatever `configure` changes for this figure (tick
/// counts, hidden grid lines), so each figure states only how its mesh differs.
///
/// Minor grid lines are kept on log axes only (there they mark 2..9 x 10^k and help reading
/// values); on linear axes plotters draws ten per major step, which clutters the plot.
pub(crate) fn draw_mesh<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    m: &Metrics,
    (x, y): (&Axis, &Axis),
    log: bool,
    labels: (TickLabel<'_, X::ValueType>, TickLabel<'_, Y::ValueType>),
    configure: impl FnOnce(&mut MeshStyle<'a, '_, X, Y, DB>),
) -> Result<(), Fail>
where
    DB: DrawingBackend,
    X: Ranged + ValueFormatter<X::ValueType>,
    Y: Ranged + ValueFormatter<Y::ValueType>,
{
    let grid = m.style.grid;
    let light = if log { grid.mix(0.35) } else { grid.mix(0.0) };
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(x.title())
        .y_desc(y.title())
        .axis_desc_style(font(m.axis_title(), m))
        .label_style(font(m.tick(), m))
        .bold_line_style(grid.stroke_width(1))
        .light_line_style(light.stroke_width(1))
        .axis_style(m.style.foreground.stroke_width(m.thin()))
        .set_all_tick_mark_size(m.ipx(5.0) as i32)
        .x_labels(7)
        .y_labels(7)
        .x_label_formatter(labels.0)
        .y_label_formatter(labels.1);
    configure(&mut mesh);
    mesh.draw()?;
    Ok(())
}

/// Tick label of a linear axis: the value as [`plain`] prints it.
pub(crate) fn plain_label(v: &f64) -> String {
    plain(*v)
}

/// How many decades a positive range spans (sets how densely log ticks are labelled).
pub(crate) fn decades((lo, hi): (f64, f64)) -> f64 {
    (hi / lo).log10()
}

/// The chart of a log-log figure over `xr` x `yr` with its mesh drawn, log tick labels on both
/// axes: the frame the MSD and the work-precision diagram share.
pub(crate) fn loglog_chart<'a, DB: DrawingBackend>(
    area: &'a Area<DB>,
    m: &Metrics,
    xr: (f64, f64),
    yr: (f64, f64),
    axes: (&Axis, &Axis),
) -> Result<LogLogChart<'a, DB>, Fail> {
    let (dx, dy) = (decades(xr), decades(yr));
    let mut chart = chart_builder(area, m)
        .build_cartesian_2d((xr.0..xr.1).log_scale(), (yr.0..yr.1).log_scale())?;
    draw_mesh(
        &mut chart,
        m,
        axes,
        true,
        (&|v| log_tick(*v, dx), &|v| log_tick(*v, dy)),
        |_| {},
    )?;
    Ok(chart)
}

/// Height reserved under the plot for tick labels + x-axis title.
pub(crate) fn x_label_area(m: &Metrics) -> u32 {
    (m.tick() + m.axis_title() + m.px(22.0)).round() as u32
}

/// Width reserved left of the plot for tick labels + y-axis title.
pub(crate) fn y_label_area(m: &Metrics) -> u32 {
    (m.tick() * 3.3 + m.axis_title() + m.px(14.0)).round() as u32
}

/// A chart builder with the house margins and label areas.
pub(crate) fn chart_builder<'a, 'b, DB: DrawingBackend>(
    area: &'a Area<DB>,
    m: &Metrics,
) -> ChartBuilder<'a, 'b, DB> {
    let mut b = ChartBuilder::on(area);
    b.margin(m.margin())
        .margin_right(m.margin() * 2)
        .x_label_area_size(x_label_area(m))
        .y_label_area_size(y_label_area(m));
    b
}

/// Picks a legend corner: the one whose 40 % x 40 % box holds the fewest of the data `points`
/// drawable on the chart over `xr` x `yr` (finite, and positive when `log`).
pub(crate) fn pick_corner<'p>(
    want: Corner,
    points: impl Iterator<Item = (&'p f64, &'p f64)>,
    xr: (f64, f64),
    yr: (f64, f64),
    log: bool,
) -> SeriesLabelPosition {
    let ok = if log { positive } else { finite };
    let c = match want {
        Corner::Auto => {
            let mut count = [0usize; 4]; // UR, UL, LR, LL
            let normalised = points
                .filter(|(a, b)| ok(**a, **b))
                .map(|(a, b)| (norm(*a, xr, log), norm(*b, yr, log)));
            for (x, y) in normalised {
                let right = x > 0.6;
                let left = x < 0.4;
                let up = y > 0.6;
                let down = y < 0.4;
                count[0] += (right && up) as usize;
                count[1] += (left && up) as usize;
                count[2] += (right && down) as usize;
                count[3] += (left && down) as usize;
            }
            let best = (0..4).min_by_key(|&i| count[i]).unwrap_or(0);
            [
                Corner::UpperRight,
                Corner::UpperLeft,
                Corner::LowerRight,
                Corner::LowerLeft,
            ][best]
        }
        c => c,
    };
    match c {
        Corner::UpperLeft => SeriesLabelPosition::UpperLeft,
        Corner::LowerLeft => SeriesLabelPosition::LowerLeft,
        Corner::LowerRight => SeriesLabelPosition::LowerRight,
        _ => SeriesLabelPosition::UpperRight,
    }
}

/// Normalises a value to 0..1 over `(lo, hi)`, in log space when `log`.
fn norm(v: f64, (lo, hi): (f64, f64), log: bool) -> f64 {
    if log {
        (v.log10() - lo.log10()) / (hi.log10() - lo.log10())
    } else {
        (v - lo) / (hi - lo)
    }
}

/// Draws the legend of the labelled series, if any series has a label.
pub(crate) fn draw_legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    m: &Metrics,
    position: SeriesLabelPosition,
    any_label: bool,
) -> Result<(), Fail> {
    if !any_label {
        return Ok(());
    }
    chart
        .configure_series_labels()
        .position(position)
        .margin(m.ipx(10.0))
        .legend_area_size(m.ipx(26.0))
        .label_font(font(m.legend(), m))
        .background_style(m.style.background.mix(0.88))
        .border_style(m.style.foreground.mix(0.4))
        .draw()?;
    Ok(())
}

/// A short legend glyph: a line segment in the series style.
pub(crate) fn line_glyph(
    style: ShapeStyle,
    m: &Metrics,
) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> + use<> {
    let w = m.ipx(22.0) as i32;
    move |(x, y)| PathElement::new(vec![(x, y), (x + w, y)], style)
}

/// Draws the line through the points of `x`, `y` passing `ok`, one `LineSeries` per run (a gap
/// breaks the line), with the legend entry `label` on the first run (none if empty), and calls
/// `each` with every run right after its line (for markers). Returns whether a legend entry was
/// added. Every solid data line goes through here (the MSD's dashed analytic curve is drawn on
/// its own).
pub(crate) fn draw_line<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    (x, y): (&[f64], &[f64]),
    ok: fn(f64, f64) -> bool,
    style: ShapeStyle,
    label: &str,
    m: &Metrics,
    mut each: impl FnMut(
        &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
        &[(f64, f64)],
    ) -> Result<(), Fail>,
) -> Result<bool, Fail>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let mut labelled = false;
    for run in runs(x, y, ok) {
        let anno = chart.draw_series(LineSeries::new(run.clone(), style))?;
        if !labelled && !label.is_empty() {
            anno.label(label).legend(line_glyph(style, m));
            labelled = true;
        }
        each(chart, &run)?;
    }
    Ok(labelled)
}

/// Tick label on a log axis: plain numbers from 0.001 to 10^4, "10⁻⁵"-style powers outside,
/// and 2 / 5 multiples only when the axis spans few decades (else they crowd the axis).
fn log_tick(v: f64, decades: f64) -> String {
    if !(v.is_finite() && v > 0.0) {
        return String::new();
    }
    let e = v.log10();
    let k = e.round();
    let is_pow = (e - k).abs() < 1e-6;
    if !is_pow && decades > 2.5 {
        return String::new();
    }
    if (-3.0..=4.0).contains(&e) {
        return plain(v);
    }
    if is_pow {
        return format!("10{}", superscript(k as i64));
    }
    let mant = v / 10f64.powf(e.floor());
    format!("{}×10{}", plain(mant), superscript(e.floor() as i64))
}

/// A number without trailing zeros and float noise ("0.30000000000000004" -> "0.3").
pub(crate) fn plain(v: f64) -> String {
    let s = format!("{:.6}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

fn superscript(k: i64) -> String {
    k.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            '9' => '⁹',
            c => c,
        })
        .collect()
}

/// A categorical axis over `0..n` whose ticks sit at the category centres `i + 0.5`, while values
/// stay continuous (a phase-diagram cell or a bar is drawn with fractional coordinates inside
/// its slot). plotters' own `with_key_points` on `f64` cannot be used with `configure_mesh`
/// (its f64 coordinate has no default formatter), hence this small coordinate.
#[derive(Debug, Clone)]
pub(crate) struct CategoryAxis {
    pub n: usize,
}

impl Ranged for CategoryAxis {
    type ValueType = f64;
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let n = self.n.max(1) as f64;
        let span = (limit.1 - limit.0) as f64;
        limit.0 + (value / n * span).round() as i32
    }

    fn key_points<Hint: plotters::coord::ranged1d::KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            return Vec::new();
        }
        (0..self.n).map(|i| i as f64 + 0.5).collect()
    }

    fn range(&self) -> std::ops::Range<f64> {
        0.0..self.n.max(1) as f64
    }
}

/// The category index whose centre is `v`, if `v` is a centre.
pub(crate) fn category(v: f64) -> Option<usize> {
    let i = v.floor();
    (i >= 0.0 && (v - i - 0.5).abs() < 1e-6).then_some(i as usize)
}

/// A vertical interval whisker from `lo` to `hi` at `x`, with caps `cap` pixels wide. (plotters'
/// `ErrorBar` needs the `errorbar` feature, which the pinned feature set leaves out.)
pub(crate) fn draw_whisker<DB, X, Y>(
    chart: &mut ChartContext<'_, DB, plotters::coord::cartesian::Cartesian2d<X, Y>>,
    x: f64,
    lo: f64,
    hi: f64,
    style: ShapeStyle,
    cap: i32,
) -> Result<(), Fail>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(x, lo), (x, hi)],
        style,
    )))?;
    let half = cap / 2;
    chart.draw_series([lo, hi].into_iter().map(|y| {
        EmptyElement::at((x, y)) + PathElement::new(vec![(-half, 0), (half, 0)], style)
    }))?;
    Ok(())
}
