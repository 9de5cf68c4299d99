//! Run-level conditions (`gait == translation`, `leave_time_s >= 0`, `transport in [push,
//! pull]`) on the cells of runs.csv. A missing cell (a null) fails every condition: a run that
//! never left the surface has no leave time, and is not "left at time >= 0".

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

    /// Whether a cell meets the condition (an empty cell never does).
    pub fn holds(&self, cell: &str) -> bool {
        if cell.is_empty() {
            return false;
        }
        let same = |v: &str| match (cell.parse::<f64>(), v.parse::<f64>()) {
            (Ok(a), Ok(b)) => a == b,
            _ => cell == v,
        };
        let num = || (cell.parse::<f64>().ok(), self.values[0].parse::<f64>().ok());
        match self.op {
            Op::Eq => same(&self.values[0]),
            Op::Ne => !same(&self.values[0]),
            Op::In => self.values.iter().any(|v| same(v)),
            Op::Lt | Op::Le | Op::Gt | Op::Ge => match num() {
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
        let c = Condition::parse("gait == translation").expect("valid");
        assert!(c.holds("translation") && !c.holds("oscillation") && !c.holds(""));
        let c = Condition::parse("status == 0").expect("valid");
        assert!(c.holds("0") && c.holds("0.0") && !c.holds("1"));
        let c = Condition::parse("leave_time_s >= 0").expect("valid");
        assert!(c.holds("3.2") && c.holds("0") && !c.holds("") && !c.holds("-1"));
        let c = Condition::parse("transport in [push, pull]").expect("valid");
        assert!(c.holds("pull") && !c.holds("pass"));
        let c = Condition::parse("gait != unclassified").expect("valid");
        assert!(c.holds("stationary") && !c.holds(""));
        assert!(Condition::parse("gait translation").is_err());
        assert!(Condition::parse("speed < fast").is_err());
        assert!(Condition::parse("x in push").is_err());
    }
}
