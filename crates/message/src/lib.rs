//! One line per message. Errors quote what the user wrote (a key, a value, a path), and TOML
//! lets a string or a quoted key hold a newline or a carriage return. Quoted as is, that breaks
//! a message over lines, which a log reader, a CI grep or a Python traceback takes for two
//! messages. [`one_line`] wraps anything displayable and writes it with every control character
//! and the two Unicode line separators escaped as Rust writes them (`\n`, `\r`, `\t`, `\u{1b}`,
//! `\u{2028}`), without allocating, so an error type's `Display` can route each quoted part, or
//! the whole message, through it. [`line_at`] gives the line of a parser's error offset, so a
//! syntax error is `FILE:LINE: message` rather than the parser's quoted line and caret.
//!
//! ```
//! use linkbots_message::one_line;
//! assert_eq!(one_line("key \"a\nb\"").to_string(), r#"key "a\nb""#);
//! assert_eq!(one_line(3.5).to_string(), "3.5");
//! ```

use std::fmt::{self, Write};

/// `value` displayed on one line: its control characters escaped, everything else as is. The
/// formatter's width, precision and flags are not applied (messages do not use them).
pub fn one_line<T: fmt::Display>(value: T) -> OneLine<T> {
    OneLine(value)
}

/// The 1-based line of byte offset `at` of `text` (the last line for an offset past the end).
pub fn line_at(text: &str, at: usize) -> usize {
    let at = at.min(text.len());
    text.as_bytes()[..at]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// What a message escapes: control characters, and the line and paragraph separators that
/// Python's `splitlines` and some terminals break lines at.
fn breaks(c: char) -> bool {
    c.is_control() || c == '\u{2028}' || c == '\u{2029}'
}

/// What [`one_line`] returns: displays its value with control characters escaped.
#[derive(Debug, Clone, Copy)]
pub struct OneLine<T>(T);

impl<T: fmt::Display> fmt::Display for OneLine<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(Escaping(f), "{}", self.0)
    }
}

/// Forwards text to a formatter, escaping control characters on the way.
struct Escaping<'a, 'b>(&'a mut fmt::Formatter<'b>);

impl Write for Escaping<'_, '_> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let mut rest = s;
        while let Some(at) = rest.find(breaks) {
            self.0.write_str(&rest[..at])?;
            let c = rest[at..].chars().next().unwrap_or_default();
            write!(self.0, "{}", c.escape_default())?;
            rest = &rest[at + c.len_utf8()..];
        }
        self.0.write_str(rest)
    }
}

#[cfg(test)]
mod tests {
    use super::one_line;

    #[test]
    fn control_characters_are_escaped_and_nothing_else_changes() {
        let cases = [
            (
                "plain: ünïcode ✓ \"quoted\" \\",
                "plain: ünïcode ✓ \"quoted\" \\",
            ),
            ("a\nb\rc\td", r"a\nb\rc\td"),
            (
                "bell\u{7} esc\u{1b} del\u{7f} nel\u{85}",
                r"bell\u{7} esc\u{1b} del\u{7f} nel\u{85}",
            ),
            ("\n", r"\n"),
            ("line\u{2028}para\u{2029}", r"line\u{2028}para\u{2029}"),
            ("", ""),
        ];
        for (raw, shown) in cases {
            let s = one_line(raw).to_string();
            assert_eq!(s, shown);
            assert!(!s.chars().any(super::breaks), "{s:?}");
        }
    }

    #[test]
    fn line_at_counts_the_newlines_before_an_offset() {
        let t = "a = 1\nb = [\nc";
        assert_eq!(super::line_at(t, 0), 1);
        assert_eq!(super::line_at(t, 5), 1);
        assert_eq!(super::line_at(t, 6), 2);
        assert_eq!(super::line_at(t, t.len()), 3);
        assert_eq!(super::line_at(t, 1000), 3);
        assert_eq!(super::line_at("", 3), 1);
    }

    #[test]
    fn a_value_written_in_pieces_is_escaped_in_every_piece() {
        struct Pieces;
        impl std::fmt::Display for Pieces {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("one\n")?;
                write!(f, "{}", 2)?;
                f.write_str("\r\n")
            }
        }
        assert_eq!(one_line(Pieces).to_string(), r"one\n2\r\n");
    }
}
