//! Finds the line of a field in scene text, so errors can point at it.
//!
//! The `toml` crate's parsed tables carry no spans, so this scans the text: it tracks `[table]`
//! and `[[table]]` headers (counting repeats of array tables), then looks for `key =` inside the
//! right table, also inside inline tables. Good for the hand-written files linkbots expects; when
//! a field cannot be found the header's line is given instead.

/// 1-based line containing byte `offset`.
pub fn line_of_offset(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// The header a line opens, if any: (name, is_array_table).
fn header(line: &str) -> Option<(&str, bool)> {
    let t = line.trim();
    let (inner, array) = if let Some(r) = t.strip_prefix("[[") {
        (r.split("]]").next()?, true)
    } else if let Some(r) = t.strip_prefix('[') {
        (r.split(']').next()?, false)
    } else {
        return None;
    };
    Some((inner.trim(), array))
}

/// Whether `line` assigns `key` (at the start or inside an inline table).
fn assigns(line: &str, key: &str) -> bool {
    let code = line.split('#').next().unwrap_or("");
    code.match_indices(key).any(|(i, _)| {
        let before = code[..i].chars().last();
        let after = code[i + key.len()..].trim_start();
        matches!(before, None | Some(' ' | '\t' | '{' | ',')) && after.starts_with('=')
    })
}

/// Line of `key` inside table `table` (the `index`-th one for array tables); `None` table means
/// the top level before any header.
pub fn line_of(
    text: &str,
    table: Option<&str>,
    index: Option<usize>,
    key: Option<&str>,
) -> Option<usize> {
    let mut seen: usize = 0;
    let mut in_target = table.is_none();
    let mut header_line = None;
    for (n, line) in text.lines().enumerate() {
        if let Some((name, array)) = header(line) {
            in_target = false;
            if Some(name) == table {
                let this = if array {
                    seen += 1;
                    seen - 1
                } else {
                    0
                };
                if index.is_none_or(|i| i == this) {
                    in_target = true;
                    header_line = Some(n + 1);
                }
            }
            continue;
        }
        if in_target
            && let Some(k) = key
            && assigns(line, k)
        {
            return Some(n + 1);
        }
    }
    header_line
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_keys_in_array_tables_and_inline_tables() {
        let text = "name = \"x\"\n[integrator]\ndt = 1\n[[linkbot]]\nn = 7\n[[linkbot]]\nn = 8\njitter = { shape = 3 }\n";
        assert_eq!(line_of(text, Some("integrator"), None, Some("dt")), Some(3));
        assert_eq!(line_of(text, Some("linkbot"), Some(1), Some("n")), Some(7));
        assert_eq!(
            line_of(text, Some("linkbot"), Some(1), Some("shape")),
            Some(8)
        );
        assert_eq!(
            line_of(text, Some("linkbot"), Some(0), Some("theta_c")),
            Some(4)
        );
        assert_eq!(line_of(text, None, None, Some("name")), Some(1));
    }
}
