//! The reading context and its typed readers: each takes a TOML value or table, checks its
//! type and range, and returns the value or a [`SceneError`] located at the field.

use crate::field::FieldPath;
use crate::locate;
use crate::{Problem, SceneError};
use linkbots_sim::params::{ParamSpec, Section};
use toml::{Table, Value};

/// Scene text being read, and the file name its errors carry.
pub(crate) struct Cx<'a> {
    pub(crate) text: &'a str,
    pub(crate) file: &'a str,
}

impl Cx<'_> {
    pub(crate) fn err(&self, at: &FieldPath, message: Problem) -> SceneError {
        SceneError {
            file: self.file.into(),
            line: locate::line_of(self.text, at.table, at.index, at.key.as_deref()),
            field: at.display(),
            message: Box::new(message),
        }
    }

    pub(crate) fn unknown_keys(
        &self,
        t: &Table,
        allowed: &[&str],
        at: &FieldPath,
    ) -> Result<(), SceneError> {
        for k in t.keys() {
            if !allowed.contains(&k.as_str()) {
                let mut p = at.clone();
                p.key = Some(k.clone());
                return Err(self.err(
                    &p,
                    Problem::UnknownField {
                        key: k.clone(),
                        allowed: allowed.iter().map(|a| a.to_string()).collect(),
                    },
                ));
            }
        }
        Ok(())
    }

    /// A numeric parameter of the table of specs: default when absent, else type- and
    /// range-checked.
    pub(crate) fn param(
        &self,
        t: &Table,
        s: &ParamSpec,
        at: &FieldPath,
    ) -> Result<f64, SceneError> {
        let key = s.key;
        let mut p = at.clone();
        p.key = Some(key.into());
        let v = match t.get(key) {
            None => return Ok(s.default),
            Some(v) => self.number(v, &p)?,
        };
        if !s.allows(v) {
            // A dimensionless parameter's unit "-" is not printed.
            let unit = if s.unit == "-" { "" } else { s.unit };
            return Err(self.err(
                &p,
                Problem::OutOfRange {
                    key,
                    value: v,
                    allowed: s.range_text(),
                    unit,
                },
            ));
        }
        Ok(v)
    }

    pub(crate) fn number(&self, v: &Value, at: &FieldPath) -> Result<f64, SceneError> {
        match v {
            Value::Float(f) => Ok(*f),
            Value::Integer(i) => Ok(*i as f64),
            other => Err(self.err(at, wrong_type("a number", other.type_str()))),
        }
    }

    /// A number with an explicit range (for fields that are not model parameters).
    pub(crate) fn ranged(
        &self,
        t: &Table,
        key: &'static str,
        default: f64,
        (lo, hi): (f64, f64),
        unit: &'static str,
        at: &FieldPath,
    ) -> Result<f64, SceneError> {
        let mut p = at.clone();
        p.key = Some(key.into());
        let v = match t.get(key) {
            None => return Ok(default),
            Some(v) => self.number(v, &p)?,
        };
        if !(v.is_finite() && v >= lo && v <= hi) {
            return Err(self.err(
                &p,
                Problem::OutOfRange {
                    key,
                    value: v,
                    allowed: format!("[{lo}, {hi}]"),
                    unit,
                },
            ));
        }
        Ok(v)
    }

    pub(crate) fn point(&self, v: &Value, at: &FieldPath) -> Result<[f64; 2], SceneError> {
        let arr = match v {
            Value::Array(a) if a.len() == 2 => a,
            other => {
                return Err(self.err(at, wrong_type("a point [x, y] in cm", describe(other))));
            }
        };
        let x = self.number(&arr[0], at)?;
        let y = self.number(&arr[1], at)?;
        for c in [x, y] {
            if !c.is_finite() || c.abs() > 1.0e4 {
                return Err(self.err(at, Problem::CoordinateOutOfRange { value: c }));
            }
        }
        Ok([x, y])
    }

    pub(crate) fn string<'v>(
        &self,
        t: &'v Table,
        key: &str,
        at: &FieldPath,
    ) -> Result<Option<&'v str>, SceneError> {
        let mut p = at.clone();
        p.key = Some(key.into());
        match t.get(key) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s.as_str())),
            Some(other) => Err(self.err(&p, wrong_type("a string", other.type_str()))),
        }
    }

    pub(crate) fn choice<T: Copy>(
        &self,
        t: &Table,
        key: &str,
        options: &[(&str, T)],
        default: T,
        at: &FieldPath,
    ) -> Result<T, SceneError> {
        let Some(s) = self.string(t, key, at)? else {
            return Ok(default);
        };
        match options.iter().find(|(n, _)| *n == s) {
            Some((_, v)) => Ok(*v),
            None => {
                let mut p = at.clone();
                p.key = Some(key.into());
                Err(self.err(
                    &p,
                    Problem::UnknownValue {
                        value: s.into(),
                        allowed: options.iter().map(|(n, _)| n.to_string()).collect(),
                    },
                ))
            }
        }
    }

    pub(crate) fn subtable<'v>(
        &self,
        root: &'v Table,
        key: &'static str,
    ) -> Result<Option<&'v Table>, SceneError> {
        match root.get(key) {
            None => Ok(None),
            Some(Value::Table(t)) => Ok(Some(t)),
            Some(other) => Err(self.err(
                &FieldPath::top(key),
                wrong_type(format!("a table [{key}]"), other.type_str()),
            )),
        }
    }

    pub(crate) fn array_of_tables<'v>(
        &self,
        root: &'v Table,
        key: &'static str,
    ) -> Result<Vec<&'v Table>, SceneError> {
        match root.get(key) {
            None => Ok(Vec::new()),
            Some(Value::Array(a)) => a
                .iter()
                .enumerate()
                .map(|(i, v)| match v {
                    Value::Table(t) => Ok(t),
                    other => Err(self.err(
                        &FieldPath::item(key, i, ""),
                        wrong_type(format!("a table [[{key}]]"), other.type_str()),
                    )),
                })
                .collect(),
            Some(other) => Err(self.err(
                &FieldPath::top(key),
                wrong_type(format!("[[{key}]] tables"), other.type_str()),
            )),
        }
    }
}

/// The keys of the model parameters of one section (from the parameter table).
pub(crate) fn section_keys(section: Section) -> Vec<&'static str> {
    linkbots_sim::params::PARAMS
        .iter()
        .filter(|p| p.section() == section)
        .map(|p| p.key)
        .collect()
}

/// A [`Problem::WrongType`]: what was `expected` and what was `found`.
pub(crate) fn wrong_type(expected: impl Into<String>, found: impl Into<String>) -> Problem {
    Problem::WrongType {
        expected: expected.into(),
        found: found.into(),
    }
}

/// A value's TOML type for messages, with the length of arrays.
pub(crate) fn describe(v: &Value) -> String {
    match v {
        Value::Array(a) => format!("an array of {} items", a.len()),
        other => other.type_str().to_string(),
    }
}
