//! The analysis tables a claim reads (`<root>/<table>/{points,runs,msd,shape_modes}.csv`), and
//! the runs, points and MSD rows its selection picks.

use crate::condition::Condition;
use crate::error::Error;
use crate::spec::Selection;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One CSV file: header and cells as text.
#[derive(Debug)]
pub struct Csv {
    /// The file.
    pub path: PathBuf,
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Csv {
    fn read(path: &Path, id: &str) -> Result<Csv, Error> {
        let (header, rows) = linkbots_analysis::csv::read(path).map_err(|source| Error::Table {
            id: id.to_string(),
            source: Box::new(source),
        })?;
        Ok(Csv {
            path: path.to_path_buf(),
            header,
            rows,
        })
    }

    /// The column's index, or an error naming the file and the columns it has.
    pub fn need(&self, column: &str, id: &str) -> Result<usize, Error> {
        self.header
            .iter()
            .position(|h| h == column)
            .ok_or_else(|| Error::Data {
                id: id.to_string(),
                path: self.path.clone(),
                problem: format!("no column \"{column}\" (it has {})", self.header.join(", ")),
            })
    }

    /// The rows.
    pub fn rows(&self) -> &[Vec<String>] {
        &self.rows
    }
}

/// Every table file of one table directory that claims have asked for, read once.
#[derive(Debug, Default)]
pub struct Store {
    root: PathBuf,
    files: BTreeMap<(String, &'static str), Csv>,
}

/// One selected point: its table, its id, and its points.csv row.
#[derive(Debug, Clone)]
pub struct Point {
    /// The table.
    pub table: String,
    /// `point` column value.
    pub id: String,
    row: usize,
}

impl Store {
    /// A store over the tables under `root` (`reports/tables`).
    pub fn new(root: &Path) -> Store {
        Store {
            root: root.to_path_buf(),
            files: BTreeMap::new(),
        }
    }

    /// The file `<table>/<name>.csv`, read on first use.
    pub fn file(&mut self, table: &str, name: &'static str, id: &str) -> Result<&Csv, Error> {
        let key = (table.to_string(), name);
        if !self.files.contains_key(&key) {
            let path = self.root.join(table).join(format!("{name}.csv"));
            let csv = Csv::read(&path, id)?;
            self.files.insert(key.clone(), csv);
        }
        Ok(&self.files[&key])
    }

    /// The points of a selection, in table then file order; an error when a `select` column is
    /// missing or nothing matches (a selection that matches nothing is a typo, not "no data").
    pub fn points(&mut self, sel: &Selection, id: &str) -> Result<Vec<Point>, Error> {
        let mut out = Vec::new();
        for t in &sel.tables {
            let pts = self.file(t, "points", id)?;
            let pc = pts.need("point", id)?;
            let cols: Vec<(usize, &Vec<toml::Value>)> = sel
                .select
                .iter()
                .map(|(k, v)| pts.need(k, id).map(|c| (c, v)))
                .collect::<Result<_, _>>()?;
            for (r, row) in pts.rows.iter().enumerate() {
                if cols
                    .iter()
                    .all(|(c, vals)| vals.iter().any(|v| matches(&row[*c], v)))
                {
                    out.push(Point {
                        table: t.clone(),
                        id: row[pc].clone(),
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
        Ok(out)
    }

    /// A points.csv cell of a selected point.
    pub fn point_cell(&mut self, p: &Point, column: &str, id: &str) -> Result<String, Error> {
        let pts = self.file(&p.table, "points", id)?;
        let c = pts.need(column, id)?;
        Ok(pts.rows[p.row][c].clone())
    }

    /// The runs.csv rows of a point that meet every `among` condition, as cell vectors.
    pub fn runs(
        &mut self,
        p: &Point,
        among: &[Condition],
        id: &str,
    ) -> Result<Vec<Vec<String>>, Error> {
        let runs = self.file(&p.table, "runs", id)?;
        let pc = runs.need("point", id)?;
        let conds: Vec<(usize, &Condition)> = among
            .iter()
            .map(|c| runs.need(&c.column, id).map(|i| (i, c)))
            .collect::<Result<_, _>>()?;
        Ok(runs
            .rows
            .iter()
            .filter(|r| r[pc] == p.id && conds.iter().all(|(i, c)| c.holds(&r[*i])))
            .cloned()
            .collect())
    }

    /// The runs.csv column index of `column` in a point's table.
    pub fn runs_column(&mut self, p: &Point, column: &str, id: &str) -> Result<usize, Error> {
        self.file(&p.table, "runs", id)?.need(column, id)
    }
}

/// Whether a cell equals a select value: numbers to 1e-9 relative, text exactly.
pub fn matches(cell: &str, v: &toml::Value) -> bool {
    let num = match v {
        toml::Value::Integer(i) => Some(*i as f64),
        toml::Value::Float(f) => Some(*f),
        _ => None,
    };
    match (num, cell.parse::<f64>()) {
        (Some(a), Ok(b)) => (a - b).abs() <= 1e-9 * a.abs().max(1.0),
        (None, _) => match v {
            toml::Value::String(s) => cell == s,
            toml::Value::Boolean(b) => cell == if *b { "true" } else { "false" },
            _ => false,
        },
        _ => false,
    }
}
