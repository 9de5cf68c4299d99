//! Run-level conditions (`gait == translation`, `leave_time_s >= 0`, `transport in [push,
//! pull]`) on the cells of runs.csv. A missing cell (a null) fails every condition: a run that
//! never left the surface has no leave time, and is not "left at time >= 0".

use linkbots_tables::Cell;

/// One condition on a column.
#[derive(Debug, Clone, PartialEq)]
pub struct Condition {
    /// The runs.csv column.
    pub column: String,
    op: Op,
    values: Vec<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Op {
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
    In,
}

impl Condition {
    /// Parses `column op value`; `Err` says what is allowed.
    pub fn parse(text: &str) -> Result<Condition, String> {
        let ops = [
            (" in ", Op::In),
            ("==", Op::Eq),
            ("!=", Op::Ne),
            ("<=", Op::Le),
            (">=", Op::Ge),
            ("<", Op::Lt),
            (">", Op::Gt),
        ];
        for (tok, op) in ops {
            if let Some((col, val)) = text.split_once(tok) {
                let (col, val) = (col.trim(), val.trim());
                if col.is_empty() || val.is_empty() {
                    break;
                }
                let values: Vec<String> = if op == Op::In {
                    let inner = val
                        .strip_prefix('[')
                        .and_then(|v| v.strip_suffix(']'))
                        .ok_or_else(|| {
                            format!("\"{text}\": `in` needs a list, as in `col in [a, b]`")
                        })?;
                    inner.split(',').map(|s| s.trim().to_string()).collect()
                } else {
                    vec![val.to_string()]
                };
                if matches!(op, Op::Lt | Op::Le | Op::Gt | Op::Ge)
                    && values[0].parse::<f64>().is_err()
                {
                    return Err(format!("\"{text}\": {tok} needs a number"));
                }
                return Ok(Condition {
                    column: col.to_string(),
                    op,
                    values,
                });
            }
        }
        Err(format!(
            "\"{text}\" is not a condition: write `column op value` with op one of ==, !=, <, <=, >, >=, in"
        ))
    }

    /// The condition as written (normalised spacing).
    pub fn text(&self) -> String {
        let op = match self.op {
            Op::Eq => "==",
            Op::Ne => "!=",
            Op::Lt => "<",
            Op::Le => "<=",
            Op::Gt => ">",
            Op::Ge => ">=",
            Op::In => "in",
        };
        if self.op == Op::In {
            format!("{} in [{}]", self.column, self.values.join(", "))
        } else {
            format!("{} {op} {}", self.column, self.values[0])
        }
    }

    /// Whether a cell meets the condition (a null never does). A number is compared as a
    /// number with a value that is one, and by its CSV text with one that is not; a text cell
    /// that is a number (a scene parameter column can hold both) as a number too.
    pub fn holds(&self, cell: Cell) -> bool {
        let x = match cell {
            Cell::Null => return false,
            Cell::Int(_) | Cell::Float(_) => Some(cell.num()),
            Cell::Text(t) => t.parse::<f64>().ok(),
        };
        let same = |v: &str| match (x, v.parse::<f64>()) {
            (Some(a), Ok(b)) => a == b,
            _ => match cell {
                Cell::Text(t) => t == v,
                _ => cell.to_string() == v,
            },
        };
        match self.op {
            Op::Eq => same(&self.values[0]),
            Op::Ne => !same(&self.values[0]),
            Op::In => self.values.iter().any(|v| same(v)),
            Op::Lt | Op::Le | Op::Gt | Op::Ge => match (x, self.values[0].parse::<f64>().ok()) {
                (Some(a), Some(b)) => match self.op {
                    Op::Lt => a < b,
                    Op::Le => a <= b,
                    Op::Gt => a > b,
                    _ => a >= b,
                },
                _ => false,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_evaluates() {
        use Cell::{Float, Int, Null, Text};
        let c = Condition::parse("gait == translation").expect("valid");
        assert!(c.holds(Text("translation")) && !c.holds(Text("oscillation")) && !c.holds(Null));
        let c = Condition::parse("status == 0").expect("valid");
        assert!(c.holds(Int(0)) && c.holds(Float(0.0)) && c.holds(Text("0.0")) && !c.holds(Int(1)));
        let c = Condition::parse("leave_time_s >= 0").expect("valid");
        assert!(c.holds(Float(3.2)) && c.holds(Int(0)) && !c.holds(Null) && !c.holds(Float(-1.0)));
        assert!(!c.holds(Text("never")));
        let c = Condition::parse("transport in [push, pull]").expect("valid");
        assert!(c.holds(Text("pull")) && !c.holds(Text("pass")));
        let c = Condition::parse("gait != unclassified").expect("valid");
        assert!(c.holds(Text("stationary")) && !c.holds(Null));
        // A number against a word compares the number's CSV text: never equal.
        let c = Condition::parse("n == seven").expect("valid");
        assert!(
            !c.holds(Float(7.0))
                && Condition::parse("n != seven")
                    .expect("valid")
                    .holds(Float(7.0))
        );
        assert!(Condition::parse("gait translation").is_err());
        assert!(Condition::parse("speed < fast").is_err());
        assert!(Condition::parse("x in push").is_err());
    }
}
