//! Reading the CSV form of the tables (as polars writes them) and of the labelled set.

use crate::error::Error;

/// Splits one CSV line into cells: comma-separated, quotes around cells that contain commas or
/// quotes, a doubled quote inside quotes for a quote. An empty cell is a null.
pub fn split_line(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    out.push(cur);
    out
}

/// A whole CSV file as header and rows of cells; `Err` names the file.
///
/// A table whose CSV is missing but whose Parquet twin (`NAME.parquet`) exists is read from the
/// Parquet file: the committed study keeps its run-level tables as Parquet only
/// (`docs/data-format.md`), and every reader sees the same cells either way.
pub fn read(path: &std::path::Path) -> Result<(Vec<String>, Vec<Vec<String>>), Error> {
    let parquet = path.with_extension("parquet");
    if !path.exists() && path.extension().is_some_and(|e| e == "csv") && parquet.exists() {
        return read_parquet(&parquet);
    }
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header = lines
        .next()
        .map(split_line)
        .ok_or_else(|| Error::EmptyCsv {
            path: path.to_path_buf(),
        })?;
    let rows: Vec<Vec<String>> = lines.map(split_line).collect();
    for (i, r) in rows.iter().enumerate() {
        if r.len() != header.len() {
            return Err(Error::Cells {
                path: path.to_path_buf(),
                line: i + 2,
                cells: r.len(),
                header: header.len(),
            });
        }
    }
    Ok((header, rows))
}

/// A Parquet table as header and rows of cells, formatted so that they parse as the CSV form's
/// do: numbers in Rust's shortest round-trip form, text as is, null as an empty cell.
pub fn read_parquet(path: &std::path::Path) -> Result<(Vec<String>, Vec<Vec<String>>), Error> {
    use polars::prelude::*;
    let fail = |source| Error::ReadParquet {
        path: path.to_path_buf(),
        source,
    };
    let file = std::fs::File::open(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let df = ParquetReader::new(file).finish().map_err(fail)?;
    let header: Vec<String> = df
        .get_column_names()
        .iter()
        .map(|s| s.to_string())
        .collect();
    let mut rows = vec![Vec::with_capacity(header.len()); df.height()];
    for col in df.columns() {
        for (i, row) in rows.iter_mut().enumerate() {
            let cell = match col.get(i).map_err(fail)? {
                AnyValue::Null => String::new(),
                AnyValue::Float64(v) => format!("{v}"),
                AnyValue::Float32(v) => format!("{v}"),
                AnyValue::Int64(v) => v.to_string(),
                AnyValue::Int32(v) => v.to_string(),
                AnyValue::UInt64(v) => v.to_string(),
                AnyValue::UInt32(v) => v.to_string(),
                AnyValue::Boolean(v) => v.to_string(),
                AnyValue::String(v) => v.to_string(),
                AnyValue::StringOwned(v) => v.to_string(),
                other => other.to_string(),
            };
            row.push(cell);
        }
    }
    Ok((header, rows))
}

#[cfg(test)]
mod tests {
    use super::{read, split_line};
    use polars::prelude::*;

    #[test]
    fn a_table_reads_the_same_from_its_parquet_twin() {
        let dir = std::env::temp_dir().join(format!("linkbots-csv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("test table");
        let mut df = df!(
            "point" => [0i64, 1, 2],
            "x" => [Some(0.1), None, Some(-1.25e-300)],
            "gait" => ["translation", "a, b", "oscillation"],
        )
        .expect("test table");
        let (csv, pq) = (dir.join("runs.csv"), dir.join("runs.parquet"));
        CsvWriter::new(std::fs::File::create(&csv).expect("test table"))
            .finish(&mut df)
            .expect("test table");
        ParquetWriter::new(std::fs::File::create(&pq).expect("test table"))
            .finish(&mut df)
            .expect("test table");
        let from_csv = read(&csv).expect("test table");
        std::fs::remove_file(&csv).expect("test table");
        let from_pq = read(&csv).expect("test table");
        std::fs::remove_dir_all(&dir).expect("test table");
        assert_eq!(from_csv.0, from_pq.0);
        assert_eq!(from_csv.1.len(), 3);
        for (a, b) in from_csv.1.iter().zip(&from_pq.1) {
            for (x, y) in a.iter().zip(b) {
                match (x.parse::<f64>(), y.parse::<f64>()) {
                    (Ok(u), Ok(v)) => assert_eq!(u.to_bits(), v.to_bits(), "{x} vs {y}"),
                    _ => assert_eq!(x, y),
                }
            }
        }
    }

    #[test]
    fn quotes_commas_and_nulls() {
        assert_eq!(
            split_line(r#"a,"b, c",,"say ""hi""""#),
            vec!["a", "b, c", "", r#"say "hi""#]
        );
    }
}
