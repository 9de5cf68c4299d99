//! Fig 2A: the single bot (trajectories, speed, mean squared displacement).

use crate::caption::*;
use crate::error::Error;
use crate::inputs::*;
use crate::parts::plane;
use crate::{Figure, Inputs};
use linkbots_analysis::series::windowed_speed;
use linkbots_report::{
    Axis, Corner, ErrorSeries, LogLogMsd, Panel, Plot, Series, TimeSeries, Trajectories,
};

/// Inputs: `[tables/free-bot, runs/free-bot]`.
pub fn free_bot_trajectory(c: &Inputs) -> Result<Figure, Error> {
    let p = load_index(c.input(1)?, 0)?;
    let k = p.data.runs.min(4);
    let tracks: Vec<Series> = (0..k)
        .map(|r| {
            p.centre_track(
                r,
                0,
                p.data.duration(),
                format!("seed {}", p.data.seed_index[r]),
            )
        })
        .collect();
    let radius = p.arena_radius().unwrap_or(f64::NAN);
    let fig = Trajectories {
        title: format!("Single bot in the {} cm arena", fmt_num(2.0 * radius)),
        tracks,
        walls: p.walls(),
        ..plane()
    };
    Ok(Figure::new(
        Plot::Trajectories(fig),
        format!(
            "Trajectories of a single self-propelled bot (v0 = {} cm/s) in the circular arena of \
         radius {} cm over {} s: {k} of the {} runs of the ensemble (dot = start). The bot runs \
         straight between reorientations and slides along the arena wall.",
            fmt_num(p.data.param("physics.v0")),
            fmt_num(radius),
            fmt_num(p.data.duration()),
            p.data.runs
        ),
    ))
}

/// Speed of the free bot over time. Inputs: `[tables/free-bot, runs/free-bot]`.
pub fn free_bot_speed(c: &Inputs) -> Result<Figure, Error> {
    let p = load_index(c.input(1)?, 0)?;
    let dt = p.data.frame_dt();
    // 0.1 s windows: long enough to average the translational noise (sqrt(2 D_t / 0.1 s) ~
    // 0.6 cm/s), short against the reorientation time 1/D_r = 0.5 s.
    let w = ((0.1 / dt).round() as usize).max(1);
    let mut lines = Vec::new();
    for r in 0..p.data.runs.min(2) {
        let (t, v) = windowed_speed(&p.data, r, 0, w);
        lines.push(Series::new(format!("seed {}", p.data.seed_index[r]), t, v));
    }
    let ok: Vec<usize> = (0..p.data.runs)
        .filter(|&r| p.data.status[r] == 0)
        .collect();
    let (t0, _) = windowed_speed(&p.data, 0, 0, w);
    let mut mean = vec![0.0; t0.len()];
    for &r in &ok {
        let (_, v) = windowed_speed(&p.data, r, 0, w);
        for (m, x) in mean.iter_mut().zip(v) {
            *m += x / ok.len() as f64;
        }
    }
    lines.push(Series::new(
        format!("mean of {} runs", ok.len()),
        t0.clone(),
        mean,
    ));
    let v0 = p.data.param("physics.v0");
    lines.push(Series::new(
        "v0",
        vec![0.0, p.data.duration()],
        vec![v0, v0],
    ));
    let fig = TimeSeries {
        title: "Single bot: speed over time".into(),
        x: Axis::new("time t", "s"),
        panels: vec![Panel {
            y: Axis::new("speed |Δr|/Δt over 0.1 s", "cm/s"),
            lines,
            legend: Corner::LowerRight,
            ..Default::default()
        }],
    };
    Ok(Figure::new(
        Plot::TimeSeries(fig),
        format!(
            "Speed of the free bot, |Δr|/Δt over 0.1 s windows, for two runs and the mean over all \
         {} ok runs, with the self-propulsion speed v0 = {} cm/s. The speed stays near v0 in the \
         open and drops when the bot slides along the arena wall; the mean sags once most bots \
         have reached the wall.",
            ok.len(),
            fmt_num(v0)
        ),
    ))
}

/// Mean squared displacement of the free bot with the active-Brownian curve. Inputs:
/// `[tables/free-bot]`.
pub fn free_bot_msd(c: &Inputs) -> Result<Figure, Error> {
    let dir = c.input(0)?;
    let msd = Csv::read(&dir.join("msd.csv"))?;
    let t = Tables::read(dir)?;
    for k in ["lag_s", "msd", "msd_se"] {
        msd.need(k)?;
    }
    let rows: Vec<usize> = (0..msd.height())
        .filter(|&r| msd.num(r, "point") == 0.0)
        .collect();
    let lag: Vec<f64> = rows.iter().map(|&r| msd.num(r, "lag_s")).collect();
    let y: Vec<f64> = rows.iter().map(|&r| msd.num(r, "msd")).collect();
    let se: Vec<f64> = rows.iter().map(|&r| msd.num(r, "msd_se")).collect();
    let runs = rows.first().map_or(0.0, |&r| msd.num(r, "runs"));
    let (v0, d_t, d_r) = (
        t.points.num(0, "physics.v0"),
        t.points.num(0, "physics.d_t"),
        t.points.num(0, "physics.d_r"),
    );
    // The active-Brownian MSD of the model's parameters (not a fit: the arena wall makes the
    // analysis skip the fit, and the point of the figure is where the wall bends the curve).
    let (lo, hi) = (
        lag.iter().copied().fold(f64::INFINITY, f64::min),
        lag.iter().copied().fold(0.0, f64::max),
    );
    let ax: Vec<f64> = (0..=100)
        .map(|i| lo * (hi / lo).powf(i as f64 / 100.0))
        .collect();
    let ay: Vec<f64> = ax
        .iter()
        .map(|&t| linkbots_analysis::msd::abp_msd(t, d_t, d_r, v0))
        .collect();
    let fig = LogLogMsd {
        title: "Single bot: mean squared displacement".into(),
        x: Axis::new("lag time τ", "s"),
        y: Axis::new("MSD ⟨Δr²⟩", "cm²"),
        series: vec![ErrorSeries::symmetric(
            format!("simulation ({} runs, ±1 SE)", runs as usize),
            lag,
            y,
            &se,
        )],
        analytic: Some(Series::new(
            format!(
                "active Brownian, v0 = {}, D_r = {}, D_t = {}",
                fmt_num(v0),
                fmt_num(d_r),
                fmt_num(d_t)
            ),
            ax,
            ay,
        )),
        guides: true,
        legend: Corner::UpperLeft,
    };
    Ok(Figure::new(
        Plot::LogLogMsd(fig),
        format!(
            "Windowed MSD of the free bot's centre with ±1 standard error across {} runs, slope-2 \
         (ballistic) and slope-1 (diffusive) guides, and the analytic active-Brownian MSD of the \
         model parameters (v0 = {} cm/s, D_r = {} rad²/s, D_t = {} cm²/s). The simulation \
         follows the analytic curve through the ballistic regime and falls below it at long lags, \
         where the arena wall confines the bot.",
            runs as usize,
            fmt_num(v0),
            fmt_num(d_r),
            fmt_num(d_t)
        ),
    ))
}
