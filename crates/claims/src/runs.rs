//! A probability statement over runs held in memory, not read from runs.csv: the event and
//! `among` conditions of a `probability` claim, counted the way [`crate::evaluate`] counts them
//! (a run is in the denominator when every `among` condition holds, a hit when every event
//! condition holds too; a missing cell fails every condition). `linkbots design` states its
//! targets with it, so a design goal and a claim read the same words the same way.

use crate::condition::Condition;
use linkbots_tables::Cell;

/// Which side of the threshold the probability must be on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Side {
    /// p >= threshold.
    Above(f64),
    /// p <= threshold.
    Below(f64),
}

impl Side {
    /// The threshold.
    pub fn threshold(self) -> f64 {
        match self {
            Side::Above(t) | Side::Below(t) => t,
        }
    }

    /// `p - t` for `above`, `t - p` for `below`: positive when p is on the required side.
    pub fn margin(self, p: f64) -> f64 {
        match self {
            Side::Above(t) => p - t,
            Side::Below(t) => t - p,
        }
    }
}

/// The event and the runs it is counted among (`among` defaults to `status == 0`).
#[derive(Debug, Clone, PartialEq)]
pub struct RunStatement {
    /// Conditions that make a run a hit.
    pub event: Vec<Condition>,
    /// Conditions that put a run in the denominator.
    pub among: Vec<Condition>,
}

impl RunStatement {
    /// Parses the condition lists; `among = None` means `["status == 0"]`. `Err` names the
    /// condition at fault and what is allowed.
    pub fn parse(event: &[String], among: Option<&[String]>) -> Result<RunStatement, String> {
        if event.is_empty() {
            return Err("`event` needs at least one condition".into());
        }
        let parse = |v: &[String]| -> Result<Vec<Condition>, String> {
            v.iter().map(|c| Condition::parse(c)).collect()
        };
        let among = match among {
            Some(a) => parse(a)?,
            None => vec![Condition::parse("status == 0")?],
        };
        Ok(RunStatement {
            event: parse(event)?,
            among,
        })
    }

    /// Every column the statement reads.
    pub fn columns(&self) -> Vec<&str> {
        let mut c: Vec<&str> = self
            .event
            .iter()
            .chain(&self.among)
            .map(|c| c.column.as_str())
            .collect();
        c.sort_unstable();
        c.dedup();
        c
    }

    /// `(in the denominator, a hit)` for one run, `cell(column)` giving its cell.
    pub fn classify<'a>(&self, cell: impl Fn(&str) -> Cell<'a>) -> (bool, bool) {
        let among = self.among.iter().all(|c| c.holds(cell(&c.column)));
        (
            among,
            among && self.event.iter().all(|c| c.holds(cell(&c.column))),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_like_a_probability_claim() {
        let s = RunStatement::parse(&["gap_outcome == blocked".into()], None).expect("valid");
        use Cell::{Int, Null, Text};
        let runs = [
            [("status", Int(0)), ("gap_outcome", Text("blocked"))],
            [("status", Int(0)), ("gap_outcome", Text("passed"))],
            [("status", Int(2)), ("gap_outcome", Text("blocked"))],
            [("status", Int(0)), ("gap_outcome", Null)],
        ];
        let got: Vec<(bool, bool)> = runs
            .iter()
            .map(|r| s.classify(|c| r.iter().find(|(k, _)| *k == c).map_or(Null, |x| x.1)))
            .collect();
        assert_eq!(
            got,
            [(true, true), (true, false), (false, false), (true, false)]
        );
        assert_eq!(s.columns(), ["gap_outcome", "status"]);
        assert!(RunStatement::parse(&[], None).is_err());
        assert!(RunStatement::parse(&["gait translation".into()], None).is_err());
        assert_eq!(Side::Below(0.2).margin(0.1), 0.1);
        assert!(Side::Above(0.9).margin(0.8) < 0.0);
    }
}
