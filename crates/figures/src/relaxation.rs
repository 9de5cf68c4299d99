//! Fig 2B: a link-bot relaxing to the neutral V from a random shape.

use crate::caption::*;
use crate::error::Error;
use crate::inputs::*;
use crate::parts::*;
use crate::{Figure, Inputs};
use linkbots_analysis::series::v_angle_deg;
use linkbots_report::{Axis, ChainSnapshot, Corner, Panel, Plot, Series, TimeSeries, Trajectories};

/// Chain 0 of run `r` at frame `f` in the link-bot frame: centre bot at the origin, its heading
/// along +y, so shapes at different times overlay although the chain moves.
fn body_frame(p: &Point, r: usize, f: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    let (x, y) = p.chain_at(r, f)?;
    let c = p.data.centre_at(r, f, 0);
    let rot = std::f64::consts::FRAC_PI_2 - c[2];
    let (s, co) = rot.sin_cos();
    let k = x.len() / 2;
    let (cx, cy) = (x[k], y[k]);
    Some(
        x.iter()
            .zip(&y)
            .map(|(&a, &b)| {
                let (dx, dy) = (a - cx, b - cy);
                (co * dx - s * dy, s * dx + co * dy)
            })
            .unzip(),
    )
}

/// Inputs: `[runs/relaxation]`.
pub fn relaxation_snapshots(c: &Inputs) -> Result<Figure, Error> {
    let p = load_index(c.input(0)?, 0)?;
    if p.full_runs() == 0 {
        return Err(Error::Data(format!(
            "{}: no full-chain tracks (full_tracks = 0)",
            p.data.path.display()
        )));
    }
    // The full-track run that starts farthest from the neutral V shows the relaxation best;
    // chosen from the data so a different ensemble still gets a telling picture.
    let v = 2.0 * p.data.alpha_c;
    let dev = |r: usize| {
        p.chain_at(r, 0)
            .map_or(0.0, |(x, y)| (v_angle_deg(&xy(&x, &y)) - v).abs())
    };
    let run = (0..p.full_runs())
        .max_by(|&a, &b| dev(a).total_cmp(&dev(b)))
        .unwrap_or(0);
    let times = [0.0, 0.1, 0.3, 1.0];
    let snapshots: Vec<ChainSnapshot> = times
        .iter()
        .filter_map(|&t| {
            let f = p.frame_at(t);
            let (x, y) = body_frame(&p, run, f)?;
            Some(ChainSnapshot {
                label: format!("t = {} s", fmt_num(p.data.time[f])),
                x,
                y,
                diameter: p.d(),
            })
        })
        .collect();
    let fig = Trajectories {
        title: "Relaxation to the neutral V (link-bot frame)".into(),
        x: cm("x across the heading"),
        y: cm("y along the heading"),
        snapshots,
        ..plane()
    };
    Ok(Figure::new(
        Plot::Trajectories(fig),
        format!(
            "Snapshots of one link-bot (N = {}, θc = {}, αs = {}) started from a random shape, in its \
         own frame (centre bot at the origin, heading up), light to dark in time: the chain \
         folds into the neutral V (V angle 2αc = {}) within a fraction of a second. Seed {}, the \
         one of the {} full-chain tracks of the {}-run ensemble that starts farthest from the \
         neutral V angle ({} off).",
            fmt_num(p.data.param("linkbot0.n")),
            deg(p.data.param("linkbot0.theta_c")),
            deg(p.data.param("linkbot0.alpha_s")),
            deg(v),
            p.data.seed_index[run],
            p.full_runs(),
            p.data.runs,
            deg(dev(run))
        ),
    ))
}

/// The V angle against time from random initial shapes. Inputs: `[runs/relaxation]`.
pub fn relaxation_angle(c: &Inputs) -> Result<Figure, Error> {
    let p = load_index(c.input(0)?, 0)?;
    let full = p.full_runs();
    if full == 0 {
        return Err(Error::Data(format!(
            "{}: no full-chain tracks (full_tracks = 0)",
            p.data.path.display()
        )));
    }
    // The first 3 s: relaxation is over well before, and the rest is a flat line.
    let last = p.frame_at(3.0);
    let v = 2.0 * p.data.alpha_c;
    // The reference line first, so every run keeps its own palette colour after it.
    let mut lines = vec![Series::new(
        format!("neutral V, 2αc = {}", deg(v)),
        vec![0.0, p.data.time[last]],
        vec![v, v],
    )];
    // Seven runs: with the reference line that is the palette's eight colours, none repeated.
    for r in 0..full.min(7) {
        let (t, a): (Vec<f64>, Vec<f64>) = (0..=last)
            .filter_map(|f| {
                let (x, y) = p.chain_at(r, f)?;
                Some((p.data.time[f], v_angle_deg(&xy(&x, &y))))
            })
            .unzip();
        lines.push(Series::new(format!("seed {}", p.data.seed_index[r]), t, a));
    }
    let fig = TimeSeries {
        title: "Relaxation of the V angle from random shapes".into(),
        x: Axis::new("time t", "s"),
        panels: vec![Panel {
            y: Axis::new("V angle at the centre bot", "deg"),
            lines,
            legend: Corner::UpperRight,
            ..Default::default()
        }],
    };
    Ok(Figure::new(
        Plot::TimeSeries(fig),
        format!(
            "V angle at the centre bot against time for {} of the {full} full-chain tracks (random initial \
         shapes, shape jitter ±{}), with the neutral angle 2αc = {}: every run settles into the \
         breathing band around the neutral V within about a second.",
            full.min(7),
            deg(p
                .data
                .scene
                .linkbots
                .first()
                .map_or(f64::NAN, |l| l.jitter.shape.to_degrees())),
            deg(v)
        ),
    ))
}
