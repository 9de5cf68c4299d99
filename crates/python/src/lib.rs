//! `linkbots._native`: the Python bindings' compiled half. Every function calls the same
//! library function as the matching CLI command (never the binary), so a run or an ensemble
//! made from Python is the same bytes as one made by `linkbots simulate` / `ensemble run`.
//! The Python half (`python/linkbots/__init__.py`) wraps these in typed, documented calls.
//!
//! How data crosses: trajectories as numpy arrays that take ownership of the Rust vectors (the
//! one copy is the interleaving of x and y into positions); tables as Arrow IPC streams in
//! memory, which polars reads without a file; errors as the exceptions below, carrying the
//! library's one-line message (`file:line: field: message`, with the allowed range).

// pyo3's macros expand to unsafe FFI glue; no code of this crate is unsafe.
#![allow(unsafe_code)]

mod convert;

use convert::{document, overrides, scene_err, source_of};
use linkbots_ensemble::{Options, Progress};
use numpy::{PyArray1, PyArrayMethods};
use polars::prelude::{DataFrame, IpcStreamWriter, SerWriter};
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, mpsc};
use std::time::Duration;

create_exception!(
    _native,
    LinkbotsError,
    PyException,
    "Base class of every linkbots error: the message is the library's one line, naming the file, the field and what is allowed."
);
create_exception!(
    _native,
    SceneError,
    LinkbotsError,
    "A scene (file or dict) or an override is invalid: `file:line: field: message` with the allowed range."
);
create_exception!(
    _native,
    SweepError,
    LinkbotsError,
    "A sweep (file or dict) is invalid, or names a scene that is."
);
create_exception!(
    _native,
    EnsembleError,
    LinkbotsError,
    "An ensemble cannot run or resume in its directory (a lock of another sweep, a stale block, a write that failed)."
);
create_exception!(
    _native,
    SimulationError,
    LinkbotsError,
    "A run cannot start (no non-overlapping initial condition)."
);
create_exception!(
    _native,
    RunFileError,
    LinkbotsError,
    "A run or point file cannot be read as one."
);
create_exception!(
    _native,
    AnalysisError,
    LinkbotsError,
    "The analysis of an ensemble directory failed (no point files, an unreadable one, a bad option)."
);
create_exception!(
    _native,
    ClaimsError,
    LinkbotsError,
    "The claims stage cannot be evaluated (manifest, profile, claims file or tables)."
);
create_exception!(
    _native,
    FigureError,
    LinkbotsError,
    "A figure cannot be built from its inputs (unknown name, missing or malformed table)."
);

/// A dict of numpy arrays and fields describing one run (the Python `Run` wraps it).
fn run_dict<'py>(
    py: Python<'py>,
    time: Vec<f64>,
    positions: Vec<f64>,
    headings: Vec<f64>,
    objects: Vec<f64>,
    bots: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let frames = time.len();
    let n_obj = if frames == 0 {
        0
    } else {
        objects.len() / (frames * 3)
    };
    let d = PyDict::new(py);
    d.set_item("times", PyArray1::from_vec(py, time))?;
    d.set_item(
        "positions",
        PyArray1::from_vec(py, positions).reshape([frames, bots, 2])?,
    )?;
    d.set_item(
        "headings",
        PyArray1::from_vec(py, headings).reshape([frames, bots])?,
    )?;
    d.set_item(
        "objects",
        PyArray1::from_vec(py, objects).reshape([frames, n_obj, 3])?,
    )?;
    Ok(d)
}

/// `linkbots simulate`: one run of `scene` (a path or a dict), optionally written to `out`.
#[pyfunction]
#[pyo3(signature = (scene, seed, replica=0, duration=None, dt=None, record_every=None, scheme=None, out=None))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    scene: &Bound<'py, PyAny>,
    seed: u64,
    replica: u64,
    duration: Option<f64>,
    dt: Option<f64>,
    record_every: Option<u64>,
    scheme: Option<String>,
    out: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let ov = overrides(duration, dt, record_every, scheme.as_deref())?;
    let (loaded, shown) = source_of(scene)?;
    // The overrides are checked here, so that their errors are SceneErrors with the field;
    // what `run_scene` can still refuse is the initial condition.
    let sc = linkbots_scene::with_overrides(loaded.scene, &ov).map_err(scene_err)?;
    let text = loaded.text;
    let (plan, track) = py
        .detach(|| linkbots_formats::run_file::run_scene(&sc, &shown, seed, replica))
        .map_err(SimulationError::new_err)?;
    // A failed run's file is written too (status "failed"): its frames come back to Python
    // with `failure` set, and the caller decides.
    if let Some(o) = &out {
        let info = linkbots_formats::run_file::RunInfo {
            scene_file: &shown,
            scene_text: &text,
            seed,
            replica,
        };
        py.detach(|| linkbots_formats::run_file::write_run(&plan, &track, &info, o))
            .map_err(RunFileError::new_err)?;
    }
    let bots = plan.topo.bots;
    let failure = track.failure;
    let steps: Vec<i64> = track.steps.iter().map(|&s| s as i64).collect();
    let time: Vec<f64> = track.steps.iter().map(|&s| s as f64 * plan.dt).collect();
    let mut positions = Vec::with_capacity(track.x.len() * 2);
    for (x, y) in track.x.iter().zip(&track.y) {
        positions.push(*x);
        positions.push(*y);
    }
    let d = run_dict(py, time, positions, track.phi, track.objects, bots)?;
    d.set_item("steps", PyArray1::from_vec(py, steps))?;
    d.set_item("dt", plan.dt)?;
    d.set_item("seed", seed)?;
    d.set_item("replica", replica)?;
    d.set_item("scene_text", text)?;
    d.set_item("scene_file", shown)?;
    d.set_item("chains", plan.topo.chain_len.clone())?;
    d.set_item("file", out)?;
    match failure {
        Some(f) => {
            let fd = PyDict::new(py);
            fd.set_item("kind", f.kind.name())?;
            fd.set_item("step", f.step)?;
            fd.set_item("time", f.step as f64 * plan.dt)?;
            fd.set_item("bot", f.bot)?;
            d.set_item("failure", fd)?;
        }
        None => d.set_item("failure", py.None())?,
    }
    Ok(d)
}

/// `linkbots export`'s reader: a run file, or run `seed` of point `point` of an ensemble
/// directory (recorded, or simulated again bit-identically).
#[pyfunction]
#[pyo3(signature = (path, point=None, seed=None, resimulate=false))]
fn load<'py>(
    py: Python<'py>,
    path: PathBuf,
    point: Option<usize>,
    seed: Option<u64>,
    resimulate: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let run = py
        .detach(|| linkbots_formats::export::load_input(&path, point, seed, resimulate))
        .map_err(RunFileError::new_err)?;
    let bots = run.bots.first().map_or(0, Vec::len);
    let positions: Vec<f64> = run.bots.iter().flatten().flatten().copied().collect();
    let headings: Vec<f64> = run.heading.iter().flatten().copied().collect();
    let objects: Vec<f64> = run.objects.iter().flatten().flatten().copied().collect();
    let dt = run.scene.integrator.dt;
    let d = run_dict(py, run.time, positions, headings, objects, bots)?;
    d.set_item("dt", dt)?;
    d.set_item("seed", run.seed)?;
    d.set_item(
        "source",
        match run.source {
            linkbots_formats::replay::Source::Recorded => "recorded",
            linkbots_formats::replay::Source::Resimulated => "resimulated",
            linkbots_formats::replay::Source::RunFile { .. } => "run file",
        },
    )?;
    d.set_item("file", path)?;
    Ok(d)
}

/// What the worker thread of [`ensemble`] hands back.
type Outcome = Result<linkbots_ensemble::Summary, linkbots_ensemble::Error>;

/// `linkbots ensemble run`: every (point, seed) of `sweep` into `out`, resuming what is there.
/// The runs go on a worker thread with the GIL released; this thread wakes every 100 ms to
/// report progress and to check for Ctrl-C, which stops the run cleanly (blocks in flight are
/// written; the next call resumes after them) and is then raised as `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(signature = (sweep, out, seeds=None, threads=None, progress=None))]
fn ensemble<'py>(
    py: Python<'py>,
    sweep: &Bound<'py, PyAny>,
    out: PathBuf,
    seeds: Option<u64>,
    threads: Option<usize>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    if threads == Some(0) {
        return Err(PyValueError::new_err(
            "threads = 0: allowed: 1 or more (None for all cores)",
        ));
    }
    let sw = if let Ok(d) = sweep.cast::<PyDict>() {
        let root = document(d, "sweep")?;
        linkbots_ensemble::sweep::parse_document(root, Path::new("<dict>"), seeds)
    } else {
        let p: PathBuf = sweep.extract()?;
        linkbots_ensemble::load(&p, seeds)
    }
    .map_err(|e| SweepError::new_err(e.to_string()))?;
    let cancel = Arc::new(AtomicBool::new(false));
    let opts = Options {
        threads,
        shard: None,
        created: None,
        cancel: Some(cancel.clone()),
    };
    let latest: Mutex<Option<Progress>> = Mutex::new(None);
    let mut interrupted: Option<PyErr> = None;
    let outcome: Outcome = std::thread::scope(|s| {
        let (tx, rx) = mpsc::channel::<Outcome>();
        let (sw, out, opts, latest) = (&sw, &out, &opts, &latest);
        s.spawn(move || {
            let r = linkbots_ensemble::run(sw, out, opts, &|p| {
                if let Ok(mut l) = latest.lock() {
                    *l = Some(p.clone());
                }
            });
            let _ = tx.send(r);
        });
        let mut rx = rx;
        let mut shown = u64::MAX;
        loop {
            let (got, back) = py.detach(move || {
                let got = rx.recv_timeout(Duration::from_millis(100));
                (got, rx)
            });
            rx = back;
            if let Some(cb) = &progress {
                let p = latest.lock().ok().and_then(|l| l.clone());
                if let Some(p) = p
                    && p.runs_done != shown
                {
                    shown = p.runs_done;
                    let r = cb.call1((
                        p.runs_done,
                        p.runs_total,
                        p.bot_steps,
                        p.elapsed.as_secs_f64(),
                    ));
                    if let Err(e) = r
                        && interrupted.is_none()
                    {
                        cancel.store(true, Ordering::Relaxed);
                        interrupted = Some(e);
                    }
                }
            }
            if interrupted.is_none()
                && let Err(e) = py.check_signals()
            {
                cancel.store(true, Ordering::Relaxed);
                interrupted = Some(e);
            }
            match got {
                Ok(r) => break r,
                Err(mpsc::RecvTimeoutError::Timeout) => continue,
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    break Err(linkbots_ensemble::Error::Io {
                        path: out.clone(),
                        action: "ensemble worker stopped without a result",
                        source: std::io::Error::other("worker thread panicked"),
                    });
                }
            }
        }
    });
    if let Some(e) = interrupted {
        return Err(e);
    }
    let sum = outcome.map_err(|e| EnsembleError::new_err(e.to_string()))?;
    let d = PyDict::new(py);
    d.set_item("dir", &out)?;
    d.set_item("points", sw.points.len())?;
    d.set_item("seeds", sw.seeds)?;
    d.set_item("runs_done", sum.runs_done)?;
    d.set_item("runs_skipped", sum.runs_skipped)?;
    d.set_item("blocks_run", sum.blocks_run)?;
    d.set_item("blocks_skipped", sum.blocks_skipped)?;
    d.set_item("bot_steps", sum.bot_steps)?;
    d.set_item("seconds", sum.elapsed.as_secs_f64())?;
    d.set_item("partials_removed", sum.partials_removed)?;
    let failed = PyList::empty(py);
    for f in &sum.failed {
        let fd = PyDict::new(py);
        fd.set_item("point", f.point)?;
        fd.set_item("seed_index", f.seed_index)?;
        fd.set_item("status", f.status)?;
        fd.set_item("step", f.step)?;
        fd.set_item("bot", f.bot)?;
        failed.append(fd)?;
    }
    d.set_item("failed", failed)?;
    d.set_item("points_written", sum.points_written)?;
    Ok(d)
}

/// A table as an Arrow IPC stream in memory (what polars' `read_ipc_stream` reads).
fn ipc<'py>(py: Python<'py>, df: &mut DataFrame, name: &str) -> PyResult<Bound<'py, PyBytes>> {
    let mut buf: Vec<u8> = Vec::new();
    IpcStreamWriter::new(&mut buf)
        .finish(df)
        .map_err(|e| AnalysisError::new_err(format!("table {name}: {e}")))?;
    Ok(PyBytes::new(py, &buf))
}

/// `linkbots analyze DIR`, in memory: every table of the ensemble in `dir` as Arrow IPC bytes,
/// by name, plus the notes.
#[pyfunction]
#[pyo3(signature = (dir, lags=30, only=None))]
fn analyze<'py>(
    py: Python<'py>,
    dir: PathBuf,
    lags: usize,
    only: Option<Vec<String>>,
) -> PyResult<Bound<'py, PyDict>> {
    use linkbots_analysis::analyze::Analysis;
    if lags == 0 {
        return Err(PyValueError::new_err("lags = 0: need at least one lag"));
    }
    let mut o = linkbots_analysis::Options {
        lags,
        ..Default::default()
    };
    for name in only.unwrap_or_default() {
        o.only.push(Analysis::parse(name.trim()).ok_or_else(|| {
            PyValueError::new_err(format!(
                "only = {name:?}: unknown analysis (allowed: msd, gait, escape, transport, shape)"
            ))
        })?);
    }
    let t = py
        .detach(|| linkbots_analysis::analyze_tables(&dir, &o))
        .map_err(|e| AnalysisError::new_err(e.to_string()))?;
    let tables = PyDict::new(py);
    for (name, mut df) in t.tables {
        tables.set_item(name, ipc(py, &mut df, name)?)?;
    }
    let d = PyDict::new(py);
    d.set_item("tables", tables)?;
    d.set_item("notes", t.notes)?;
    d.set_item("points", t.points)?;
    d.set_item("runs", t.runs)?;
    Ok(d)
}

/// `linkbots claims --profile P`: every reading's verdict table, as the CSV text the claims
/// stage writes (`reports/claims*.csv`), with the reading's label and source. Writes nothing.
#[pyfunction]
#[pyo3(signature = (manifest, profile, only=None))]
fn claims(
    py: Python<'_>,
    manifest: PathBuf,
    profile: String,
    only: Option<Vec<String>>,
) -> PyResult<Vec<(String, String, String)>> {
    let only = only.unwrap_or_default();
    py.detach(|| {
        let (st, ins, _) = linkbots_study::claims::locate(&manifest, &profile)?;
        let readings = linkbots_study::claims::evaluate_all(&st, &ins, &only)?;
        Ok(readings
            .into_iter()
            .map(|r| {
                let csv = linkbots_claims::report::csv(&r.evaluation);
                (r.label, r.source, csv)
            })
            .collect())
    })
    .map_err(|e: String| ClaimsError::new_err(e))
}

/// `linkbots figure NAME --input ... [--out DIR]`: the figure's digest, and with `out` the
/// paths of the PNG, SVG and caption written there.
#[pyfunction]
#[pyo3(signature = (name, inputs, out=None))]
fn figure<'py>(
    py: Python<'py>,
    name: String,
    inputs: Vec<PathBuf>,
    out: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let (digest, paths) = py
        .detach(|| match &out {
            Some(dir) => {
                std::fs::create_dir_all(dir)
                    .map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
                let outs: Vec<PathBuf> = ["png", "svg", "md"]
                    .iter()
                    .map(|e| dir.join(format!("{name}.{e}")))
                    .collect();
                let fig = linkbots_figures::registry::make(&name, &inputs, &outs, "none")?;
                Ok((fig.digest(), outs))
            }
            None => {
                linkbots_figures::registry::build(&name, &inputs).map(|f| (f.digest(), Vec::new()))
            }
        })
        .map_err(|e: String| FigureError::new_err(e))?;
    let d = PyDict::new(py);
    d.set_item("name", &name)?;
    d.set_item("digest", digest)?;
    let mut it = paths.into_iter();
    d.set_item("png", it.next())?;
    d.set_item("svg", it.next())?;
    d.set_item("caption", it.next())?;
    Ok(d)
}

/// The figure names `figure` knows.
#[pyfunction]
fn figures() -> Vec<&'static str> {
    linkbots_figures::registry::names()
}

/// Every parameter: (section, key, unit, default, allowed range, meaning), from the one table.
#[pyfunction]
fn params() -> Vec<(String, String, String, String, String, String)> {
    linkbots_sim::params::PARAMS
        .iter()
        .map(|p| {
            (
                p.section().table().to_string(),
                p.key.to_string(),
                p.unit.to_string(),
                p.default.to_string(),
                p.range_text(),
                p.doc.to_string(),
            )
        })
        .collect()
}

/// Checks a scene (a path or a dict) as `linkbots validate` does: its bots, kernels, dt,
/// stability limit and steps.
#[pyfunction]
fn validate<'py>(py: Python<'py>, scene: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let (loaded, _) = source_of(scene)?;
    let plan = linkbots_sim::Plan::compile(&loaded.scene);
    let lim = plan.stability_limit();
    let d = PyDict::new(py);
    d.set_item("bots", plan.topo.bots)?;
    d.set_item(
        "kernels",
        plan.kernels.iter().map(|k| k.name()).collect::<Vec<_>>(),
    )?;
    d.set_item("dt", plan.dt)?;
    d.set_item("dt_max", lim.dt_max)?;
    d.set_item("limited_by", lim.effect.to_string())?;
    d.set_item("steps", plan.steps)?;
    Ok(d)
}

/// The compiled module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    for (name, ty) in [
        ("LinkbotsError", py.get_type::<LinkbotsError>()),
        ("SceneError", py.get_type::<SceneError>()),
        ("SweepError", py.get_type::<SweepError>()),
        ("EnsembleError", py.get_type::<EnsembleError>()),
        ("SimulationError", py.get_type::<SimulationError>()),
        ("RunFileError", py.get_type::<RunFileError>()),
        ("AnalysisError", py.get_type::<AnalysisError>()),
        ("ClaimsError", py.get_type::<ClaimsError>()),
        ("FigureError", py.get_type::<FigureError>()),
    ] {
        m.add(name, ty)?;
    }
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(ensemble, m)?)?;
    m.add_function(wrap_pyfunction!(analyze, m)?)?;
    m.add_function(wrap_pyfunction!(claims, m)?)?;
    m.add_function(wrap_pyfunction!(figure, m)?)?;
    m.add_function(wrap_pyfunction!(figures, m)?)?;
    m.add_function(wrap_pyfunction!(params, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    Ok(())
}
