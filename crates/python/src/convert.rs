//! Python values into the library's: a dict into the TOML document a scene or sweep file would
//! hold (so it is validated by the same reader, with the same messages), a scene argument into a
//! loaded scene, keyword overrides into `Overrides`, and scene errors into `SceneError`s that
//! carry the file, line and field as attributes.

use crate::SceneError;
use linkbots_scene::{LoadedScene, Overrides};
use linkbots_sim::Scheme;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::path::PathBuf;
use toml::{Table, Value};

/// A `SceneError` exception from the scene reader's error: its message is the CLI's line, and
/// `file`, `line` and `field` are attributes.
pub fn scene_err(e: linkbots_scene::SceneError) -> PyErr {
    let err = SceneError::new_err(e.to_string());
    Python::attach(|py| {
        let v = err.value(py);
        let _ = v.setattr("file", &e.file);
        let _ = v.setattr("line", e.line);
        let _ = v.setattr("field", &e.field);
    });
    err
}

/// One Python value as TOML; `at` is its dotted path, for the message of a value TOML cannot
/// hold.
fn value(v: &Bound<'_, PyAny>, at: &str) -> PyResult<Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return v
            .extract::<i64>()
            .map(Value::Integer)
            .map_err(|_| PyValueError::new_err(format!("{at}: integer out of the 64-bit range")));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return table(d, at).map(Value::Table);
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (i, item) in v.try_iter()?.enumerate() {
            out.push(value(&item?, &format!("{at}[{i}]"))?);
        }
        return Ok(Value::Array(out));
    }
    // numpy scalars and other numbers: a float if Python can make one.
    if let Ok(x) = v.call_method0("__float__").and_then(|f| f.extract::<f64>()) {
        return Ok(Value::Float(x));
    }
    Err(PyTypeError::new_err(format!(
        "{at}: a {} cannot be a scene or sweep value (allowed: bool, int, float, str, list, dict)",
        v.get_type().name()?
    )))
}

fn table(d: &Bound<'_, PyDict>, at: &str) -> PyResult<Table> {
    let mut t = Table::new();
    for (k, v) in d.iter() {
        let key: String = k.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "{at}: keys must be str, got {}",
                k.repr().map_or_else(|_| "?".into(), |r| r.to_string())
            ))
        })?;
        let path = if at.is_empty() {
            key.clone()
        } else {
            format!("{at}.{key}")
        };
        if v.is_none() {
            continue;
        }
        t.insert(key, value(&v, &path)?);
    }
    Ok(t)
}

/// A dict as the TOML document of a scene or sweep file (`what` names it in messages).
pub fn document(d: &Bound<'_, PyDict>, what: &str) -> PyResult<Table> {
    table(d, "").map_err(|e| {
        Python::attach(|py| PyTypeError::new_err(format!("{what} dict: {}", e.value(py))))
    })
}

/// A scene argument (a path, or a dict holding what the file would) as a validated scene and
/// the name its messages use (the path, or `<dict>`).
pub fn source_of(scene: &Bound<'_, PyAny>) -> PyResult<(LoadedScene, String)> {
    if let Ok(d) = scene.cast::<PyDict>() {
        let doc = document(d, "scene")?;
        let text = doc.to_string();
        let shown = "<dict>".to_string();
        // A line of the generated document would point nowhere the user wrote: a dict's
        // errors name `<dict>` and the field only.
        let sc = linkbots_scene::parse(&text, &shown, "scene").map_err(|mut e| {
            e.line = None;
            scene_err(e)
        })?;
        return Ok((LoadedScene { scene: sc, text }, shown));
    }
    let p: PathBuf = scene.extract().map_err(|_| {
        PyTypeError::new_err("scene: give a path to a scene file (str or os.PathLike) or a dict")
    })?;
    let loaded = linkbots_scene::load(&p).map_err(scene_err)?;
    Ok((loaded, p.display().to_string()))
}

/// The keyword overrides of `simulate` (the CLI's `--duration`, `--dt`, `--record-every`,
/// `--scheme`); their ranges are checked by `with_overrides`, as on the command line.
pub fn overrides(
    duration: Option<f64>,
    dt: Option<f64>,
    record_every: Option<u64>,
    scheme: Option<&str>,
) -> PyResult<Overrides> {
    let scheme = match scheme {
        None => None,
        Some(s) => Some(
            Scheme::ALL
                .iter()
                .find(|(n, _)| *n == s)
                .map(|(_, k)| *k)
                .ok_or_else(|| {
                    let names: Vec<&str> = Scheme::ALL.iter().map(|(n, _)| *n).collect();
                    PyValueError::new_err(format!("scheme = {s:?}: allowed: {}", names.join(", ")))
                })?,
        ),
    };
    Ok(Overrides {
        dt,
        duration,
        record_every,
        scheme,
    })
}
