//! Reading a figure's inputs: the stage's paths, analysis tables (CSV) and point files with the
//! scene they ran.

use crate::caption::fmt_num;
use crate::error::Error;
use crate::scene_draw;
use linkbots_analysis::labels::Label;
use linkbots_analysis::point::{PointData, load, point_files};
use linkbots_report::{ChainSnapshot, Series};
use linkbots_sim::scene::Wall;
use linkbots_tables::{Cell, Table};
use std::path::{Path, PathBuf};

/// What a figure reads: the input paths its stage declares, in order, and the figure's name for
/// messages.
pub struct Inputs<'a> {
    /// Input paths of the stage, absolute.
    pub paths: &'a [PathBuf],
    /// The figure's name (its output stem), for error messages.
    pub figure: &'a str,
}

impl Inputs<'_> {
    /// Input `k`, or an error saying how many the figure needs.
    pub fn input(&self, k: usize) -> Result<&Path, Error> {
        self.paths
            .get(k)
            .map(PathBuf::as_path)
            .ok_or_else(|| Error::Inputs {
                figure: self.figure.to_string(),
                need: k + 1,
                declared: self.paths.len(),
            })
    }
}

/// A table file as a figure reads it: the typed table ([`linkbots_tables::Table`], each cell
/// parsed once by polars into its schema type), looked up by column names that the schema
/// must know.
pub struct Csv {
    table: Table,
}

impl Csv {
    /// Reads a table file (CSV, or its Parquet twin); an error names the file.
    pub fn read(path: &Path) -> Result<Csv, Error> {
        Ok(Csv {
            table: Table::read(path)?,
        })
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.table.height()
    }

    /// Index of column `name`, if the table has it.
    ///
    /// A name that no analysis table can have (`linkbots_tables::schema`) is a bug in the
    /// figure, not a property of the data (every name comes from figure code, none from a
    /// user): it panics, so the figure tests fail on a renamed or mistyped column instead of
    /// drawing NaN.
    pub fn col(&self, name: &str) -> Option<usize> {
        if let Some(t) = self.table.schema() {
            assert!(
                t.knows(name),
                "a figure reads {}: {}",
                self.table.path().display(),
                t.check(name).err().unwrap_or_default()
            );
        }
        self.table.index(name)
    }

    /// Index of column `name`, or an error naming the table and the column.
    pub fn need(&self, name: &str) -> Result<usize, Error> {
        self.col(name).ok_or_else(|| Error::Column {
            path: self.table.path().to_path_buf(),
            column: name.to_string(),
        })
    }

    /// Cell as a number; NaN when null, missing or text.
    pub fn num(&self, row: usize, name: &str) -> f64 {
        self.col(name)
            .map_or(f64::NAN, |c| self.table.cell(row, c).num())
    }

    /// A text column's cell; empty when null, missing or not text.
    pub fn text(&self, row: usize, name: &str) -> &str {
        match self.col(name).map(|c| self.table.cell(row, c)) {
            Some(Cell::Text(t)) => t,
            _ => "",
        }
    }
}

/// The `points` and `runs` tables of one tables directory.
pub struct Tables {
    /// `points.csv`: one row per point.
    pub points: Csv,
    /// `runs.csv`: one row per run.
    pub runs: Csv,
}

impl Tables {
    /// Reads `DIR/points.csv` and `DIR/runs.csv`.
    pub fn read(dir: &Path) -> Result<Tables, Error> {
        Ok(Tables {
            points: Csv::read(&dir.join("points.csv"))?,
            runs: Csv::read(&dir.join("runs.csv"))?,
        })
    }

    /// Runs per point (the smallest over points, which is what limits the intervals).
    pub fn runs_per_point(&self) -> usize {
        (0..self.points.height())
            .map(|r| self.points.num(r, "runs"))
            .filter(|v| v.is_finite())
            .fold(f64::INFINITY, f64::min)
            .max(0.0) as usize
    }
}

/// One point file as the figures read it: the analysis crate's [`PointData`] (arrays and the
/// parsed scene), with the views figures need (tracks up to a time, snapshots, outlines).
pub(crate) struct Point {
    pub(crate) data: PointData,
}

pub(crate) fn load_point(path: &Path) -> Result<Point, Error> {
    Ok(Point {
        data: load(path).map_err(Error::Analysis)?,
    })
}

pub(crate) fn load_all(dir: &Path) -> Result<Vec<Point>, Error> {
    point_files(dir)
        .map_err(Error::Analysis)?
        .iter()
        .map(|p| load_point(p))
        .collect()
}

/// Point file `index` of an ensemble directory.
pub(crate) fn load_index(dir: &Path, index: usize) -> Result<Point, Error> {
    load_point(&dir.join(format!("point-{index:04}.h5")))
}

impl Point {
    pub(crate) fn d(&self) -> f64 {
        self.data.scene.physics.d
    }

    /// Run row of a seed index.
    pub(crate) fn run_of_seed(&self, seed: i64) -> Option<usize> {
        self.data.seed_index.iter().position(|&s| s == seed)
    }

    /// Frame index of time t (clamped).
    pub(crate) fn frame_at(&self, t: f64) -> usize {
        let dt = self.data.frame_dt();
        if dt.is_nan() || dt <= 0.0 {
            return 0;
        }
        ((t / dt).round().max(0.0) as usize).min(self.data.frames.saturating_sub(1))
    }

    /// Centre track of `chain` in run `r` up to time `t_max`.
    pub(crate) fn centre_track(&self, r: usize, chain: usize, t_max: f64, label: String) -> Series {
        let n = self.frame_at(t_max) + 1;
        let (x, y) = (0..n.min(self.data.frames))
            .map(|f| {
                let c = self.data.centre_at(r, f, chain);
                (c[0], c[1])
            })
            .unzip();
        Series::new(label, x, y)
    }

    /// Every bot of chain 0 in full-track run `r` at frame `f`, when full tracks exist.
    pub(crate) fn chain_at(&self, r: usize, f: usize) -> Option<(Vec<f64>, Vec<f64>)> {
        let (full, n, v) = self.data.full0.as_ref()?;
        if r >= *full || f >= self.data.frames {
            return None;
        }
        let (x, y): (Vec<f64>, Vec<f64>) = (0..*n)
            .map(|b| {
                let i = ((r * self.data.frames + f) * n + b) * 2;
                (v[i], v[i + 1])
            })
            .unzip();
        if x.iter().chain(&y).all(|v| v.is_finite()) {
            Some((x, y))
        } else {
            None
        }
    }

    pub(crate) fn snapshot(&self, r: usize, t: f64, label: String) -> Option<ChainSnapshot> {
        let f = self.frame_at(t);
        let (x, y) = self.chain_at(r, f)?;
        Some(ChainSnapshot {
            label,
            x,
            y,
            diameter: self.d(),
        })
    }

    pub(crate) fn full_runs(&self) -> usize {
        self.data.full0.as_ref().map_or(0, |f| f.0)
    }

    /// Radius of the first circular wall (the arena), when the scene has one (cm).
    pub(crate) fn arena_radius(&self) -> Option<f64> {
        self.data.scene.walls.iter().find_map(|w| match w {
            Wall::Arc { radius, .. } => Some(*radius),
            Wall::Segment { .. } => None,
        })
    }

    /// Distance between the lowest and the highest straight wall (cm): the width of a channel,
    /// the spacing z of two broken walls.
    pub(crate) fn wall_span_y(&self) -> f64 {
        let ys = self.data.scene.walls.iter().flat_map(|w| match w {
            Wall::Segment { a, b } => vec![a[1], b[1]],
            Wall::Arc { .. } => Vec::new(),
        });
        let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
            (lo.min(y), hi.max(y))
        });
        hi - lo
    }

    /// The widest gap of the scene's `[[wall]]` entries (cm; 0 without one).
    pub(crate) fn gap_width(&self) -> f64 {
        self.data
            .walls
            .iter()
            .map(|w| match w {
                linkbots_analysis::point::Wall::Segment { gap, .. } => *gap,
                linkbots_analysis::point::Wall::Arc { .. } => 0.0,
            })
            .fold(0.0, f64::max)
    }

    /// Length of the longest `[[wall]]` segment, gap included (cm).
    pub(crate) fn longest_wall(&self) -> f64 {
        self.data
            .walls
            .iter()
            .map(|w| match w {
                linkbots_analysis::point::Wall::Segment { a, b, .. } => {
                    (b[0] - a[0]).hypot(b[1] - a[1])
                }
                linkbots_analysis::point::Wall::Arc { .. } => 0.0,
            })
            .fold(0.0, f64::max)
    }

    /// Walls as polylines.
    pub(crate) fn walls(&self) -> Vec<Vec<(f64, f64)>> {
        scene_draw::wall_polylines(&self.data.scene)
    }

    /// Outline of object `o` at frame `f` of run `r` (body shape moved to the recorded pose).
    pub(crate) fn object_outline(&self, r: usize, f: usize, o: usize) -> Option<Vec<(f64, f64)>> {
        let spec = self.data.scene.objects.get(o)?;
        if o >= self.data.objects {
            return None;
        }
        scene_draw::object_outline(&spec.shape, self.data.object_at(r, f, o))
    }
}

/// The runs-table row of (point, seed).
pub(crate) fn run_row(t: &Tables, point: i64, seed: i64) -> Option<usize> {
    (0..t.runs.height()).find(|&r| {
        t.runs.num(r, "point") == point as f64 && t.runs.num(r, "seed_index") == seed as f64
    })
}

/// Runs of `sweep` that the labelled set (`data/labels/labels.csv`, labelled by eye, blind to
/// the classifiers) puts in `class` and that the classifier, through the runs table, puts there
/// too: `(point, seed, label id)`. A figure that shows an example of a class shows one of these.
pub(crate) fn agreed_runs(
    labels: &[Label],
    tables: &Tables,
    sweep: &str,
    class: &str,
    machine: impl Fn(usize) -> bool,
) -> Vec<(i64, i64, String)> {
    labels
        .iter()
        .filter(|l| l.sweep == sweep && l.label == class)
        .filter_map(|l| {
            let row = run_row(tables, l.point, l.seed)?;
            machine(row).then(|| (l.point, l.seed, l.id.clone()))
        })
        .collect()
}

/// Every bot of chain 0 of seed `seed` of a point file at the given times: recorded full
/// tracks where the file has them, otherwise the run simulated again bit-identically
/// (`linkbots_formats::replay`).
pub(crate) fn chain_snapshots(
    p: &Point,
    seed: i64,
    times: &[f64],
) -> Result<Vec<ChainSnapshot>, Error> {
    let run = linkbots_formats::replay::load_run(&p.data.path, seed as u64, false)?;
    let n = p.data.scene.linkbots.first().map_or(0, |l| l.n);
    Ok(times
        .iter()
        .filter_map(|&t| {
            let f = p.frame_at(t);
            let bots = run.bots.get(f)?;
            let (x, y): (Vec<f64>, Vec<f64>) = bots[..n.min(bots.len())]
                .iter()
                .map(|q| (q[0], q[1]))
                .unzip();
            x.iter().all(|v| v.is_finite()).then(|| ChainSnapshot {
                label: format!("t = {} s", fmt_num(p.data.time[f])),
                x,
                y,
                diameter: p.d(),
            })
        })
        .collect())
}

/// Last frame of run `r` with a finite centre position.
pub(crate) fn last_frame(p: &Point, r: usize) -> Option<usize> {
    (0..p.data.frames)
        .rev()
        .find(|&f| p.data.centre_at(r, f, 0)[0].is_finite())
}
