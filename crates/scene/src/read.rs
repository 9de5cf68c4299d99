//! The reading context and its typed readers: each takes a TOML value or table, checks its
//! type and range, and returns the value or a [`SceneError`] located at the field.

use crate::SceneError;
use crate::field::FieldPath;
use crate::locate;
use linkbots_sim::params::{ParamSpec, Section, spec};
use toml::{Table, Value};

/// Scene text being read, and the file name its errors carry.
pub(crate) struct Cx<'a> {
    pub(crate) text: &'a str,
    pub(crate) file: &'a str,
}

impl Cx<'_> {
    pub(crate) fn err(&self, at: &FieldPath, message: String) -> SceneError {
        SceneError {
            file: self.file.into(),
            line: locate::line_of(self.text, at.table, at.index, at.key.as_deref()),
            field: at.display(),
            message,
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
                    format!("unknown field `{k}`; allowed here: {}", allowed.join(", ")),
                ));
            }
        }
        Ok(())
    }

    /// A numeric parameter from the table of specs: default when absent, else type- and
    /// range-checked.
    pub(crate) fn param(
        &self,
        t: &Table,
        section: Section,
        key: &str,
        at: &FieldPath,
    ) -> Result<f64, SceneError> {
        let s: &ParamSpec = match spec(section, key) {
            Some(s) => s,
            None => {
                return Err(self.err(at, format!("internal: no parameter spec for {key}")));
            }
        };
        let mut p = at.clone();
        p.key = Some(key.into());
        let v = match t.get(key) {
            None => return Ok(s.default),
            Some(v) => self.number(v, &p)?,
        };
        if !s.allows(v) {
            let unit = if s.unit == "-" {
                String::new()
            } else {
                format!(" {}", s.unit)
            };
            return Err(self.err(
                &p,
                format!(
                    "{key} = {v}{unit} is out of range; allowed: {}{unit}",
                    s.range_text()
                ),
            ));
        }
        Ok(v)
    }

    pub(crate) fn number(&self, v: &Value, at: &FieldPath) -> Result<f64, SceneError> {
        match v {
            Value::Float(f) => Ok(*f),
            Value::Integer(i) => Ok(*i as f64),
            other => Err(self.err(at, format!("expected a number, found {}", other.type_str()))),
        }
    }

    /// A number with an explicit range (for fields that are not model parameters).
    pub(crate) fn ranged(
        &self,
        t: &Table,
        key: &str,
        default: f64,
        (lo, hi): (f64, f64),
        unit: &str,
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
                format!("{key} = {v} {unit} is out of range; allowed: [{lo}, {hi}] {unit}"),
            ));
        }
        Ok(v)
    }

    pub(crate) fn point(&self, v: &Value, at: &FieldPath) -> Result<[f64; 2], SceneError> {
        let arr = match v {
            Value::Array(a) if a.len() == 2 => a,
            other => {
                return Err(self.err(
                    at,
                    format!("expected a point [x, y] in cm, found {}", describe(other)),
                ));
            }
        };
        let x = self.number(&arr[0], at)?;
        let y = self.number(&arr[1], at)?;
        for c in [x, y] {
            if !c.is_finite() || c.abs() > 1.0e4 {
                return Err(self.err(at, format!("coordinate {c} cm outside [-1e4, 1e4] cm")));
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
            Some(other) => {
                Err(self.err(&p, format!("expected a string, found {}", other.type_str())))
            }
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
                let names: Vec<&str> = options.iter().map(|(n, _)| *n).collect();
                Err(self.err(
                    &p,
                    format!("unknown value \"{s}\"; allowed: {}", names.join(", ")),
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
                format!("expected a table [{key}], found {}", other.type_str()),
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
                        format!("expected a table [[{key}]], found {}", other.type_str()),
                    )),
                })
                .collect(),
            Some(other) => Err(self.err(
                &FieldPath::top(key),
                format!("expected [[{key}]] tables, found {}", other.type_str()),
            )),
        }
    }
}

/// The keys of the model parameters of one section (from the parameter table).
pub(crate) fn section_keys(section: Section) -> Vec<&'static str> {
    linkbots_sim::params::PARAMS
        .iter()
        .filter(|p| p.section == section)
        .map(|p| p.key)
        .collect()
}

/// A value's TOML type for messages, with the length of arrays.
pub(crate) fn describe(v: &Value) -> String {
    match v {
        Value::Array(a) => format!("an array of {} items", a.len()),
        other => other.type_str().to_string(),
    }
}
