//! One table file read into typed columns: the CSV form as polars writes it, or its Parquet
//! twin.
//!
//! Why typed at the reader: a cell is parsed once, by polars, into the type the schema gives
//! its column ([`crate::schema`]); a file whose column holds the wrong type fails here, naming
//! the file and the column, instead of turning into NaN in a figure. Readers look cells up by
//! column index after checking the name once ([`Table::need`]).

use crate::schema::{self, Kind};
use polars::prelude::*;
use std::fmt;
use std::path::{Path, PathBuf};

/// Why a table could not be read.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The file could not be opened or read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// polars could not parse it (its message on one line: polars quotes the offending bytes,
    /// newlines included, and adds a paragraph on the offset).
    #[error("{}: not a readable table: {}", path.display(), one_line(source))]
    Parse {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: PolarsError,
    },
    /// The file has no header line.
    #[error("{}: empty table (no header line)", path.display())]
    Empty {
        /// The file.
        path: PathBuf,
    },
    /// A column holds cells of another type than the schema's.
    #[error("{}: column \"{column}\" is {} in the schema of {table}.csv but the file holds {found}", path.display(), kind.word())]
    Type {
        /// The file.
        path: PathBuf,
        /// The schema table.
        table: &'static str,
        /// The column.
        column: String,
        /// The schema's kind.
        kind: Kind,
        /// What polars found (its dtype).
        found: String,
    },
    /// A header cell holds a control character (a quoted newline): no column of ours has one,
    /// and every message that lists the columns must stay one line.
    #[error("{}: column name {name:?} holds a control character: not a table linkbots wrote", path.display())]
    ColumnName {
        /// The file.
        path: PathBuf,
        /// The name, as read.
        name: String,
    },
    /// A reader asked for a column the file does not have.
    #[error("{}: no column \"{column}\" (it has {})", path.display(), known.join(", "))]
    Column {
        /// The file.
        path: PathBuf,
        /// The column asked for.
        column: String,
        /// The columns the file has.
        known: Vec<String>,
    },
}

/// One column's cells; a missing cell is `None`.
#[derive(Debug, Clone, PartialEq)]
enum Values {
    Int(Vec<Option<i64>>),
    Float(Vec<Option<f64>>),
    Text(Vec<Option<String>>),
}

/// One cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell<'a> {
    /// Missing (an empty CSV cell, a Parquet null).
    Null,
    /// An integer column's cell.
    Int(i64),
    /// A float column's cell (always finite: the writers store non-finite values as null).
    Float(f64),
    /// A text column's cell.
    Text(&'a str),
}

impl Cell<'_> {
    /// The cell as a number: integers and floats as they are, text that is a number (a scene
    /// parameter column can hold both), NaN otherwise.
    pub fn num(self) -> f64 {
        match self {
            Cell::Int(v) => v as f64,
            Cell::Float(v) => v,
            Cell::Text(t) => t.parse().unwrap_or(f64::NAN),
            Cell::Null => f64::NAN,
        }
    }

    /// The cell as an integer, when it is one (a float column's integral value counts).
    pub fn int(self) -> Option<i64> {
        match self {
            Cell::Int(v) => Some(v),
            Cell::Float(v) if v.fract() == 0.0 && v.abs() < 9.007_199_254_740_992e15 => {
                Some(v as i64)
            }
            _ => None,
        }
    }

    /// Whether the cell is missing.
    pub fn is_null(self) -> bool {
        self == Cell::Null
    }
}

/// The cell as the CSV file has it: floats in the shortest form that reads back to the same
/// value, as polars writes them (`11.0`, `4.3e-6`), text as is, null as nothing.
impl fmt::Display for Cell<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Cell::Null => Ok(()),
            Cell::Int(v) => write!(f, "{v}"),
            Cell::Float(v) => f.write_str(zmij::Buffer::new().format(*v)),
            Cell::Text(t) => f.write_str(t),
        }
    }
}

/// A table file: its column names and typed cells.
#[derive(Debug, Clone)]
pub struct Table {
    path: PathBuf,
    schema: Option<&'static schema::Table>,
    names: Vec<String>,
    cols: Vec<Values>,
    height: usize,
}

impl Table {
    /// Reads `path`, typed by the schema of the analysis table its stem names (`runs.csv` by
    /// [`schema::RUNS`]); a file of no analysis table is typed as polars infers it. A table
    /// whose CSV is missing but whose Parquet twin (`NAME.parquet`) exists is read from the
    /// Parquet file: the committed study keeps its run-level tables as Parquet only
    /// (`docs/data-format.md`), and every reader sees the same cells either way.
    pub fn read(path: &Path) -> Result<Table, Error> {
        let schema = path
            .file_stem()
            .and_then(|s| s.to_str())
            .and_then(schema::table);
        Table::read_as(path, schema)
    }

    /// Reads `path` typed by `schema` (none: as polars infers it).
    pub fn read_as(path: &Path, schema: Option<&'static schema::Table>) -> Result<Table, Error> {
        let parquet = path.with_extension("parquet");
        let df =
            if !path.exists() && path.extension().is_some_and(|e| e == "csv") && parquet.exists() {
                read_parquet(&parquet)?
            } else {
                read_csv(path, schema)?
            };
        if df.width() == 0 {
            return Err(Error::Empty {
                path: path.to_path_buf(),
            });
        }
        let shown = path.to_path_buf();
        let mut names = Vec::with_capacity(df.width());
        let mut cols = Vec::with_capacity(df.width());
        for c in df.columns() {
            let name = c.name().to_string();
            if name.chars().any(char::is_control) {
                return Err(Error::ColumnName { path: shown, name });
            }
            let kind = schema.and_then(|t| t.kind(&name));
            cols.push(values(&shown, schema, &name, kind, c)?);
            names.push(name);
        }
        Ok(Table {
            path: shown,
            schema,
            names,
            cols,
            height: df.height(),
        })
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The schema the table was typed by.
    pub fn schema(&self) -> Option<&'static schema::Table> {
        self.schema
    }

    /// The column names, in file order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The index of column `name`, if the file has it.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The index of column `name`, or an error naming the file and the columns it has.
    pub fn need(&self, name: &str) -> Result<usize, Error> {
        self.index(name).ok_or_else(|| Error::Column {
            path: self.path.clone(),
            column: name.to_string(),
            known: self.names.clone(),
        })
    }

    /// The cell of column `col` (an index from [`Table::index`]) in row `row`; `Null` outside
    /// the table.
    pub fn cell(&self, row: usize, col: usize) -> Cell<'_> {
        let Some(v) = self.cols.get(col) else {
            return Cell::Null;
        };
        match v {
            Values::Int(v) => v.get(row).copied().flatten().map_or(Cell::Null, Cell::Int),
            Values::Float(v) => v
                .get(row)
                .copied()
                .flatten()
                .map_or(Cell::Null, Cell::Float),
            Values::Text(v) => v
                .get(row)
                .and_then(Option::as_deref)
                .map_or(Cell::Null, Cell::Text),
        }
    }

    /// The cell of column `name` in row `row`; `Null` when the file has no such column.
    pub fn get(&self, row: usize, name: &str) -> Cell<'_> {
        self.index(name).map_or(Cell::Null, |c| self.cell(row, c))
    }
}

fn read_csv(path: &Path, schema: Option<&'static schema::Table>) -> Result<DataFrame, Error> {
    let parse = |source| Error::Parse {
        path: path.to_path_buf(),
        source,
    };
    let file = std::fs::File::open(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    if file.metadata().is_ok_and(|m| m.len() == 0) {
        return Err(Error::Empty {
            path: path.to_path_buf(),
        });
    }
    // Text columns are read as text (a point name "1" stays "1"; names the file lacks are
    // ignored). Every other column is inferred from every row, not the first 100, and then
    // checked against its kind ([`values`]), so a wrong type is named in our words.
    let overwrite: Schema = schema
        .map(|t| {
            t.columns
                .iter()
                .filter(|c| c.kind == Kind::Text)
                .map(|c| (c.name.into(), DataType::String))
                .collect()
        })
        .unwrap_or_default();
    CsvReadOptions::default()
        .with_has_header(true)
        .with_infer_schema_length(None)
        .with_schema_overwrite(Some(Arc::new(overwrite)))
        .into_reader_with_file_handle(file)
        .finish()
        .map_err(parse)
}

fn read_parquet(path: &Path) -> Result<DataFrame, Error> {
    let file = std::fs::File::open(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    ParquetReader::new(file)
        .finish()
        .map_err(|source| Error::Parse {
            path: path.to_path_buf(),
            source,
        })
}

/// One column's cells in the type its `kind` says: an integer column stays integers, a float
/// or parameter column of integers becomes floats, a column with no cell at all (inferred as
/// text) becomes nulls of the kind's type.
fn values(
    path: &Path,
    schema: Option<&'static schema::Table>,
    name: &str,
    kind: Option<Kind>,
    c: &Column,
) -> Result<Values, Error> {
    let parse = |source| Error::Parse {
        path: path.to_path_buf(),
        source,
    };
    let s = c.as_materialized_series();
    let ints = || -> Result<Vec<Option<i64>>, Error> {
        let s = s.cast(&DataType::Int64).map_err(parse)?;
        let ca = s.i64().map_err(parse)?;
        Ok((0..ca.len()).map(|i| ca.get(i)).collect())
    };
    let floats = || -> Result<Vec<Option<f64>>, Error> {
        let ca = s.f64().map_err(parse)?;
        Ok((0..ca.len()).map(|i| ca.get(i)).collect())
    };
    let text = || -> Result<Vec<Option<String>>, Error> {
        let ca = s.str().map_err(parse)?;
        Ok((0..ca.len())
            .map(|i| ca.get(i).map(str::to_string))
            .collect())
    };
    let all_null = s.null_count() == s.len();
    let wrong = || Error::Type {
        path: path.to_path_buf(),
        table: schema.map_or("", |t| t.name),
        column: name.to_string(),
        kind: kind.unwrap_or(Kind::Param),
        found: s.dtype().to_string(),
    };
    let int_dtype = s.dtype().is_integer();
    Ok(match (kind, s.dtype()) {
        (Some(Kind::Int), _) if int_dtype => Values::Int(ints()?),
        (Some(Kind::Int), _) if all_null => Values::Int(vec![None; s.len()]),
        (Some(Kind::Int), _) => return Err(wrong()),
        (Some(Kind::Float | Kind::Param) | None, DataType::Float64) => Values::Float(floats()?),
        (Some(Kind::Float | Kind::Param), _) if int_dtype => {
            Values::Float(ints()?.into_iter().map(|o| o.map(|v| v as f64)).collect())
        }
        (Some(Kind::Float), _) if all_null => Values::Float(vec![None; s.len()]),
        (Some(Kind::Float), _) => return Err(wrong()),
        (_, DataType::String) => Values::Text(text()?),
        (None, _) if int_dtype => Values::Int(ints()?),
        _ if all_null => Values::Text(vec![None; s.len()]),
        _ => return Err(wrong()),
    })
}

/// `e`'s message on one line, at most 300 characters: an error is one line naming the file.
fn one_line(e: &PolarsError) -> String {
    let text = e.to_string();
    let mut words = text.split_whitespace().collect::<Vec<_>>().join(" ");
    if words.chars().count() > 300 {
        words = words.chars().take(300).collect::<String>() + "...";
    }
    words
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("linkbots-tables-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_table_reads_the_same_from_its_parquet_twin() {
        let dir = scratch("twin");
        let mut df = df!(
            "point" => [0i64, 1, 2],
            "seed_index" => [3i64, 4, 5],
            "v_angle_end_deg" => [Some(0.1), None, Some(-1.25e-300)],
            "gait" => ["translation", "a, b", "say \"hi\""],
        )
        .unwrap();
        let (csv, pq) = (dir.join("runs.csv"), dir.join("runs.parquet"));
        CsvWriter::new(std::fs::File::create(&csv).unwrap())
            .finish(&mut df)
            .unwrap();
        ParquetWriter::new(std::fs::File::create(&pq).unwrap())
            .finish(&mut df)
            .unwrap();
        let from_csv = Table::read(&csv).unwrap();
        std::fs::remove_file(&csv).unwrap();
        let from_pq = Table::read(&csv).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(from_csv.names, from_pq.names);
        assert_eq!(from_csv.cols, from_pq.cols);
        assert_eq!(from_csv.height(), 3);
        let g = from_csv.need("gait").unwrap();
        assert_eq!(from_csv.cell(1, g), Cell::Text("a, b"));
        assert_eq!(from_csv.cell(2, g), Cell::Text("say \"hi\""));
        let v = from_csv.need("v_angle_end_deg").unwrap();
        assert_eq!(from_csv.cell(1, v), Cell::Null);
        assert_eq!(
            from_csv.cell(2, v).num().to_bits(),
            (-1.25e-300f64).to_bits()
        );
        assert_eq!(from_csv.get(0, "point"), Cell::Int(0));
    }

    #[test]
    fn cells_read_as_the_csv_has_them() {
        let dir = scratch("text");
        let csv = dir.join("points.csv");
        std::fs::write(
            &csv,
            "point,file,point_name,linkbot0.n,object.0.shape,runs,duration_s\n\
             0,point-0000.h5,,11.0,\"cross\",8,60.0\n\
             1,point-0001.h5,b,4.3e-6,,8,\n",
        )
        .unwrap();
        let t = Table::read(&csv).unwrap();
        let shown: Vec<String> = (0..t.names().len())
            .map(|c| t.cell(0, c).to_string())
            .collect();
        assert_eq!(
            shown,
            ["0", "point-0000.h5", "", "11.0", "cross", "8", "60.0"]
        );
        assert_eq!(t.get(1, "linkbot0.n").to_string(), "4.3e-6");
        assert_eq!(t.get(1, "duration_s"), Cell::Null);
        assert_eq!(t.get(1, "runs").int(), Some(8));
        // An integer column that holds a fraction is the file's fault, named as such.
        std::fs::write(&csv, "point,runs\n0,8.5\n").unwrap();
        let e = Table::read(&csv).unwrap_err().to_string();
        assert!(e.contains("points.csv") && e.contains("\"runs\""), "{e}");
        // A missing column names what the file has.
        std::fs::write(&csv, "point,runs\n0,8\n").unwrap();
        let e = Table::read(&csv)
            .unwrap()
            .need("gait")
            .unwrap_err()
            .to_string();
        assert!(e.contains("no column \"gait\" (it has point, runs)"), "{e}");
        std::fs::write(&csv, "").unwrap();
        assert!(matches!(Table::read(&csv), Err(Error::Empty { .. })));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
