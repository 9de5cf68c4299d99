//! Work-precision figures of the accuracy study (`reports/accuracy`).

use crate::error::Error;
use crate::inputs::*;
use crate::{Figure, Inputs};
use linkbots_report::{Axis, Corner, ErrorFloor, Plot, WorkCurve, WorkPrecision};

/// Inputs: `[reports/accuracy]` (the accuracy stage's `accuracy.csv`).
fn work_precision(c: &Inputs, statistic: &str, what: &str, unit: &str) -> Result<Figure, Error> {
    let dir = c.input(0)?;
    let t = Csv::read(&dir.join("accuracy.csv"))?;
    for k in ["method", "dt", "wall_s", "statistic", "error", "error_se"] {
        t.need(k)?;
    }
    let rows: Vec<usize> = (0..t.height())
        .filter(|&r| t.text(r, "statistic") == statistic)
        .collect();
    let mut methods: Vec<String> = Vec::new();
    for &r in &rows {
        let m = t.text(r, "method").to_string();
        if !methods.contains(&m) {
            methods.push(m);
        }
    }
    let mut curves = Vec::new();
    let mut dropped = 0;
    for m in &methods {
        let mut time = Vec::new();
        let mut error = Vec::new();
        let mut labels = Vec::new();
        for &r in rows.iter().filter(|&&r| t.text(r, "method") == m) {
            let e = t.num(r, "error").abs();
            if e.is_nan() || e <= 0.0 {
                // An error of exactly 0 (a count statistic that matched) has no place on a log
                // axis; the caption counts such points.
                dropped += 1;
                continue;
            }
            time.push(t.num(r, "wall_s"));
            error.push(e);
            labels.push(format!("{:e}", t.num(r, "dt")));
        }
        curves.push(WorkCurve {
            label: m.clone(),
            time,
            error,
            point_labels: labels,
        });
    }
    let se: Vec<f64> = rows
        .iter()
        .map(|&r| t.num(r, "error_se"))
        .filter(|v| v.is_finite() && *v > 0.0)
        .collect();
    // Every row of the study ran the same replicas; a missing column reads as NaN.
    let replicas = rows
        .first()
        .map(|&r| t.num(r, "replicas"))
        .filter(|n| n.is_finite())
        .map(|n| n as u64);
    let floor = if se.is_empty() {
        None
    } else {
        Some(ErrorFloor {
            label: format!(
                "Monte Carlo error (1 SE{})",
                replicas.map_or(String::new(), |n| format!(", {n} replicas"))
            ),
            lower: se.iter().copied().fold(f64::INFINITY, f64::min),
            upper: se.iter().copied().fold(0.0, f64::max),
        })
    };
    let fig = WorkPrecision {
        title: format!("Work-precision: {what}"),
        x: Axis::new("wall time per ensemble", "s"),
        y: Axis::new(format!("|error| of {what}"), unit),
        curves,
        floor,
        legend: Corner::Auto,
    };
    let plot = Plot::WorkPrecision(fig);
    let drop = if dropped > 0 {
        format!(" {dropped} point(s) with an error of exactly 0 are not drawn (log axis).")
    } else {
        String::new()
    };
    Ok(Figure::new(
        plot,
        format!(
            "Absolute error of the {what} against wall time for each integrator and time step \
         (labels: dt in s), relative to the finest consistent run, with the band of Monte Carlo \
         standard errors{}: points inside the band are indistinguishable from the reference at \
         this ensemble size.{drop} Data: `reports/accuracy/accuracy.csv`.",
            replicas.map_or(String::new(), |n| format!(" ({n} replicas)"))
        ),
    ))
}

/// Work-precision of the speed along the wall. Inputs: `[reports/accuracy]`.
pub fn accuracy_wall_speed(c: &Inputs) -> Result<Figure, Error> {
    work_precision(c, "wall_speed", "speed along the wall", "cm/s")
}

/// Work-precision of the MSD at 1 s. Inputs: `[reports/accuracy]`.
pub fn accuracy_msd(c: &Inputs) -> Result<Figure, Error> {
    work_precision(c, "msd_1s", "MSD at 1 s", "cm²")
}
