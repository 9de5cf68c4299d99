//! The text form of a figure value for snapshot tests.
//!
//! Input is the pretty `Debug` form of a plot. Every bracketed list that holds only numbers (or
//! tuples of numbers, like wall polylines) is replaced by one summary line, and every other
//! number is rounded to 9 significant digits, so snapshots stay short, readable and stable
//! against the last-bit noise of formatting while any real change of a value shows.

/// Lists this short are written out in full (probabilities of a few classes, a point).
const SHORT: usize = 6;

/// The summarised form of `debug` (see the module docs).
pub(crate) fn summarise(debug: &str) -> String {
    let lines: Vec<&str> = debug.lines().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let l = lines[i];
        if l.trim_end().ends_with('[')
            && let Some((end, nums)) = numeric_block(&lines, i)
        {
            let indent = &l[..l.len() - l.trim_start().len()];
            let head = l.trim().trim_end_matches('[');
            let close = lines[end].trim();
            out.push(format!("{indent}{head}{}{}", stats(&nums), &close[1..]));
            i = end + 1;
            continue;
        }
        out.push(round_numbers(l));
        i += 1;
    }
    out.join("\n") + "\n"
}

/// The end line and the numbers of a list opened on line `start`, when it holds only numbers
/// (`NaN` included) and tuples of numbers.
fn numeric_block(lines: &[&str], start: usize) -> Option<(usize, Vec<f64>)> {
    let mut nums = Vec::new();
    let mut depth = 0usize;
    for (k, l) in lines.iter().enumerate().skip(start + 1) {
        let t = l.trim().trim_end_matches(',');
        match t {
            // Tuples (a polyline's points) are flattened; a nested list keeps its own line.
            "(" => depth += 1,
            ")" if depth > 0 => depth -= 1,
            "]" if depth == 0 => return Some((k, nums)),
            _ => nums.push(parse_number(t)?),
        }
    }
    None
}

fn parse_number(t: &str) -> Option<f64> {
    match t {
        "NaN" => Some(f64::NAN),
        "inf" => Some(f64::INFINITY),
        "-inf" => Some(f64::NEG_INFINITY),
        _ => t.parse().ok(),
    }
}

fn stats(v: &[f64]) -> String {
    if v.len() <= SHORT {
        let items: Vec<String> = v.iter().map(|&x| sig(x)).collect();
        return format!("[{}]", items.join(", "));
    }
    let finite: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    let min = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let max = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let sum: f64 = finite.iter().sum();
    format!(
        "[{} values ({} not finite): first {}, last {}, min {}, max {}, sum {}]",
        v.len(),
        v.len() - finite.len(),
        sig(v[0]),
        sig(v[v.len() - 1]),
        sig(min),
        sig(max),
        sig(sum)
    )
}

/// `x` to 9 significant digits.
fn sig(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return format!("{x}");
    }
    let r: f64 = format!("{x:.8e}").parse().unwrap_or(x);
    format!("{r}")
}

/// Rounds every number token of a line to 9 significant digits (field values like `diameter`).
fn round_numbers(l: &str) -> String {
    let Some((head, tail)) = l.split_once(": ") else {
        return match parse_number(l.trim().trim_end_matches(',')) {
            Some(x) => l.replace(l.trim().trim_end_matches(','), &sig(x)),
            None => l.to_string(),
        };
    };
    let t = tail.trim_end_matches(',');
    match parse_number(t) {
        Some(x) if !t.starts_with('"') => format!("{head}: {}{}", sig(x), &tail[t.len()..]),
        _ => l.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numeric_lists_become_one_line() {
        let d = "Series {\n    x: [\n        1.0,\n        2.5,\n        NaN,\n    ],\n    label: \"a\",\n}";
        let s = summarise(d);
        assert!(s.contains("    x: [1, 2.5, NaN],"), "{s}");
        assert!(s.contains("    label: \"a\","), "{s}");
        let long: String = (0..10).map(|k| format!("        {k}.0,\n")).collect();
        let s = summarise(&format!("Series {{\n    y: [\n{long}    ],\n}}"));
        assert!(
            s.contains("    y: [10 values (0 not finite): first 0, last 9, min 0, max 9, sum 45],"),
            "{s}"
        );
    }

    #[test]
    fn polylines_are_summarised_one_by_one_and_text_lists_kept() {
        let pts: String = (0..4)
            .map(|k| format!("        (\n            {k}.0,\n            1.0,\n        ),\n"))
            .collect();
        let d = format!("walls: [\n    [\n{pts}    ],\n    [\n{pts}    ],\n]");
        let s = summarise(&d);
        let line = "    [8 values (0 not finite): first 0, last 1, min 0, max 3, sum 10],";
        assert_eq!(s.matches(line).count(), 2, "{s}");
        assert!(s.starts_with("walls: [\n"), "{s}");
        let d = "classes: [\n    \"push\",\n]";
        assert_eq!(summarise(d), "classes: [\n    \"push\",\n]\n");
    }

    #[test]
    fn values_round_to_nine_digits() {
        assert_eq!(sig(59.99999999999999), "60");
        assert_eq!(sig(0.1 + 0.2), "0.3");
        assert_eq!(
            round_numbers("    diameter: 1.5000000000000002,"),
            "    diameter: 1.5,"
        );
    }
}
