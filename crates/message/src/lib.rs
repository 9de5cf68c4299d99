//! One line per message. Errors quote what the user wrote (a key, a value, a path), and TOML
//! lets a string or a quoted key hold a newline or a carriage return. Quoted as is, that breaks
//! a message over lines, which a log reader, a CI grep or a Python traceback takes for two
//! messages. [`one_line`] wraps anything displayable and writes it with every control character
//! escaped the way Rust and TOML write it (`\n`, `\r`, `\t`, `\u{1b}`), and without allocating,
//! so an error type's `Display` can route each quoted part, or the whole message, through it.
//!
//! ```
//! use linkbots_message::one_line;
//! assert_eq!(one_line("key \"a\nb\"").to_string(), r#"key "a\nb""#);
//! assert_eq!(one_line(3.5).to_string(), "3.5");
//! ```

use std::fmt::{self, Write};

/// `value` displayed on one line: its control characters escaped, everything else as is.
pub fn one_line<T: fmt::Display>(value: T) -> OneLine<T> {
    OneLine(value)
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
        while let Some(at) = rest.find(char::is_control) {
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
            ("", ""),
        ];
        for (raw, shown) in cases {
            let s = one_line(raw).to_string();
            assert_eq!(s, shown);
            assert!(!s.chars().any(char::is_control), "{s:?}");
        }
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
