//! Throughput of the standard scenes, from the results files of `benches/run-all.sh`.

use crate::error::Error;
use crate::{Figure, Inputs};
use linkbots_report::{Axis, Corner, ErrorSeries, Plot};
use std::path::PathBuf;

/// Throughput of the standard scenes on 1 and 2 threads. Inputs: `[benches/results]`.
pub fn performance(c: &Inputs) -> Result<Figure, Error> {
    // The newest results file of benches/run-all.sh.
    let dir = c.input(0)?;
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|source| Error::Read {
            path: dir.to_path_buf(),
            source,
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    files.sort();
    let file = files
        .last()
        .ok_or_else(|| Error::Data(format!("{}: no results CSV", dir.display())))?;
    // measurement,scene,threads,isa,repeat,value,unit
    let t = linkbots_tables::Table::read_as(file, None)?;
    let (m, sc, th, va) = (
        t.need("measurement")?,
        t.need("scene")?,
        t.need("threads")?,
        t.need("value")?,
    );
    let mut by: std::collections::BTreeMap<String, Vec<(f64, f64)>> = Default::default();
    for r in 0..t.height() {
        if t.cell(r, m).to_string() != "bench" {
            continue;
        }
        let (t_, v) = (t.cell(r, th).num(), t.cell(r, va).num());
        if !(t_.is_finite() && v.is_finite()) {
            continue;
        }
        by.entry(t.cell(r, sc).to_string())
            .or_default()
            .push((t_, v));
    }
    if by.is_empty() {
        return Err(Error::Data(format!("{}: no bench rows", file.display())));
    }
    let mut series = Vec::new();
    let mut facts = Vec::new();
    for (scene, vals) in &by {
        let mut xs = Vec::new();
        let (mut y, mut lo, mut hi) = (Vec::new(), Vec::new(), Vec::new());
        for t in [1.0, 2.0] {
            let mut v: Vec<f64> = vals.iter().filter(|p| p.0 == t).map(|p| p.1).collect();
            if v.is_empty() {
                continue;
            }
            v.sort_by(f64::total_cmp);
            xs.push(t);
            y.push(v[v.len() / 2] / 1e6);
            lo.push(v[0] / 1e6);
            hi.push(v[v.len() - 1] / 1e6);
        }
        let at = |t: f64| xs.iter().position(|&x| x == t).map(|i| y[i]);
        if let Some(one) = at(1.0) {
            facts.push(match at(2.0) {
                Some(two) => format!(
                    "{scene} {} (x{} on 2 threads)",
                    crate::caption::fmt_num(one),
                    crate::caption::fmt_num(two / one)
                ),
                None => format!("{scene} {}", crate::caption::fmt_num(one)),
            });
        }
        series.push(ErrorSeries::new(scene.clone(), xs, y, lo, hi));
    }
    // Results files are named DATE-MACHINE.csv by benches/run-all.sh.
    let name = file
        .file_stem()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let machine = name.splitn(4, '-').nth(3).unwrap_or("an unnamed machine");
    let fig = linkbots_report::SeriesWithErrors {
        title: "Throughput of the standard scenes (linkbots bench)".into(),
        x: Axis::dimensionless("threads"),
        y: Axis::new("throughput", "10⁶ bot-steps/s"),
        series,
        legend: Corner::Auto,
        x_whole: true,
        ..Default::default()
    };
    Ok(Figure::new(
        Plot::SeriesWithErrors(fig),
        format!(
            "Bot-steps per second of the standard scenes on 1 and 2 threads (median and range of the \
         repeats in {name}.csv, measured by benches/run-all.sh on {machine}). Median on 1 thread, \
         in 10⁶ bot-steps/s: {}. Details in docs/performance.md.",
            facts.join("; ")
        ),
    ))
}
