//! Tidy tables with polars: building them from rows, the phase diagram (a group-by over
//! points), and writing each as Parquet and CSV.

use crate::analyze::{Options, PointOut, Row, V, analyze_point};
use crate::error::Error;
use crate::point::{load, point_files};
use crate::stats::wilson;
use polars::prelude::*;
use std::path::{Path, PathBuf};

/// What `analyze_dir` did.
#[derive(Debug, Clone)]
pub struct Report {
    /// Files written.
    pub written: Vec<PathBuf>,
    /// Notes (analyses skipped and why), one line each.
    pub notes: Vec<String>,
    /// Point files read.
    pub points: usize,
    /// Runs read.
    pub runs: usize,
    /// The phase-diagram table, for printing (None without gaits).
    pub phase: Option<DataFrame>,
}

/// A DataFrame from rows whose columns may differ: columns in first-seen order, a missing cell
/// or a non-finite float is null. A column's type is that of its first non-missing cell; a cell
/// of another type (never produced by this crate) is null too.
pub fn frame(rows: &[Row]) -> PolarsResult<DataFrame> {
    let mut names: Vec<String> = Vec::new();
    for r in rows {
        for (k, _) in r {
            if !names.contains(k) {
                names.push(k.clone());
            }
        }
    }
    let cell = |r: &Row, k: &str| r.iter().find(|(n, _)| n == k).map(|(_, v)| v.clone());
    let mut cols = Vec::new();
    for k in &names {
        let first = rows.iter().find_map(|r| cell(r, k));
        let name: PlSmallStr = k.as_str().into();
        let col = match first {
            Some(V::I(_)) => {
                let v: Vec<Option<i64>> = rows
                    .iter()
                    .map(|r| match cell(r, k) {
                        Some(V::I(x)) => Some(x),
                        _ => None,
                    })
                    .collect();
                Column::new(name, v)
            }
            Some(V::S(_)) => {
                let v: Vec<Option<String>> = rows
                    .iter()
                    .map(|r| match cell(r, k) {
                        Some(V::S(x)) => Some(x),
                        _ => None,
                    })
                    .collect();
                Column::new(name, v)
            }
            _ => {
                let v: Vec<Option<f64>> = rows
                    .iter()
                    .map(|r| match cell(r, k) {
                        Some(V::F(x)) if x.is_finite() => Some(x),
                        _ => None,
                    })
                    .collect();
                Column::new(name, v)
            }
        };
        cols.push(col);
    }
    DataFrame::new(rows.len(), cols)
}

/// The gait phase diagram over (theta_c, alpha_s): gait counts of every point with those two
/// values summed ([`group_cells`]), then probabilities with Wilson intervals and the most likely
/// gait. `None` when the points table has no gait columns.
pub fn phase_diagram(points: &DataFrame) -> PolarsResult<Option<DataFrame>> {
    let need = [
        "linkbot0.theta_c",
        "linkbot0.alpha_s",
        "n_translation",
        "n_oscillation",
        "n_stationary",
    ];
    if need.iter().any(|c| points.column(c).is_err()) {
        return Ok(None);
    }
    let g = group_cells(points)?;
    let ints = |name: &str| -> PolarsResult<Vec<i64>> {
        let c = g.column(name)?.cast(&DataType::Int64)?;
        let ca = c.i64()?;
        Ok((0..ca.len()).map(|i| ca.get(i).unwrap_or(0)).collect())
    };
    let n = ints("runs")?;
    let mut cols: Vec<Column> = g.columns().to_vec();
    let names = ["translation", "oscillation", "stationary"];
    let mut counts = Vec::new();
    for name in names {
        let k = ints(&format!("n_{name}"))?;
        let w: Vec<(f64, f64, f64)> = k
            .iter()
            .zip(&n)
            .map(|(&k, &n)| wilson(k.max(0) as usize, n.max(0) as usize))
            .collect();
        for (suffix, pick) in [("", 0), ("_lo", 1), ("_hi", 2)] {
            let v: Vec<Option<f64>> = w
                .iter()
                .map(|t| {
                    let x = [t.0, t.1, t.2][pick];
                    x.is_finite().then_some(x)
                })
                .collect();
            cols.push(Column::new(format!("p_{name}{suffix}").into(), v));
        }
        counts.push(k);
    }
    let dominant: Vec<Option<String>> = (0..g.height())
        .map(|r| {
            let best = (0..3).max_by_key(|&j| counts[j][r])?;
            (n[r] > 0).then(|| names[best].to_string())
        })
        .collect();
    cols.push(Column::new("dominant_gait".into(), dominant));
    Ok(Some(DataFrame::new(g.height(), cols)?))
}

/// The points with a gait count (`gait_classified` not null) grouped by (theta_c, alpha_s) in
/// ascending order (a missing value first): per cell the number of points (`points`, u32 like
/// a polars count) and the sums of `gait_classified` (as `runs`) and of the three gait counts
/// (i64). A plain group-by, so the crate needs only eager polars (no `lazy` feature: about 4
/// minutes less of every clean build, `docs/dependencies.md`).
fn group_cells(points: &DataFrame) -> PolarsResult<DataFrame> {
    let floats = |name: &str| -> PolarsResult<Vec<Option<f64>>> {
        let c = points.column(name)?.cast(&DataType::Float64)?;
        let ca = c.f64()?;
        Ok((0..ca.len()).map(|i| ca.get(i)).collect())
    };
    let ints = |name: &str| -> PolarsResult<Vec<Option<i64>>> {
        let c = points.column(name)?.cast(&DataType::Int64)?;
        let ca = c.i64()?;
        Ok((0..ca.len()).map(|i| ca.get(i)).collect())
    };
    let (tc, al) = (floats("linkbot0.theta_c")?, floats("linkbot0.alpha_s")?);
    let classified = ints("gait_classified")?;
    let point = ints("point")?;
    let counts = [
        ints("n_translation")?,
        ints("n_oscillation")?,
        ints("n_stationary")?,
    ];
    // Key order: None before every number, numbers by total order (the sort polars applies).
    let key = |v: Option<f64>| {
        v.map(|x| (1u8, OrderedF64(x)))
            .unwrap_or((0, OrderedF64(0.0)))
    };
    let mut cells: std::collections::BTreeMap<_, Cell> = std::collections::BTreeMap::new();
    for r in 0..points.height() {
        let Some(n) = classified[r] else { continue };
        let cell = cells.entry((key(tc[r]), key(al[r]))).or_insert(Cell {
            theta_c: tc[r],
            alpha_s: al[r],
            points: 0,
            sums: [0; 4],
        });
        cell.points += u32::from(point[r].is_some());
        cell.sums[0] += n;
        for (k, c) in counts.iter().enumerate() {
            cell.sums[k + 1] += c[r].unwrap_or(0);
        }
    }
    let col_f = |name: &str, pick: fn(&Cell) -> Option<f64>| {
        Column::new(name.into(), cells.values().map(pick).collect::<Vec<_>>())
    };
    let col_i = |name: &str, k: usize| {
        Column::new(
            name.into(),
            cells.values().map(|c| c.sums[k]).collect::<Vec<i64>>(),
        )
    };
    let cols = vec![
        col_f("linkbot0.theta_c", |c| c.theta_c),
        col_f("linkbot0.alpha_s", |c| c.alpha_s),
        Column::new(
            "points".into(),
            cells.values().map(|c| c.points).collect::<Vec<u32>>(),
        ),
        col_i("runs", 0),
        col_i("n_translation", 1),
        col_i("n_oscillation", 2),
        col_i("n_stationary", 3),
    ];
    DataFrame::new(cells.len(), cols)
}

/// One (theta_c, alpha_s) cell while grouping: its keys, its point count and the sums of
/// `gait_classified` and the three gait counts.
struct Cell {
    theta_c: Option<f64>,
    alpha_s: Option<f64>,
    points: u32,
    sums: [i64; 4],
}

/// An f64 ordered by `total_cmp`, for grouping keys.
#[derive(Clone, Copy, Debug)]
struct OrderedF64(f64);

impl PartialEq for OrderedF64 {
    fn eq(&self, o: &Self) -> bool {
        self.0.total_cmp(&o.0).is_eq()
    }
}

impl Eq for OrderedF64 {}

impl PartialOrd for OrderedF64 {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}

impl Ord for OrderedF64 {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0)
    }
}

fn write(
    df: &mut DataFrame,
    dir: &Path,
    name: &str,
    written: &mut Vec<PathBuf>,
) -> Result<(), Error> {
    for ext in ["parquet", "csv"] {
        let p = dir.join(format!("{name}.{ext}"));
        let tmp = dir.join(format!("{name}.{ext}.partial"));
        // Encoded in memory, then written with one call: the file system's own error (a full
        // disk, a read-only directory) reaches the message as itself, where polars' Parquet
        // writer would turn it into "Invalid thrift: transport error".
        let mut bytes = Vec::new();
        let res = if ext == "csv" {
            CsvWriter::new(&mut bytes).finish(df).map(|_| ())
        } else {
            ParquetWriter::new(&mut bytes).finish(df).map(|_| ())
        };
        res.map_err(|source| Error::Write {
            path: p.clone(),
            source,
        })?;
        // A failed write leaves nothing behind: the partial file goes too.
        let put = std::fs::write(&tmp, &bytes)
            .map_err(|source| Error::Create {
                path: p.clone(),
                source,
            })
            .and_then(|()| {
                std::fs::rename(&tmp, &p).map_err(|source| Error::Rename {
                    path: p.clone(),
                    source,
                })
            });
        if let Err(e) = put {
            let _ = std::fs::remove_file(&tmp);
            return Err(e);
        }
        written.push(p);
    }
    Ok(())
}

/// The tables of one ensemble, in memory: what [`analyze_dir`] writes (the Python bindings
/// hand them to polars as they are, without files).
#[derive(Debug, Clone)]
pub struct Tables {
    /// `(name, table)` in the order they are written: `points`, then `runs`, `msd`,
    /// `survival`, `shape_modes` where they have columns, then `phase` with gaits.
    pub tables: Vec<(&'static str, DataFrame)>,
    /// Notes (analyses skipped and why), one line each.
    pub notes: Vec<String>,
    /// Point files read.
    pub points: usize,
    /// Runs read.
    pub runs: usize,
}

/// Analyses every point file of the ensemble in `dir` into its tables ([`Tables`]).
pub fn analyze_tables(dir: &Path, o: &Options) -> Result<Tables, Error> {
    let files = point_files(dir)?;
    let mut all: Vec<PointOut> = Vec::new();
    let mut runs = 0;
    for f in &files {
        let p = load(f)?;
        runs += p.runs;
        all.push(analyze_point(&p, o)?);
    }
    let pl = Error::Tables;
    let points = frame(&all.iter().map(|a| a.point.clone()).collect::<Vec<_>>()).map_err(pl)?;
    let cat = |pick: &dyn Fn(&PointOut) -> &Vec<Row>| -> Vec<Row> {
        all.iter().flat_map(|a| pick(a).iter().cloned()).collect()
    };
    let phase = phase_diagram(&points).map_err(pl)?;
    let mut tables = vec![("points", points)];
    for (name, df) in [
        ("runs", frame(&cat(&|a| &a.runs)).map_err(pl)?),
        ("msd", frame(&cat(&|a| &a.msd)).map_err(pl)?),
        ("survival", frame(&cat(&|a| &a.survival)).map_err(pl)?),
        ("shape_modes", frame(&cat(&|a| &a.modes)).map_err(pl)?),
    ] {
        if df.width() > 0 {
            tables.push((name, df));
        }
    }
    if let Some(ph) = phase {
        tables.push(("phase", ph));
    }
    let mut notes: Vec<String> = all.iter().flat_map(|a| a.notes.iter().cloned()).collect();
    notes.dedup();
    Ok(Tables {
        tables,
        notes,
        points: files.len(),
        runs,
    })
}

/// Analyses every point file of the ensemble in `dir` and writes the tables into `out`:
/// `runs`, `points`, `msd`, `survival`, `shape_modes` and (with gaits) `phase`, each `.parquet`
/// and `.csv`. Every error is one line naming the file and the problem.
pub fn analyze_dir(dir: &Path, out: &Path, o: &Options) -> Result<Report, Error> {
    let mut t = analyze_tables(dir, o)?;
    std::fs::create_dir_all(out).map_err(|source| Error::CreateDir {
        path: out.to_path_buf(),
        source,
    })?;
    let mut written = Vec::new();
    for (name, df) in t.tables.iter_mut() {
        write(df, out, name, &mut written)?;
    }
    let phase = t
        .tables
        .iter()
        .find(|(n, _)| *n == "phase")
        .map(|(_, df)| df.clone());
    Ok(Report {
        written,
        notes: t.notes,
        points: t.points,
        runs: t.runs,
        phase,
    })
}
