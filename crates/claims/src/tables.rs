//! The analysis tables a claim reads (`<root>/<table>/{points,runs,msd,shape_modes}.csv`), typed
//! by their schema ([`linkbots_tables::Table`]), and the runs, points and MSD rows its selection
//! picks.

use crate::condition::Condition;
use crate::error::Error;
use crate::spec::Selection;
use linkbots_tables::{Cell, Table};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The index of `column` in `t`, or an error naming the claim, the file and the columns it has.
pub fn need(t: &Table, column: &str, id: &str) -> Result<usize, Error> {
    t.index(column).ok_or_else(|| Error::Data {
        id: id.to_string(),
        path: t.path().to_path_buf(),
        problem: format!("no column \"{column}\" (it has {})", t.names().join(", ")),
    })
}

/// Every table file of one table directory that claims have asked for, read once.
#[derive(Debug, Default)]
pub struct Store {
    root: PathBuf,
    files: BTreeMap<(String, &'static str), Table>,
    /// Failed runs of each point read since the last [`Store::take_failed`], by (table, point).
    failed: BTreeMap<(String, i64), usize>,
}

/// One selected point: its table, its id, and its points.csv row.
#[derive(Debug, Clone)]
pub struct Point {
    /// The table.
    pub table: String,
    /// `point` column value.
    pub id: i64,
    row: usize,
}

/// A points.csv cell kept past the table's borrow: its number (NaN for text or null) and its
/// text as the CSV has it (for grouping text levels and for the report).
#[derive(Debug, Clone, PartialEq)]
pub struct Level {
    /// The number.
    pub num: f64,
    /// The text.
    pub text: String,
}

impl Level {
    fn of(c: Cell) -> Level {
        Level {
            num: c.num(),
            text: c.to_string(),
        }
    }

    /// The same level: numbers to 1e-9 relative, text exactly.
    pub fn same(&self, o: &Level) -> bool {
        if self.num.is_nan() || o.num.is_nan() {
            self.text == o.text
        } else {
            (self.num - o.num).abs() <= 1e-9 * self.num.abs().max(1.0)
        }
    }
}

impl Store {
    /// A store over the tables under `root` (`reports/tables`).
    pub fn new(root: &Path) -> Store {
        Store {
            root: root.to_path_buf(),
            files: BTreeMap::new(),
            failed: BTreeMap::new(),
        }
    }

    /// The failed runs of the points read since the last call (each point counted once), and
    /// a fresh count from here on: what one claim rests on.
    pub fn take_failed(&mut self) -> usize {
        std::mem::take(&mut self.failed).values().sum()
    }

    /// Notes point `p`'s failed runs (its points.csv `failed_runs`; tables without the column
    /// count none).
    fn note_failed(&mut self, p: &Point, id: &str) -> Result<(), Error> {
        let pts = self.file(&p.table, "points", id)?;
        let failed = pts
            .index("failed_runs")
            .and_then(|c| pts.cell(p.row, c).int())
            .unwrap_or(0);
        self.failed
            .insert((p.table.clone(), p.id), failed.max(0) as usize);
        Ok(())
    }

    /// The file `<table>/<name>.csv`, read on first use.
    pub fn file(&mut self, table: &str, name: &'static str, id: &str) -> Result<&Table, Error> {
        let key = (table.to_string(), name);
        if !self.files.contains_key(&key) {
            let path = self.root.join(table).join(format!("{name}.csv"));
            let t = Table::read(&path).map_err(|source| Error::Table {
                id: id.to_string(),
                source: Box::new(source),
            })?;
            self.files.insert(key.clone(), t);
        }
        Ok(&self.files[&key])
    }

    /// The points of a selection, in table then file order; an error when a `select` column is
    /// missing or nothing matches (a selection that matches nothing is a typo, not "no data").
    pub fn points(&mut self, sel: &Selection, id: &str) -> Result<Vec<Point>, Error> {
        let mut out = Vec::new();
        for t in &sel.tables {
            let pts = self.file(t, "points", id)?;
            let pc = need(pts, "point", id)?;
            let cols: Vec<(usize, &Vec<toml::Value>)> = sel
                .select
                .iter()
                .map(|(k, v)| need(pts, k, id).map(|c| (c, v)))
                .collect::<Result<_, _>>()?;
            for r in 0..pts.height() {
                if cols
                    .iter()
                    .all(|(c, vals)| vals.iter().any(|v| matches(pts.cell(r, *c), v)))
                {
                    let Some(point) = pts.cell(r, pc).int() else {
                        continue;
                    };
                    out.push(Point {
                        table: t.clone(),
                        id: point,
                        row: r,
                    });
                }
            }
        }
        if out.is_empty() {
            return Err(Error::Data {
                id: id.to_string(),
                path: self.root.join(&sel.tables[0]).join("points.csv"),
                problem: format!("no point matches select {:?}", sel.select),
            });
        }
        // Every claim reads its points through here, whatever it reads of them (runs, cells,
        // the MSD table): each selected point's failed runs count for the claim.
        for p in &out {
            self.note_failed(p, id)?;
        }
        Ok(out)
    }

    /// A points.csv cell of a selected point.
    pub fn point_cell(&mut self, p: &Point, column: &str, id: &str) -> Result<Level, Error> {
        let pts = self.file(&p.table, "points", id)?;
        let c = need(pts, column, id)?;
        Ok(Level::of(pts.cell(p.row, c)))
    }

    /// A point's runs.csv table and its rows that meet every `among` condition.
    pub fn runs(
        &mut self,
        p: &Point,
        among: &[Condition],
        id: &str,
    ) -> Result<(&Table, Vec<usize>), Error> {
        let runs = self.file(&p.table, "runs", id)?;
        let pc = need(runs, "point", id)?;
        let conds: Vec<(usize, &Condition)> = among
            .iter()
            .map(|c| need(runs, &c.column, id).map(|i| (i, c)))
            .collect::<Result<_, _>>()?;
        let rows = (0..runs.height())
            .filter(|&r| {
                runs.cell(r, pc).int() == Some(p.id)
                    && conds.iter().all(|(i, c)| c.holds(runs.cell(r, *i)))
            })
            .collect();
        Ok((runs, rows))
    }
}

/// Whether a cell equals a select value: numbers to 1e-9 relative, text exactly.
pub fn matches(cell: Cell, v: &toml::Value) -> bool {
    Level::of(cell).matches(v)
}

impl Level {
    /// Whether the level equals a select or reference value: numbers to 1e-9 relative, text
    /// exactly.
    pub fn matches(&self, v: &toml::Value) -> bool {
        let num = match v {
            toml::Value::Integer(i) => Some(*i as f64),
            toml::Value::Float(f) => Some(*f),
            _ => None,
        };
        match (num, self.num) {
            (Some(a), b) if !b.is_nan() => (a - b).abs() <= 1e-9 * a.abs().max(1.0),
            (None, _) => match v {
                toml::Value::String(s) => self.text == *s,
                toml::Value::Boolean(b) => self.text == if *b { "true" } else { "false" },
                _ => false,
            },
            _ => false,
        }
    }
}

impl std::fmt::Display for Level {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}
