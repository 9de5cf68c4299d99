//! `linkbots inspect DIR --point P --seed K`: the contact sheet of one run of an ensemble, to
//! look at a run and label it by eye (`data/labels/`, `docs/analysis.md`).
//!
//! The sheet shows the run, never a classifier's verdict, so that a label drawn from it is
//! blind: on the left the plane (walls, objects at the start and the end, every chain's centre
//! track and chain snapshots at evenly spaced times, light to dark); on the right the signals the
//! classifiers read, over time: the centre bots' x and y, each chain's lowest and highest bot,
//! the centre bots' speed (0.5 s moving average, as the gait classifier smooths), the V angle
//! and, with objects, the object's displacement, its distance from the centre bot and the
//! surface gap to the nearest bot of any chain (the transport classifier's contact signal). A seed
//! beyond the point's `full_tracks` is simulated again, bit-identically
//! (`linkbots_formats::replay`).

use linkbots_analysis::gait::{GaitParams, moving_average};
use linkbots_formats::replay::{FullRun, Source, load_run};
use linkbots_report::{
    Axis, ChainSnapshot, ContactSheet, Corner, Panel, Series, Style, TimeSeries, Trajectories,
};
use std::path::PathBuf;

use linkbots_figures::scene_draw::{clip_walls, object_outline, wall_polylines};
use linkbots_sim::geometry::object_gap;

/// Arguments of `linkbots inspect`.
#[derive(Clone, Debug)]
pub struct InspectArgs {
    /// Ensemble directory (point-NNNN.h5 files).
    pub dir: PathBuf,
    /// Point index.
    pub point: usize,
    /// Seed index within the point (0-based).
    pub seed: u64,
    /// Output PNG (an SVG is written beside it); default DIR/inspect/point-P-seed-K.png.
    pub out: Option<PathBuf>,
    /// Chain snapshots drawn in the plane.
    pub snapshots: usize,
    /// Simulate the run again even where the file has its full tracks.
    pub resimulate: bool,
    /// Also write every bot at every frame as CSV (frame, time_s, bot, chain, x_cm, y_cm,
    /// heading_rad).
    pub csv: Option<PathBuf>,
}

/// Moving-average window of the speed signal (s): the gait classifier's default smoothing.
fn smooth_s() -> f64 {
    GaitParams::default().smooth
}

/// Runs the command: writes the sheet and prints where.
pub fn run(a: &InspectArgs) -> Result<(), String> {
    if a.snapshots == 0 || a.snapshots > 50 {
        return Err(format!("--snapshots {}: allowed 1 to 50", a.snapshots));
    }
    let file = a.dir.join(format!("point-{:04}.h5", a.point));
    if !file.is_file() {
        return Err(format!(
            "{}: no such point file (point {} of {})",
            file.display(),
            a.point,
            a.dir.display()
        ));
    }
    let run = load_run(&file, a.seed, a.resimulate).map_err(|e| e.to_string())?;
    let out = a.out.clone().unwrap_or_else(|| {
        a.dir
            .join("inspect")
            .join(format!("point-{:04}-seed-{}.png", a.point, a.seed))
    });
    let stem = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .ok_or_else(|| format!("--out {}: needs a file name", out.display()))?;
    let dir = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), PathBuf::from);
    if let Some(path) = &a.csv {
        write_csv(&run, path)?;
        println!("{}", path.display());
    }
    let sheet = sheet(&run, a, &file.display().to_string());
    let written = linkbots_report::render(
        &linkbots_report::Plot::ContactSheet(sheet),
        &Style::default(),
        &dir,
        &stem,
    )
    .map_err(|e| e.to_string())?;
    for w in written {
        println!("{}", w.display());
    }
    Ok(())
}

fn write_csv(run: &FullRun, path: &std::path::Path) -> Result<(), String> {
    let mut text = String::from("frame,time_s,bot,chain,x_cm,y_cm,heading_rad\n");
    let chain_of: Vec<usize> = chains(run)
        .iter()
        .flat_map(|&(i, _, n)| std::iter::repeat_n(i, n))
        .collect();
    for f in 0..run.frames() {
        for (b, p) in run.bots[f].iter().enumerate() {
            text.push_str(&format!(
                "{f},{},{b},{},{},{},{}\n",
                run.time[f], chain_of[b], p[0], p[1], run.heading[f][b]
            ));
        }
    }
    std::fs::write(path, text).map_err(|e| format!("{}: cannot write: {e}", path.display()))
}

/// The chains with a centre bot (n >= 1), as (chain index, first bot, bots).
fn chains(run: &FullRun) -> Vec<(usize, usize, usize)> {
    let mut start = 0;
    let mut out = Vec::new();
    for (i, ch) in run.scene.linkbots.iter().enumerate() {
        out.push((i, start, ch.n));
        start += ch.n;
    }
    out
}

fn sheet(run: &FullRun, a: &InspectArgs, shown: &str) -> ContactSheet {
    let nf = run.frames();
    let last = (0..nf)
        .rev()
        .find(|&f| run.bots[f].iter().all(|p| p[0].is_finite()))
        .unwrap_or(0);
    let chains = chains(run);
    let d = run.scene.physics.d;
    let many = chains.len() > 1;
    let name = |i: usize| {
        if many {
            format!("chain {i} (N = {})", run.scene.linkbots[i].n)
        } else {
            format!("N = {}", run.scene.linkbots[i].n)
        }
    };

    // The plane.
    let mut tracks = Vec::new();
    for &(i, s, n) in &chains {
        let c = s + (n - 1) / 2;
        let (x, y) = (0..=last)
            .map(|f| (run.bots[f][c][0], run.bots[f][c][1]))
            .unzip();
        tracks.push(Series::new(format!("{} centre bot", name(i)), x, y));
    }
    let mut snapshots = Vec::new();
    let k = a.snapshots;
    for j in 0..k {
        let f = if k == 1 { last } else { j * last / (k - 1) };
        for &(i, s, n) in &chains {
            let (x, y) = run.bots[f][s..s + n].iter().map(|p| (p[0], p[1])).unzip();
            let label = if i == 0 && (j == 0 || j + 1 == k) {
                format!("t = {:.1} s", run.time[f])
            } else {
                String::new()
            };
            snapshots.push(ChainSnapshot {
                label,
                x,
                y,
                diameter: d,
            });
        }
    }
    let mut objects = Vec::new();
    for (o, spec) in run.scene.objects.iter().enumerate() {
        for f in [0, last] {
            if let Some(p) = object_outline(&spec.shape, run.objects[f][o]) {
                objects.push(p);
            }
        }
    }
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in run.bots[..=last].iter().flatten() {
        if p[0].is_finite() && p[1].is_finite() {
            x0 = x0.min(p[0]);
            x1 = x1.max(p[0]);
            y0 = y0.min(p[1]);
            y1 = y1.max(p[1]);
        }
    }
    for p in objects.iter().flatten() {
        x0 = x0.min(p.0);
        x1 = x1.max(p.0);
        y0 = y0.min(p.1);
        y1 = y1.max(p.1);
    }
    // The plane is drawn at equal aspect, so its visible area reaches beyond the chains' box
    // along the shorter side; clip the walls to a box that covers it (a wall just outside a
    // tight box was left out); walls drawn widen the view a little.
    let pad = (3.0 * d).max((x1 - x0).max(y1 - y0));
    let walls = clip_walls(
        wall_polylines(&run.scene),
        (x0 - pad, x1 + pad, y0 - pad, y1 + pad),
    );
    let source = match run.source {
        Source::Recorded => "recorded",
        Source::Resimulated => "re-simulated",
        Source::RunFile { .. } => "from the run file",
    };
    let plane = Trajectories {
        title: format!("{:.1} s, {k} snapshots, tracks {source}", run.time[last]),
        x: Axis::new("x", "cm"),
        y: Axis::new("y", "cm"),
        tracks,
        walls,
        objects,
        snapshots,
        legend: Corner::Auto,
    };

    // The signals.
    let t: Vec<f64> = run.time[..=last].to_vec();
    let dt = if last > 0 { t[1] - t[0] } else { 1.0 };
    let mut pos = Vec::new();
    let mut span = Vec::new();
    let mut speed = Vec::new();
    let mut vee = Vec::new();
    for &(i, s, n) in &chains {
        let c = s + (n - 1) / 2;
        let cx: Vec<f64> = (0..=last).map(|f| run.bots[f][c][0]).collect();
        let cy: Vec<f64> = (0..=last).map(|f| run.bots[f][c][1]).collect();
        let v = smoothed_speed(&cx, &cy, dt);
        pos.push(Series::new(format!("{} x", name(i)), t.clone(), cx));
        pos.push(Series::new(format!("{} y", name(i)), t.clone(), cy));
        let lo = (0..=last)
            .map(|f| {
                run.bots[f][s..s + n]
                    .iter()
                    .map(|p| p[1])
                    .fold(f64::MAX, f64::min)
            })
            .collect();
        let hi = (0..=last)
            .map(|f| {
                run.bots[f][s..s + n]
                    .iter()
                    .map(|p| p[1])
                    .fold(f64::MIN, f64::max)
            })
            .collect();
        span.push(Series::new(
            format!("{} lowest bot", name(i)),
            t.clone(),
            lo,
        ));
        span.push(Series::new(
            format!("{} highest bot", name(i)),
            t.clone(),
            hi,
        ));
        speed.push(Series::new(name(i), t.clone(), v));
        if n >= 3 {
            let a = (0..=last)
                .map(|f| linkbots_sim::topology::v_angle(&run.bots[f][s..s + n]).to_degrees())
                .collect();
            vee.push(Series::new(name(i), t.clone(), a));
        }
    }
    let mut panels = vec![
        Panel {
            title: "centre bot position".into(),
            y: Axis::new("position", "cm"),
            lines: pos,
            legend: Corner::Auto,
        },
        Panel {
            title: "chain extent in y".into(),
            y: Axis::new("y", "cm"),
            lines: span,
            legend: Corner::Auto,
        },
        Panel {
            title: format!("centre bot speed ({} s average)", smooth_s()),
            y: Axis::new("speed", "cm/s"),
            lines: speed,
            legend: Corner::Auto,
        },
    ];
    if !vee.is_empty() {
        panels.push(Panel {
            title: "V angle at the centre bot".into(),
            y: Axis::new("angle", "deg"),
            lines: vee,
            legend: Corner::Auto,
        });
    }
    if !run.scene.objects.is_empty() {
        let (_, s0, n0) = chains[0];
        let c = s0 + (n0 - 1) / 2;
        let o0 = run.objects[0][0];
        let dx = (0..=last).map(|f| run.objects[f][0][0] - o0[0]).collect();
        let dy = (0..=last).map(|f| run.objects[f][0][1] - o0[1]).collect();
        let gap = (0..=last)
            .map(|f| {
                let (o, b) = (run.objects[f][0], run.bots[f][c]);
                ((o[0] - b[0]).powi(2) + (o[1] - b[1]).powi(2)).sqrt()
            })
            .collect();
        // The transport classifier's contact signal: the surface gap to the nearest bot of
        // any chain (the runner's `objects/gap`).
        let radius = run.scene.physics.d / 2.0;
        let shape = &run.scene.objects[0].shape;
        let nearest = (0..=last)
            .map(|f| {
                object_gap(
                    run.bots[f].iter().copied(),
                    run.objects[f][0],
                    shape,
                    radius,
                )
            })
            .collect();
        panels.push(Panel {
            title: "object 0".into(),
            y: Axis::new("length", "cm"),
            lines: vec![
                Series::new("displacement x", t.clone(), dx),
                Series::new("displacement y", t.clone(), dy),
                Series::new("distance to centre bot", t.clone(), gap),
                Series::new("surface gap to nearest bot", t.clone(), nearest),
            ],
            legend: Corner::Auto,
        });
    }
    let signals = TimeSeries {
        title: String::new(),
        x: Axis::new("time t", "s"),
        panels,
    };
    ContactSheet {
        title: format!("{shown}, seed {}", run.seed),
        plane,
        signals,
    }
}

/// Speed from frame differences, then the gait classifier's centred moving average over
/// [`smooth_s`].
fn smoothed_speed(x: &[f64], y: &[f64], dt: f64) -> Vec<f64> {
    let n = x.len();
    if n < 2 {
        return vec![f64::NAN; n];
    }
    let raw: Vec<f64> = (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            ((x[b] - x[a]).powi(2) + (y[b] - y[a]).powi(2)).sqrt() / ((b - a) as f64 * dt)
        })
        .collect();
    moving_average(&raw, ((smooth_s() / dt / 2.0).round() as usize).max(1))
}

#[cfg(test)]
mod tests {
    use super::smoothed_speed;

    #[test]
    fn a_steady_bot_has_its_speed_everywhere() {
        let dt = 0.02;
        let x: Vec<f64> = (0..200).map(|i| 3.0 * i as f64 * dt).collect();
        let y: Vec<f64> = (0..200).map(|i| 4.0 * i as f64 * dt).collect();
        for v in smoothed_speed(&x, &y, dt) {
            assert!((v - 5.0).abs() < 1e-9, "{v}");
        }
    }
}
