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
pub fn read(path: &std::path::Path) -> Result<(Vec<String>, Vec<Vec<String>>), Error> {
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

#[cfg(test)]
mod tests {
    use super::split_line;

    #[test]
    fn quotes_commas_and_nulls() {
        assert_eq!(
            split_line(r#"a,"b, c",,"say ""hi""""#),
            vec!["a", "b, c", "", r#"say "hi""#]
        );
    }
}
