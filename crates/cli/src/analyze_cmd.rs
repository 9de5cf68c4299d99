//! `linkbots analyze DIR` (tables from an ensemble) and `linkbots calibrate MSD.csv` (fit the
//! active-Brownian parameters to a measured MSD curve and print them for a scene file).

use clap::Args;
use linkbots_analysis::analyze::Analysis;
use linkbots_analysis::fit::{fit_abp, read_msd_csv};
use linkbots_analysis::gait::GaitParams;
use linkbots_analysis::transport::TransportParams;
use linkbots_analysis::{Options, analyze_dir};
use std::path::PathBuf;

/// `linkbots analyze DIR [--out TABLES] ...`.
#[derive(Args)]
pub struct AnalyzeArgs {
    /// Ensemble directory (`linkbots ensemble run ... --out DIR`).
    dir: PathBuf,
    /// Where the tables go (default DIR/analysis).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Only these analyses (comma-separated: msd, gait, escape, transport, shape); one that does
    /// not apply to the scene is then an error. Default: every analysis that applies.
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
    /// Number of log-spaced MSD lags.
    #[arg(long, default_value_t = 30)]
    lags: usize,
    /// Smallest MSD lag in s (default one frame).
    #[arg(long)]
    min_lag: Option<f64>,
    /// Largest MSD lag in s (default half a run); longer than a run is an error.
    #[arg(long)]
    max_lag: Option<f64>,
    /// Gaits: seconds discarded at the start of each run.
    #[arg(long, default_value_t = GaitParams::default().transient)]
    transient: f64,
    /// Gaits: shortest window classified (s).
    #[arg(long, default_value_t = GaitParams::default().min_window)]
    min_window: f64,
    /// Gaits: moving-average window of the along-wall position (s).
    #[arg(long, default_value_t = GaitParams::default().smooth)]
    smooth: f64,
    /// Gaits: hysteresis speed of a reversal (cm/s).
    #[arg(long, default_value_t = GaitParams::default().reversal_speed)]
    reversal_speed: f64,
    /// Gaits: reversals needed for an oscillation.
    #[arg(long, default_value_t = GaitParams::default().min_reversals)]
    min_reversals: usize,
    /// Gaits: smallest oscillation amplitude (cm).
    #[arg(long, default_value_t = GaitParams::default().min_amplitude)]
    min_amplitude: f64,
    /// Gaits: drift speed from which a run translates (cm/s).
    #[arg(long, default_value_t = GaitParams::default().translation_speed)]
    translation_speed: f64,
    /// Gaits: longest quiet stretch after the last reversal, in longest times between reversals.
    #[arg(long, default_value_t = GaitParams::default().persist_factor)]
    persist_factor: f64,
    /// Gaits: largest net drift of an oscillation, as a fraction of the distance travelled.
    #[arg(long, default_value_t = GaitParams::default().max_drift_fraction)]
    max_drift_fraction: f64,
    /// Gaits: width of the band along the wall within which a run is stationary (cm).
    #[arg(long, default_value_t = GaitParams::default().stationary_range)]
    stationary_range: f64,
    /// Transport: gap between a bot's and the object's surfaces that counts as contact (cm).
    #[arg(long, default_value_t = TransportParams::default().contact_margin)]
    contact_margin: f64,
    /// Transport: net object displacement from which it was carried, push or pull (cm).
    #[arg(long, default_value_t = TransportParams::default().carry_distance)]
    carry_distance: f64,
    /// Transport: fraction of post-contact frames in contact for wrap / enclosure.
    #[arg(long, default_value_t = TransportParams::default().hold_fraction)]
    hold_fraction: f64,
    /// Transport: path over net displacement above which a held disc went round in loops (wrap).
    #[arg(long, default_value_t = TransportParams::default().loop_ratio)]
    loop_ratio: f64,
}

/// Runs `linkbots analyze`.
pub fn run(a: AnalyzeArgs) -> Result<(), String> {
    let mut only = Vec::new();
    for name in &a.only {
        let an = Analysis::parse(name.trim()).ok_or_else(|| {
            format!(
                "--only {name}: unknown analysis (allowed: msd, gait, escape, transport, shape)"
            )
        })?;
        only.push(an);
    }
    let positive = |name: &str, v: f64| {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(format!("--{name} {v}: must be a finite number >= 0"))
        }
    };
    for (n, v) in [
        ("transient", a.transient),
        ("min-window", a.min_window),
        ("smooth", a.smooth),
        ("reversal-speed", a.reversal_speed),
        ("min-amplitude", a.min_amplitude),
        ("translation-speed", a.translation_speed),
        ("persist-factor", a.persist_factor),
        ("stationary-range", a.stationary_range),
        ("contact-margin", a.contact_margin),
        ("carry-distance", a.carry_distance),
        ("loop-ratio", a.loop_ratio),
    ] {
        positive(n, v)?;
    }
    if !(0.0..=1.0).contains(&a.max_drift_fraction) {
        return Err(format!(
            "--max-drift-fraction {}: allowed [0, 1]",
            a.max_drift_fraction
        ));
    }
    if !(0.0..=1.0).contains(&a.hold_fraction) {
        return Err(format!(
            "--hold-fraction {}: allowed [0, 1]",
            a.hold_fraction
        ));
    }
    if a.lags == 0 {
        return Err("--lags 0: need at least one lag".into());
    }
    let mut o = Options {
        lags: a.lags,
        min_lag: a.min_lag,
        max_lag: a.max_lag,
        only,
        ..Options::default()
    };
    o.gait.transient = a.transient;
    o.gait.min_window = a.min_window;
    o.gait.smooth = a.smooth;
    o.gait.reversal_speed = a.reversal_speed;
    o.gait.min_reversals = a.min_reversals;
    o.gait.min_amplitude = a.min_amplitude;
    o.gait.translation_speed = a.translation_speed;
    o.gait.persist_factor = a.persist_factor;
    o.gait.max_drift_fraction = a.max_drift_fraction;
    o.gait.stationary_range = a.stationary_range;
    o.transport.contact_margin = a.contact_margin;
    o.transport.carry_distance = a.carry_distance;
    o.transport.hold_fraction = a.hold_fraction;
    o.transport.loop_ratio = a.loop_ratio;
    let out = a.out.clone().unwrap_or_else(|| a.dir.join("analysis"));
    let rep = analyze_dir(&a.dir, &out, &o).map_err(|e| e.to_string())?;
    for n in &rep.notes {
        eprintln!("note: {n}");
    }
    if let Some(ph) = &rep.phase {
        // The headline columns only; the full table (with Wilson bounds) is in phase.csv.
        let cols = [
            "linkbot0.theta_c",
            "linkbot0.alpha_s",
            "runs",
            "p_translation",
            "p_oscillation",
            "p_stationary",
            "dominant_gait",
        ];
        match ph.select(cols) {
            Ok(short) => {
                println!("gait phase diagram (Wilson 95 % intervals in phase.csv):\n{short}")
            }
            Err(_) => println!("gait phase diagram:\n{ph}"),
        }
    }
    println!(
        "analysed {} point(s), {} run(s) from {}; wrote {} table file(s) to {}",
        rep.points,
        rep.runs,
        a.dir.display(),
        rep.written.len(),
        out.display()
    );
    Ok(())
}

/// Runs `linkbots calibrate MSD.csv`: prints a `[physics]` snippet.
pub fn calibrate(csv: &std::path::Path) -> Result<(), String> {
    let (lag, msd, se) = read_msd_csv(csv).map_err(|e| e.to_string())?;
    let fit = fit_abp(&lag, &msd, &se).map_err(|e| format!("{}: {e}", csv.display()))?;
    let weights = if se.is_empty() {
        "relative (no se column)"
    } else {
        "1/se^2"
    };
    println!(
        "# active Brownian fit of {} ({} points, weights {weights}): 4 D_t t + 2 v0^2/D_r^2 (D_r t + exp(-D_r t) - 1)",
        csv.display(),
        fit.points
    );
    println!(
        "# rms weighted residual {:.3e}; +- are the fit's Jacobian standard errors, which treat the \
         lags as independent and so understate the error of an ensemble curve several times \
         (`linkbots analyze` reports bootstrap errors over runs: docs/analysis.md)",
        fit.rms
    );
    let range = |v: f64, lo: f64, hi: f64| {
        if v >= lo && v <= hi {
            String::new()
        } else {
            format!("  (outside the allowed range [{lo}, {hi}]: edit before use)")
        }
    };
    println!("[physics]");
    println!(
        "d_t = {:.6}   # cm^2/s +- {:.2e}{}",
        fit.d_t,
        fit.se[0],
        range(fit.d_t, 0.0, 100.0)
    );
    println!(
        "d_r = {:.6}   # rad^2/s +- {:.2e}{}",
        fit.d_r,
        fit.se[1],
        range(fit.d_r, 0.0, 1000.0)
    );
    println!(
        "v0 = {:.6}    # cm/s +- {:.2e}{}",
        fit.v0,
        fit.se[2],
        range(fit.v0, 0.0, 100.0)
    );
    Ok(())
}
