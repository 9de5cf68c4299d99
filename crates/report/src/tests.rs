//! Every figure type from synthetic data: both files written, the PNG has real content, the SVG
//! carries the axis titles (text rendered), NaN points are skipped, empty input is an error that
//! names the file.
//!
//! `LINKBOTS_REPORT_GALLERY=/tmp/report-gallery cargo test --release -p linkbots-report` keeps the
//! figures in that directory to look at.

use std::path::{Path, PathBuf};

use crate::render::{Draw, render_rgb, write_figure};
use crate::*;
use plotters::prelude::{BitMapBackend, DrawingBackend};

/// A small deterministic generator (xorshift64*), so tests need no rand dependency.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform().max(1e-12), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

fn out_dir(test: &str) -> PathBuf {
    match std::env::var_os("LINKBOTS_REPORT_GALLERY") {
        Some(d) => PathBuf::from(d),
        None => std::env::temp_dir()
            .join(format!("linkbots-report-tests-{}", std::process::id()))
            .join(test),
    }
}

/// Fraction of pixels that differ from the background.
fn ink<P: Draw>(fig: &P) -> f64 {
    let style = Style::default();
    let (buf, (w, h)) = match render_rgb(fig, &style) {
        Ok(r) => r,
        Err(e) => panic!("render failed: {e:?}"),
    };
    let bg = style.background;
    let ink = buf
        .chunks_exact(3)
        .filter(|p| p[0] != bg.0 || p[1] != bg.1 || p[2] != bg.2)
        .count();
    ink as f64 / (w as f64 * h as f64)
}

/// Writes the figure and checks both files and their content.
fn check_written<P: Draw>(fig: &P, name: &str, texts: &[&str]) -> Vec<PathBuf> {
    check_written_ink(fig, name, texts, 0.02)
}

/// As [`check_written`] with a given minimum ink fraction (sparse degenerate figures).
fn check_written_ink<P: Draw>(fig: &P, name: &str, texts: &[&str], min_ink: f64) -> Vec<PathBuf> {
    let dir = out_dir(name);
    let files = match write_figure(fig, &Style::default(), &dir, name) {
        Ok(f) => f,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(
        files,
        vec![
            dir.join(format!("{name}.png")),
            dir.join(format!("{name}.svg"))
        ]
    );
    let png = std::fs::read(&files[0]).expect("png readable");
    assert_eq!(&png[1..4], b"PNG", "{name}.png is not a PNG");
    assert!(png.len() > 15_000, "{name}.png only {} bytes", png.len());
    let svg = std::fs::read_to_string(&files[1]).expect("svg readable");
    assert!(
        svg.starts_with("<svg"),
        "{name}.svg does not start with <svg"
    );
    for t in texts {
        assert!(svg.contains(t), "{name}.svg lacks the text {t:?}");
    }
    assert!(
        svg.contains("DejaVu Sans"),
        "{name}.svg does not name the font"
    );
    for leftover in [format!("{name}.png.partial"), format!("{name}.svg.partial")] {
        assert!(!dir.join(leftover).exists(), "partial file left behind");
    }
    let f = ink(fig);
    assert!(f > min_ink && f < 0.9, "{name}: ink fraction {f}");
    files
}

/// Empty input: an EmptyData error naming NAME.png, and no file written.
fn check_empty<P: Draw>(fig: &P, name: &str) {
    let dir = out_dir("empty").join(name);
    match write_figure(fig, &Style::default(), &dir, name) {
        Ok(_) => panic!("{name}: empty input accepted"),
        Err(e) => {
            assert!(matches!(e.kind, ErrorKind::EmptyData(_)), "{name}: {e}");
            assert_eq!(e.path, dir.join(format!("{name}.png")));
            assert!(e.to_string().contains(&format!("{name}.png")), "{e}");
        }
    }
    assert!(!dir.join(format!("{name}.png")).exists());
    assert!(!dir.join(format!("{name}.svg")).exists());
}

/// Active Brownian particle track: speed v0, rotational diffusion dr, dt.
fn abp(
    rng: &mut Rng,
    n: usize,
    v0: f64,
    dr: f64,
    dt: f64,
    start: (f64, f64),
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (mut x, mut y, mut th) = (start.0, start.1, rng.uniform() * std::f64::consts::TAU);
    let (mut xs, mut ys, mut ts) = (vec![], vec![], vec![]);
    for i in 0..n {
        xs.push(x);
        ys.push(y);
        ts.push(i as f64 * dt);
        x += v0 * th.cos() * dt;
        y += v0 * th.sin() * dt;
        th += (2.0 * dr * dt).sqrt() * rng.normal();
        // Reflect inside the 22.5 cm arena.
        let r = (x * x + y * y).sqrt();
        if r > 22.0 {
            x *= 22.0 / r;
            y *= 22.0 / r;
            th += std::f64::consts::PI;
        }
    }
    (xs, ys, ts)
}

fn sample_trajectories() -> Trajectories {
    let mut rng = Rng(7);
    let tracks = (0..3)
        .map(|k| {
            let (x, y, _) = abp(
                &mut rng,
                1500,
                8.0,
                0.4,
                0.01,
                (-8.0 + 8.0 * k as f64, -5.0),
            );
            Series::new(format!("run {}", k + 1), x, y)
        })
        .collect();
    let d = 2.0;
    let snapshots = (0..3)
        .map(|k| {
            let half = (30.0 - 10.0 * k as f64).to_radians();
            let (cx, cy) = (-6.0 + 6.0 * k as f64, 12.0);
            let (mut x, mut y) = (vec![], vec![]);
            for i in -3i32..=3 {
                let s = i.signum() as f64;
                let r = (i.abs() as f64) * 2.2;
                x.push(cx + s * r * half.sin() * 2.0f64.sqrt().recip() * 1.4);
                y.push(cy - r * half.cos());
            }
            ChainSnapshot {
                label: format!("t = {} s", 2 * k),
                x,
                y,
                diameter: d,
            }
        })
        .collect();
    Trajectories {
        title: "Free bot in the 45 cm arena (synthetic)".into(),
        x: Axis::new("x", "cm"),
        y: Axis::new("y", "cm"),
        tracks,
        walls: vec![
            arc_polyline((0.0, 0.0), 22.5, 0.0, 360.0, 180),
            vec![(-15.0, -18.0), (15.0, -18.0)],
        ],
        objects: vec![arc_polyline((10.0, 5.0), 2.67, 0.0, 360.0, 48)],
        snapshots,
        legend: Corner::Auto,
    }
}

fn sample_time_series(panels: usize) -> TimeSeries {
    let mut rng = Rng(3);
    let gaits = ["crawl", "wriggle", "rotate"];
    let panels = (0..panels)
        .map(|k| {
            let t: Vec<f64> = (0..800).map(|i| i as f64 * 0.025).collect();
            let v: Vec<f64> = t
                .iter()
                .map(|t| {
                    2.0 + k as f64
                        + (1.0 + k as f64) * (t * (1.0 + k as f64)).sin()
                        + 0.3 * rng.normal()
                })
                .collect();
            Panel {
                title: format!("gait: {}", gaits[k % 3]),
                y: Axis::new("centre-bot speed", "cm/s"),
                lines: vec![Series::new(gaits[k % 3], t, v)],
                legend: Corner::Auto,
            }
        })
        .collect();
    TimeSeries {
        title: "Centre-bot velocity traces (synthetic)".into(),
        x: Axis::new("time t", "s"),
        panels,
    }
}

fn abp_msd(t: f64, v0: f64, dr: f64, dt_: f64) -> f64 {
    4.0 * dt_ * t + 2.0 * v0 * v0 / (dr * dr) * (dr * t + (-dr * t).exp() - 1.0)
}

fn sample_msd() -> LogLogMsd {
    let mut rng = Rng(11);
    let lags: Vec<f64> = (0..30)
        .map(|i| 0.01 * 10f64.powf(i as f64 * 0.12))
        .collect();
    let msd: Vec<f64> = lags
        .iter()
        .map(|&t| abp_msd(t, 8.0, 0.5, 0.05) * (1.0 + 0.05 * rng.normal()))
        .collect();
    let err: Vec<f64> = msd
        .iter()
        .zip(&lags)
        .map(|(m, t)| m * 0.05 * (1.0 + t.sqrt() * 0.3))
        .collect();
    let fine: Vec<f64> = (0..200)
        .map(|i| 0.005 * 10f64.powf(i as f64 * 0.025))
        .collect();
    let curve: Vec<f64> = fine.iter().map(|&t| abp_msd(t, 8.0, 0.5, 0.05)).collect();
    LogLogMsd {
        title: "Single bot MSD (synthetic)".into(),
        x: Axis::new("lag time τ", "s"),
        y: Axis::new("MSD ⟨Δr²⟩", "cm²"),
        series: vec![ErrorSeries::symmetric(
            "measured, 100 runs",
            lags,
            msd,
            &err,
        )],
        analytic: Some(Series::new("ABP theory", fine, curve)),
        guides: true,
        legend: Corner::Auto,
    }
}

fn sample_series_with_errors() -> SeriesWithErrors {
    let alpha: Vec<f64> = (0..9).map(|i| 10.0 + 10.0 * i as f64).collect();
    let series = [7.0, 9.0, 11.0]
        .iter()
        .enumerate()
        .map(|(k, n)| {
            let y: Vec<f64> = alpha
                .iter()
                .map(|a| n * 0.3 * (a / 60.0f64).sin().abs() + 0.2 * k as f64)
                .collect();
            let e: Vec<f64> = y.iter().map(|y| 0.08 + 0.05 * y).collect();
            let s = ErrorSeries::symmetric(format!("N = {n}"), alpha.clone(), y, &e);
            if k == 2 { s.band() } else { s }
        })
        .collect();
    SeriesWithErrors {
        title: "Channel speed against spring angle (synthetic)".into(),
        x: Axis::new("spring angle α_s", "deg"),
        y: Axis::new("speed along the channel", "cm/s"),
        series,
        y_range: None,
        legend: Corner::Auto,
        x_whole: false,
    }
}

/// Wilson score interval for k successes in n trials (z = 1.96).
fn wilson(k: f64, n: f64) -> (f64, f64) {
    let z = 1.96;
    let p = k / n;
    let den = 1.0 + z * z / n;
    let c = (p + z * z / (2.0 * n)) / den;
    let h = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / den;
    (c - h, c + h)
}

fn sample_passage() -> SeriesWithErrors {
    let gap: Vec<f64> = (0..10).map(|i| 2.0 + 0.5 * i as f64).collect();
    let n = 200.0;
    let series = ["aligned", "oblique"]
        .iter()
        .enumerate()
        .map(|(k, lab)| {
            let p: Vec<f64> = gap
                .iter()
                .map(|g| 1.0 / (1.0 + (-(g - 3.5 - k as f64)).exp() * 3.0))
                .collect();
            let (lo, hi): (Vec<f64>, Vec<f64>) =
                p.iter().map(|p| wilson((p * n).round(), n)).unzip();
            ErrorSeries::new(*lab, gap.clone(), p, lo, hi).band()
        })
        .collect();
    SeriesWithErrors {
        title: "Gap passage probability, 200 runs per point (synthetic)".into(),
        x: Axis::new("gap width b", "cm"),
        y: Axis::dimensionless("passage probability"),
        series,
        y_range: Some((0.0, 1.0)),
        legend: Corner::Auto,
        x_whole: false,
    }
}

fn sample_phase() -> PhaseDiagram {
    let mut cells = vec![];
    for i in 0..7 {
        for j in 0..6 {
            let (tc, a) = (20.0 + 10.0 * i as f64, 10.0 + 12.0 * j as f64);
            let s0 = (-(tc - 30.0).powi(2) / 400.0).exp() + 0.05;
            let s1 = (-(a - 50.0).powi(2) / 300.0).exp() + 0.05;
            let s2 = ((tc + a) / 150.0).powi(3) + 0.05;
            let sum = s0 + s1 + s2;
            cells.push(PhaseCell {
                x: tc,
                y: a,
                probabilities: vec![s0 / sum, s1 / sum, s2 / sum],
            });
        }
    }
    PhaseDiagram {
        title: "Gaits at θ_s = 60°, N = 7, 1000 runs per cell (synthetic)".into(),
        x: Axis::new("crest angle θ_c", "deg"),
        y: Axis::new("spring angle α_s", "deg"),
        classes: vec!["crawl".into(), "wriggle".into(), "rotate".into()],
        cells,
    }
}

fn sample_work_precision() -> WorkPrecision {
    let dts = [4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4];
    let curves = [
        ("Euler-Maruyama", 1.0, 1.0),
        ("Heun", 2.0, 1.8),
        ("paper map", 1.0, 0.7),
    ]
    .iter()
    .map(|(name, order, cost)| WorkCurve {
        label: name.to_string(),
        time: dts.iter().map(|dt| cost * 0.02 / dt).collect(),
        error: dts
            .iter()
            .map(|dt| 3.0 * (dt / 1e-3f64).powf(*order) * 1e-2 + 2e-4)
            .collect(),
        point_labels: dts.iter().map(|dt| format!("dt={dt:e}")).collect(),
    })
    .collect();
    WorkPrecision {
        title: "Work-precision of ⟨x²⟩(t = 1 s) (synthetic)".into(),
        x: Axis::new("wall time", "s"),
        y: Axis::new("error of ⟨x²⟩", "cm²"),
        curves,
        floor: Some(ErrorFloor {
            label: "Monte Carlo floor (10⁴ runs)".into(),
            lower: 1.5e-4,
            upper: 4e-4,
        }),
        legend: Corner::Auto,
    }
}

fn sample_stacked() -> StackedProbabilities {
    let n = 400.0;
    let conditions = [(7, 30), (7, 60), (9, 30), (9, 60), (11, 30), (11, 60)]
        .iter()
        .enumerate()
        .map(|(i, (nb, a))| {
            let raw = [
                1.0 + i as f64,
                2.0,
                1.0 + (5 - i) as f64 * 0.5,
                0.5 + i as f64 * 0.3,
            ];
            let s: f64 = raw.iter().sum();
            let p: Vec<f64> = raw.iter().map(|r| r / s).collect();
            let (lower, upper): (Vec<f64>, Vec<f64>) =
                p.iter().map(|p| wilson((p * n).round(), n)).unzip();
            Condition {
                label: format!("N={nb}, α={a}°"),
                probabilities: p,
                lower,
                upper,
                n: Some(400),
            }
        })
        .collect();
    StackedProbabilities {
        title: "Transport outcomes of a mobile disc (synthetic)".into(),
        x: Axis::dimensionless("condition (N, αₛ)"),
        y: Axis::dimensionless("probability"),
        outcomes: vec!["push".into(), "pull".into(), "pass".into(), "wrap".into()],
        conditions,
    }
}

#[test]
fn trajectories_render() {
    check_written(
        &sample_trajectories(),
        "trajectories",
        &["x (cm)", "y (cm)", "run 1", "t = 2 s"],
    );
}

#[test]
fn time_series_render_one_and_three_panels() {
    check_written(
        &sample_time_series(1),
        "time_series",
        &["time t (s)", "centre-bot speed (cm/s)"],
    );
    check_written(
        &sample_time_series(3),
        "time_series_stacked",
        &["time t (s)", "gait: rotate"],
    );
}

#[test]
fn msd_renders() {
    check_written(
        &sample_msd(),
        "msd",
        &["lag time τ (s)", "MSD ⟨Δr²⟩ (cm²)", "slope 1", "slope 2"],
    );
}

#[test]
fn series_with_errors_renders() {
    check_written(
        &sample_series_with_errors(),
        "channel_speed",
        &["spring angle α_s (deg)", "N = 11"],
    );
    check_written(
        &sample_passage(),
        "gap_passage",
        &["gap width b (cm)", "passage probability"],
    );
}

#[test]
fn whole_number_x_axis_has_ticks_only_at_whole_numbers() {
    let fig = |x_whole| SeriesWithErrors {
        x: Axis::dimensionless("threads"),
        y: Axis::new("throughput", "bot-steps/s"),
        series: vec![ErrorSeries::plain("a", vec![1.0, 2.0], vec![3.0, 6.0])],
        x_whole,
        ..Default::default()
    };
    let tick = |t: &str| format!(">\n{t}\n</text>");
    let files = check_written(&fig(true), "whole_x", &["threads"]);
    let svg = std::fs::read_to_string(&files[1]).expect("svg readable");
    assert!(
        svg.contains(&tick("1")) && svg.contains(&tick("2")),
        "whole ticks missing"
    );
    for t in ["1.2", "1.4", "1.5", "1.6", "1.8"] {
        assert!(!svg.contains(&tick(t)), "tick {t} on a whole-number axis");
    }
    // Without the flag plotters puts ticks between them (so the test above can fail).
    let files = check_written(&fig(false), "fractional_x", &["threads"]);
    let svg = std::fs::read_to_string(&files[1]).expect("svg readable");
    assert!(
        ["1.2", "1.4", "1.5"].iter().any(|t| svg.contains(&tick(t))),
        "no fractional tick without x_whole"
    );
}

#[test]
fn phase_diagram_renders() {
    check_written(
        &sample_phase(),
        "phase_diagram",
        &["crest angle θ_c (deg)", "wriggle"],
    );
}

#[test]
fn work_precision_renders() {
    check_written(
        &sample_work_precision(),
        "work_precision",
        &["wall time (s)", "Heun", "dt=1e-3"],
    );
}

#[test]
fn stacked_probabilities_renders() {
    check_written(
        &sample_stacked(),
        "stacked_probabilities",
        &["probability", "wrap", "n=400"],
    );
}

#[test]
fn long_condition_labels_rotate_without_failing() {
    let mut fig = sample_stacked();
    for c in &mut fig.conditions {
        c.label = format!("{} with a long description", c.label);
    }
    check_written(&fig, "stacked_long_labels", &["with a long description"]);
}

#[test]
fn empty_inputs_are_errors_naming_the_file() {
    check_empty(
        &Trajectories {
            x: Axis::new("x", "cm"),
            ..Default::default()
        },
        "traj_empty",
    );
    check_empty(
        &Trajectories {
            tracks: vec![Series::new("nan", vec![f64::NAN; 3], vec![1.0; 3])],
            ..Default::default()
        },
        "traj_all_nan",
    );
    check_empty(&TimeSeries::default(), "ts_no_panel");
    check_empty(
        &TimeSeries {
            panels: vec![Panel::default()],
            ..Default::default()
        },
        "ts_empty_panel",
    );
    check_empty(&LogLogMsd::default(), "msd_empty");
    // On log axes non-positive points are not drawable either.
    check_empty(
        &LogLogMsd {
            series: vec![ErrorSeries::plain("zero", vec![0.0, 1.0], vec![1.0, 0.0])],
            ..Default::default()
        },
        "msd_nonpositive",
    );
    check_empty(&SeriesWithErrors::default(), "swe_empty");
    check_empty(
        &PhaseDiagram {
            classes: vec!["a".into()],
            ..Default::default()
        },
        "phase_empty",
    );
    check_empty(&WorkPrecision::default(), "wp_empty");
    check_empty(
        &StackedProbabilities {
            outcomes: vec!["push".into()],
            ..Default::default()
        },
        "stacked_empty",
    );
}

#[test]
fn nan_points_are_skipped() {
    let mut t = sample_trajectories();
    t.tracks[0].x[10] = f64::NAN;
    t.tracks[1].y[0] = f64::INFINITY;
    t.snapshots[0].x[2] = f64::NAN;
    t.walls[1].push((f64::NAN, 0.0));
    check_written(&t, "nan_trajectories", &["x (cm)"]);

    let mut ts = sample_time_series(2);
    ts.panels[0].lines[0].y[100] = f64::NAN;
    ts.panels[1].lines[0].x[0] = f64::NAN;
    check_written(&ts, "nan_time_series", &["time t (s)"]);

    let mut msd = sample_msd();
    msd.series[0].y[3] = f64::NAN;
    msd.series[0].lower[5] = -1.0; // clamped to the axis, not a panic on log10
    msd.series[0].upper[6] = f64::NAN;
    check_written(&msd, "nan_msd", &["lag time τ (s)"]);

    let mut swe = sample_passage();
    swe.series[0].y[2] = f64::NAN;
    swe.series[1].lower[4] = f64::NAN;
    check_written(&swe, "nan_series", &["gap width b (cm)"]);

    let mut ph = sample_phase();
    ph.cells[0].probabilities[1] = f64::NAN;
    ph.cells[1].x = f64::NAN;
    check_written(&ph, "nan_phase", &["crest angle θ_c (deg)", "n/a"]);

    let mut wp = sample_work_precision();
    wp.curves[0].error[1] = f64::NAN;
    wp.curves[1].time[0] = -1.0;
    check_written(&wp, "nan_work_precision", &["wall time (s)"]);

    let mut st = sample_stacked();
    st.conditions[0].probabilities[0] = f64::NAN;
    st.conditions[1].upper[2] = f64::NAN;
    check_written(&st, "nan_stacked", &["probability"]);
}

#[test]
fn inconsistent_input_is_an_error_naming_the_file() {
    let dir = out_dir("invalid");
    let fig = SeriesWithErrors {
        series: vec![ErrorSeries::plain("short", vec![1.0, 2.0], vec![1.0])],
        ..Default::default()
    };
    let e = crate::render(
        &Plot::SeriesWithErrors(fig.clone()),
        &Style::default(),
        &dir,
        "bad_lengths",
    )
    .expect_err("accepted");
    assert!(matches!(e.kind, ErrorKind::InvalidInput(_)));
    assert!(e.to_string().contains("bad_lengths.png"), "{e}");

    let mut ph = sample_phase();
    ph.cells[3].probabilities.pop();
    let e = crate::render(
        &Plot::PhaseDiagram(ph),
        &Style::default(),
        &dir,
        "bad_phase",
    )
    .expect_err("accepted");
    assert!(
        e.to_string().contains("bad_phase.png") && e.to_string().contains("probabilities"),
        "{e}"
    );

    let e = crate::render(
        &Plot::Trajectories(sample_trajectories()),
        &Style::default(),
        &dir,
        "../escape",
    )
    .expect_err("accepted");
    assert!(matches!(e.kind, ErrorKind::InvalidInput(_)), "{e}");
}

#[test]
fn constant_and_single_point_data_render() {
    // Degenerate ranges (one point, constant y) must widen instead of failing in plotters.
    let fig = SeriesWithErrors {
        x: Axis::new("x", "m"),
        y: Axis::new("y", "m"),
        series: vec![ErrorSeries::plain("one", vec![3.0], vec![5.0])],
        ..Default::default()
    };
    check_written_ink(&fig, "single_point", &["x (m)"], 0.005);
    let msd = LogLogMsd {
        x: Axis::new("lag", "s"),
        y: Axis::new("MSD", "cm²"),
        series: vec![ErrorSeries::plain("flat", vec![1.0, 1.0], vec![2.0, 2.0])],
        ..Default::default()
    };
    check_written_ink(&msd, "msd_flat", &["lag (s)"], 0.005);
}

#[test]
fn files_are_replaced_atomically() {
    let dir = out_dir("rewrite");
    let fig = sample_series_with_errors();
    let a = crate::render(
        &Plot::SeriesWithErrors(fig.clone()),
        &Style::default(),
        &dir,
        "twice",
    )
    .expect("first write");
    let b = crate::render(
        &Plot::SeriesWithErrors(fig.clone()),
        &Style::default(),
        &dir,
        "twice",
    )
    .expect("second write");
    assert_eq!(a, b);
    let names: Vec<String> = std::fs::read_dir(&dir)
        .expect("dir")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("twice"))
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
    let _ = Path::new("");
}

/// The PNG written from memory is the same bytes plotters' bitmap backend writes to a file
/// (same encoder, same defaults): encoding in memory changed how errors surface, not one byte
/// of any committed figure.
#[test]
fn png_bytes_equal_the_bitmap_backends() {
    let fig = sample_msd();
    let dir = out_dir("png-bytes");
    std::fs::create_dir_all(&dir).expect("dir");
    let files = check_written(&fig, "msd", &[]);
    let (pixels, size) = render_rgb(&fig, &Style::default()).expect("renders");
    let direct = dir.join("direct.png");
    {
        let mut b = BitMapBackend::new(&direct, size);
        b.blit_bitmap((0, 0), size, &pixels).expect("blit");
        b.present().expect("present");
    }
    assert_eq!(
        std::fs::read(&files[0]).expect("ours"),
        std::fs::read(&direct).expect("plotters'")
    );
}
