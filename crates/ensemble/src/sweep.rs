//! Sweep files: which scene, which parameters to vary, how many seeds, what to record.
//!
//! A sweep parameter is a dotted path into the scene's TOML document (`linkbot.0.theta_c`,
//! `wall.0.gap`, `object.0.size`, `integrator.dt`). A point is applied by editing the parsed
//! document and handing the re-serialised text to [`linkbots_scene::parse`], so every swept value
//! goes through exactly the validation a hand-written scene gets: the sweep crate holds no ranges
//! of its own and cannot drift from the scene crate.

use crate::Error;
use linkbots_scene::SceneError;
use linkbots_sim::Scene;
use std::path::{Path, PathBuf};
use toml::{Table, Value};

/// Replicas of one point that step together in SIMD lanes (one block file each).
pub const BLOCK: usize = linkbots_sim::LANES;

/// Largest seed count a sweep may ask for (keeps `seeds * points` far from overflow and from
/// accidental typos like `seeds = 1e12`).
pub const MAX_SEEDS: u64 = 100_000_000;

const TOP_KEYS: &[&str] = &[
    "scene",
    "description",
    "seeds",
    "base_seed",
    "duration",
    "dt",
    "record_every",
    "full_tracks",
    "grid",
    "point",
    "events",
    "inject_failure",
];

const EVENT_KEYS: &[&str] = &[
    "touch_distance",
    "leave_distance",
    "boundary_radius",
    "boundary_box",
];

/// Thresholds of the cheap events detected during a run (see `docs/data-format.md`).
#[derive(Debug, Clone, PartialEq)]
pub struct EventSpec {
    /// A chain touches a wall when some bot's centre is within `d/2 + touch_distance` (cm).
    pub touch_distance: f64,
    /// A chain has left the surface when, after touching, every bot's centre is farther than
    /// `d/2 + leave_distance` from every wall (cm).
    pub leave_distance: f64,
    /// The centre bot reached the boundary when it is farther than this from its start (cm).
    pub boundary_radius: f64,
    /// Or when it leaves this box `[[xmin, ymin], [xmax, ymax]]` (cm).
    pub boundary_box: Option<[[f64; 2]; 2]>,
}

impl Default for EventSpec {
    fn default() -> Self {
        EventSpec {
            touch_distance: 0.1,
            leave_distance: 1.0,
            boundary_radius: 20.0,
            boundary_box: None,
        }
    }
}

/// One resolved point of the sweep.
#[derive(Debug, Clone)]
pub struct Point {
    /// Index in the sweep (file `point-NNNN.h5`).
    pub index: usize,
    /// The point's `name` in a `[[point]]` list (for example "cooperative"), which figures and
    /// tables use instead of its index; `None` for grid points and unnamed points.
    pub name: Option<String>,
    /// The swept values, `(dotted path, value)` in the order they were applied.
    pub values: Vec<(String, Value)>,
    /// The scene document after applying the point (as TOML text); recorded in the output.
    pub scene_text: String,
    /// The scene document after applying the point.
    pub scene_doc: Table,
    /// The validated scene.
    pub scene: Scene,
}

/// A parsed and fully resolved sweep.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The sweep file as given.
    pub file: PathBuf,
    /// Its text, verbatim.
    pub text: String,
    /// The scene file, resolved relative to the sweep file.
    pub scene_file: PathBuf,
    /// The scene file's text, verbatim.
    pub scene_file_text: String,
    /// Number of seeds per point (seed indices `0..seeds`).
    pub seeds: u64,
    /// The engine seed shared by every run; run `(p, k)` uses stream `(base_seed, k)`.
    pub base_seed: u64,
    /// Full-chain tracks are kept for seed indices `0..full_tracks`.
    pub full_tracks: u64,
    /// Event thresholds.
    pub events: EventSpec,
    /// Every point, in sweep order.
    pub points: Vec<Point>,
    /// A failure injected on purpose (`inject_failure`), to prove that a failed run is counted
    /// wherever results are shown; `None` in every study sweep.
    pub inject_failure: Option<Injection>,
}

impl Injection {
    /// The recorded frame the run is poisoned at: the first at or after `time` (a billionth of
    /// a frame of slack, so that 0.07 s at 0.01 s frames is frame 7, not 8).
    pub fn frame(&self, dt: f64, every: u64) -> usize {
        let frames = self.time / (dt * every.max(1) as f64);
        (frames - 1e-9).ceil().max(0.0) as usize
    }
}

/// `inject_failure = { seed_index = K, time = T }`: run K of every point is made non-finite at
/// its first recorded frame at or after T s, so it fails in the next step exactly as a
/// blow-up would (status non-finite, that step recorded). For tests of the failure path
/// (`tests/failed_runs.rs`, `docs/reliability.md`); the key is part of the sweep's text and so
/// of its fingerprint, and a run's other seeds are untouched (lanes never interact).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Injection {
    /// The seed index that fails.
    pub seed_index: u64,
    /// When (s).
    pub time: f64,
}

impl Sweep {
    /// Blocks per point (the last may hold fewer than [`BLOCK`] seeds).
    pub fn blocks_per_point(&self) -> usize {
        (self.seeds as usize).div_ceil(BLOCK)
    }

    /// Seed indices of block `b` of any point.
    pub fn block_seeds(&self, b: usize) -> Vec<u64> {
        let lo = (b * BLOCK) as u64;
        let hi = (lo + BLOCK as u64).min(self.seeds);
        (lo..hi).collect()
    }

    /// A 64-bit fingerprint of everything that decides the output: the sweep text, the seed
    /// count (which `--seeds` can override) and every resolved scene. Stored in `sweep.lock` and
    /// in every file, so results of two different sweeps are never mixed.
    pub fn fingerprint(&self) -> String {
        // The workspace's one hash: stable across Rust versions and platforms (std's hasher is
        // not), and "same sweep or not" needs no cryptographic strength.
        let mut h = linkbots_fingerprint::Hasher::new();
        h.write(self.text.as_bytes());
        h.write(format!("\0seeds={}\0base_seed={}\0", self.seeds, self.base_seed).as_bytes());
        for p in &self.points {
            h.write(p.scene_text.as_bytes());
            h.write(b"\0");
        }
        h.hex()
    }
}

/// Reads a sweep file, applies `seeds_override` (`--seeds`), resolves and validates every point.
pub fn load(path: &Path, seeds_override: Option<u64>) -> Result<Sweep, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        action: "cannot read sweep file",
        source,
    })?;
    parse(&text, path, seeds_override)
}

/// Parses sweep text; `path` locates the scene file and names the sweep in messages.
pub fn parse(text: &str, path: &Path, seeds_override: Option<u64>) -> Result<Sweep, Error> {
    parse_with(text, path, seeds_override, &|p| std::fs::read_to_string(p))
}

/// [`parse`] with the scene file's text coming from `read_scene` (given the resolved scene
/// path) instead of the file system: the engine probe of [`crate::probe`] runs sweeps whose
/// scenes are compiled into the binary, under fixed paths, so its output never depends on
/// where it runs.
pub fn parse_with(
    text: &str,
    path: &Path,
    seeds_override: Option<u64>,
    read_scene: &dyn Fn(&Path) -> std::io::Result<String>,
) -> Result<Sweep, Error> {
    let root: Table = text.parse::<Table>().map_err(|source| Error::SweepSyntax {
        file: path.display().to_string(),
        source: Box::new(source),
    })?;
    from_document(root, text, path, seeds_override, read_scene)
}

/// A sweep from a TOML document a caller has already parsed and edited (a pipeline stage sets
/// the profile's duration and scheme): its text, recorded in every point file, is the
/// document's, and it is not parsed again.
pub fn parse_document(
    root: Table,
    path: &Path,
    seeds_override: Option<u64>,
) -> Result<Sweep, Error> {
    let text = root.to_string();
    from_document(root, &text, path, seeds_override, &|p| {
        std::fs::read_to_string(p)
    })
}

/// The sweep of document `root`, whose text is `text`.
fn from_document(
    root: Table,
    text: &str,
    path: &Path,
    seeds_override: Option<u64>,
    read_scene: &dyn Fn(&Path) -> std::io::Result<String>,
) -> Result<Sweep, Error> {
    let file = path.display().to_string();
    let err = |field: &str, problem: String| sweep_err(&file, field, problem);
    let edit = |field: &str, source: EditError| Error::Edit {
        file: file.clone(),
        field: field.to_string(),
        source: Box::new(source),
    };
    for k in root.keys() {
        if !TOP_KEYS.contains(&k.as_str()) {
            return Err(err(
                k,
                format!("unknown key; allowed: {}", TOP_KEYS.join(", ")),
            ));
        }
    }
    let scene_rel = match root.get("scene") {
        Some(Value::String(s)) => s.clone(),
        Some(v) => {
            return Err(err(
                "scene",
                format!(
                    "expected a path to a scene file (string), found {}",
                    v.type_str()
                ),
            ));
        }
        None => {
            return Err(err(
                "scene",
                "missing: give the scene file, relative to this sweep file".into(),
            ));
        }
    };
    let scene_file = path
        .parent()
        .unwrap_or_else(|| Path::new(""))
        .join(&scene_rel);
    let scene_file_text = read_scene(&scene_file).map_err(|source| Error::SceneUnreadable {
        file: file.clone(),
        scene_file: scene_file.clone(),
        source,
    })?;
    let int = |key: &str, default: Option<i64>, lo: i64, hi: i64| -> Result<i64, Error> {
        let v = match (root.get(key), default) {
            (Some(Value::Integer(i)), _) => *i,
            (Some(v), _) => {
                return Err(err(
                    key,
                    format!("expected an integer, found {}", v.type_str()),
                ));
            }
            (None, Some(d)) => d,
            (None, None) => {
                return Err(err(
                    key,
                    format!("missing; allowed: integers in [{lo}, {hi}]"),
                ));
            }
        };
        if v < lo || v > hi {
            return Err(err(
                key,
                format!("{key} = {v} is out of range; allowed: integers in [{lo}, {hi}]"),
            ));
        }
        Ok(v)
    };
    let mut seeds = int("seeds", None, 1, MAX_SEEDS as i64)? as u64;
    if let Some(s) = seeds_override {
        if s == 0 || s > MAX_SEEDS {
            return Err(Error::Seeds { given: s });
        }
        seeds = s;
    }
    let base_seed = int("base_seed", Some(1), 0, i64::MAX)? as u64;
    let full_tracks = int("full_tracks", Some(0), 0, MAX_SEEDS as i64)? as u64;
    let events = events(&root, &file)?;

    // Sweep-wide integrator settings are edits of the scene document like any parameter, so
    // they get the scene crate's ranges and stability check.
    let mut base_edits: Vec<(String, String, Value)> = Vec::new();
    for (key, path) in [
        ("duration", "integrator.duration"),
        ("dt", "integrator.dt"),
        ("record_every", "integrator.record_every"),
    ] {
        if let Some(v) = root.get(key) {
            base_edits.push((key.to_string(), path.to_string(), v.clone()));
        }
    }
    let point_values = point_values(&root, &file)?;

    let scene_doc: Table =
        scene_file_text
            .parse::<Table>()
            .map_err(|source| Error::SceneSyntax {
                scene_file: scene_file.clone(),
                source: Box::new(source),
            })?;
    let scene_name = scene_file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scene".into());
    let scene_shown = scene_file.display().to_string();
    let mut base = scene_doc.clone();
    for (key, p, v) in &base_edits {
        set_path(&mut base, p, v.clone()).map_err(|m| edit(key, m))?;
    }
    // The point's scene text (recorded in its files) is the edited document's; the scene is
    // read from the document itself, the text only placing its errors on lines.
    let check = |doc: &Table| -> Result<(String, Scene), SceneError> {
        let text = doc.to_string();
        let scene = linkbots_scene::from_document(doc, &text, &scene_shown, &scene_name)?;
        Ok((text, scene))
    };
    check(&base).map_err(|source| {
        let which: Vec<&str> = base_edits.iter().map(|(k, _, _)| k.as_str()).collect();
        if which.is_empty() {
            Error::Scene(source)
        } else {
            Error::Settings {
                file: file.clone(),
                keys: which.join(", "),
                source: Box::new(source),
            }
        }
    })?;
    let mut points = Vec::with_capacity(point_values.len());
    for (index, (name, values)) in point_values.into_iter().enumerate() {
        let mut doc = base.clone();
        for (p, v) in &values {
            // Apply and check each value alone first, so an error names the parameter that
            // caused it rather than the whole point.
            let mut alone = base.clone();
            set_path(&mut alone, p, v.clone()).map_err(|m| edit(&format!("parameter {p}"), m))?;
            check(&alone).map_err(|source| Error::Rejected {
                file: file.clone(),
                field: format!("parameter {p} = {v}"),
                source: Box::new(source),
            })?;
            set_path(&mut doc, p, v.clone()).map_err(|m| edit(&format!("parameter {p}"), m))?;
        }
        let (scene_text, scene) = check(&doc).map_err(|source| {
            let shown: Vec<String> = values.iter().map(|(p, v)| format!("{p} = {v}")).collect();
            Error::Rejected {
                file: file.clone(),
                field: format!("point {index} ({})", shown.join(", ")),
                source: Box::new(source),
            }
        })?;
        points.push(Point {
            index,
            name,
            values,
            scene_text,
            scene_doc: doc,
            scene,
        });
    }
    let inject_failure = injection(&root, &file, seeds, &points)?;
    Ok(Sweep {
        file: path.to_path_buf(),
        text: text.to_string(),
        scene_file,
        scene_file_text,
        seeds,
        base_seed,
        full_tracks,
        events,
        points,
        inject_failure,
    })
}

/// The `inject_failure` table, checked against the seeds and every point's duration.
fn injection(
    root: &Table,
    file: &str,
    seeds: u64,
    points: &[Point],
) -> Result<Option<Injection>, Error> {
    let key = "inject_failure";
    let err = |field: &str, problem: String| sweep_err(file, &format!("{key}.{field}"), problem);
    let t = match root.get(key) {
        None => return Ok(None),
        Some(Value::Table(t)) => t,
        Some(v) => {
            return Err(sweep_err(
                file,
                key,
                format!(
                    "expected a table {{ seed_index = K, time = T }}, found {}",
                    v.type_str()
                ),
            ));
        }
    };
    for k in t.keys() {
        if k != "seed_index" && k != "time" {
            return Err(err(k, "unknown key; allowed: seed_index, time".into()));
        }
    }
    let seed_index = match t.get("seed_index") {
        Some(Value::Integer(i)) if *i >= 0 && (*i as u64) < seeds => *i as u64,
        Some(v) => {
            return Err(err(
                "seed_index",
                format!(
                    "{v} is out of range; allowed: integers in [0, {}]",
                    seeds - 1
                ),
            ));
        }
        None => {
            return Err(err(
                "seed_index",
                "missing: the seed index that fails".into(),
            ));
        }
    };
    let time = match t.get("time") {
        Some(Value::Float(f)) => *f,
        Some(Value::Integer(i)) => *i as f64,
        Some(v) => {
            return Err(err(
                "time",
                format!("expected a number (s), found {}", v.type_str()),
            ));
        }
        None => return Err(err("time", "missing: when the run fails (s)".into())),
    };
    // The run must take a step after the frame it is poisoned at, at every point.
    let inj = Injection { seed_index, time };
    let last = points
        .iter()
        .map(|p| {
            let it = &p.scene.integrator;
            (it.steps().saturating_sub(1) / it.record_every.max(1)) as f64
                * it.dt
                * it.record_every as f64
        })
        .fold(f64::INFINITY, f64::min);
    let fits = |p: &Point| {
        let it = &p.scene.integrator;
        (inj.frame(it.dt, it.record_every) as u64) * it.record_every.max(1) < it.steps()
    };
    if !(time >= 0.0 && time.is_finite() && points.iter().all(fits)) {
        return Err(err(
            "time",
            format!(
                "{time} s is out of range; allowed: [0, {last}] s (a recorded frame after which the shortest point still steps)"
            ),
        ));
    }
    Ok(Some(inj))
}

/// A problem with `field` of the sweep file `file`.
fn sweep_err(file: &str, field: &str, problem: String) -> Error {
    Error::Sweep {
        file: file.to_string(),
        field: field.to_string(),
        problem,
    }
}

fn events(root: &Table, file: &str) -> Result<EventSpec, Error> {
    let mut ev = EventSpec::default();
    let Some(v) = root.get("events") else {
        return Ok(ev);
    };
    let Value::Table(t) = v else {
        return Err(sweep_err(
            file,
            "events",
            format!("expected a table, found {}", v.type_str()),
        ));
    };
    let err = |k: &str, m: String| sweep_err(file, &format!("events.{k}"), m);
    for k in t.keys() {
        if !EVENT_KEYS.contains(&k.as_str()) {
            return Err(err(
                k,
                format!("unknown key; allowed: {}", EVENT_KEYS.join(", ")),
            ));
        }
    }
    let num = |k: &str, lo: f64, hi: f64| -> Result<Option<f64>, Error> {
        let x = match t.get(k) {
            None => return Ok(None),
            Some(Value::Float(f)) => *f,
            Some(Value::Integer(i)) => *i as f64,
            Some(v) => {
                return Err(err(k, format!("expected a number, found {}", v.type_str())));
            }
        };
        if !(x.is_finite() && x > lo && x <= hi) {
            return Err(err(
                k,
                format!("{k} = {x} cm is out of range; allowed: ({lo}, {hi}] cm"),
            ));
        }
        Ok(Some(x))
    };
    if let Some(x) = num("touch_distance", 0.0, 100.0)? {
        ev.touch_distance = x;
    }
    if let Some(x) = num("leave_distance", 0.0, 100.0)? {
        ev.leave_distance = x;
    }
    if let Some(x) = num("boundary_radius", 0.0, 1e6)? {
        ev.boundary_radius = x;
    }
    if let Some(v) = t.get("boundary_box") {
        let corner = |c: &Value| -> Option<[f64; 2]> {
            let Value::Array(a) = c else { return None };
            let f = |v: &Value| match v {
                Value::Float(f) => Some(*f),
                Value::Integer(i) => Some(*i as f64),
                _ => None,
            };
            match a.as_slice() {
                [x, y] => Some([f(x)?, f(y)?]),
                _ => None,
            }
        };
        let parsed = match v {
            Value::Array(a) if a.len() == 2 => corner(&a[0]).zip(corner(&a[1])),
            _ => None,
        };
        match parsed {
            Some((lo, hi)) if lo[0] < hi[0] && lo[1] < hi[1] => ev.boundary_box = Some([lo, hi]),
            _ => {
                return Err(err(
                    "boundary_box",
                    "expected [[xmin, ymin], [xmax, ymax]] (cm) with xmin < xmax, ymin < ymax"
                        .into(),
                ));
            }
        }
    }
    if ev.leave_distance < ev.touch_distance {
        return Err(err(
            "leave_distance",
            format!(
                "leave_distance = {} cm must be at least touch_distance = {} cm",
                ev.leave_distance, ev.touch_distance
            ),
        ));
    }
    Ok(ev)
}

/// Flattens nested tables into dotted paths, so `linkbot.0.theta_c = [..]` (bare dotted key)
/// and `"linkbot.0.theta_c" = [..]` (quoted) mean the same.
fn flatten(prefix: &str, t: &Table, out: &mut Vec<(String, Value)>) {
    for (k, v) in t {
        let path = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            Value::Table(sub) => flatten(&path, sub, out),
            other => out.push((path, other.clone())),
        }
    }
}

fn no_duplicates(items: &[(String, Value)], file: &str, what: &str) -> Result<(), Error> {
    for (i, (p, _)) in items.iter().enumerate() {
        if items[..i].iter().any(|(q, _)| q == p) {
            return Err(sweep_err(
                file,
                what,
                format!("parameter {p} is given twice"),
            ));
        }
    }
    Ok(())
}

/// The list of points: the Cartesian product of `[grid]` (parameters in sorted path order,
/// the last varying fastest) or the `[[point]]` list as written.
/// The points of a sweep: an optional name and the `(dotted path, value)` edits of each.
type PointValues = Vec<(Option<String>, Vec<(String, Value)>)>;

fn point_values(root: &Table, file: &str) -> Result<PointValues, Error> {
    match (root.get("grid"), root.get("point")) {
        (Some(_), Some(_)) => Err(sweep_err(
            file,
            "grid, point",
            "give either a [grid] or a list of [[point]] tables, not both".into(),
        )),
        (None, None) => Err(sweep_err(
            file,
            "grid",
            "no sweep points; give a [grid] of parameter lists or [[point]] tables (an empty [[point]] runs the scene as it is)".into(),
        )),
        (Some(Value::Table(g)), None) => {
            let mut axes = Vec::new();
            flatten("", g, &mut axes);
            no_duplicates(&axes, file, "grid")?;
            if axes.is_empty() {
                return Err(sweep_err(
                    file,
                    "grid",
                    "empty grid; give at least one parameter with a list of values, e.g. linkbot.0.theta_c = [30, 40]".into(),
                ));
            }
            let mut lists = Vec::new();
            for (p, v) in axes {
                match v {
                    Value::Array(a) if !a.is_empty() => lists.push((p, a)),
                    Value::Array(_) => {
                        return Err(sweep_err(
                            file,
                            &format!("grid.{p}"),
                            "empty list of values; give at least one value".into(),
                        ));
                    }
                    other => {
                        return Err(sweep_err(
                            file,
                            &format!("grid.{p}"),
                            format!(
                                "expected a list of values, found {} (write [{other}] for a single value)",
                                other.type_str()
                            ),
                        ));
                    }
                }
            }
            let mut points: Vec<Vec<(String, Value)>> = vec![Vec::new()];
            for (p, values) in &lists {
                let mut next = Vec::with_capacity(points.len() * values.len());
                for pt in &points {
                    for v in values {
                        let mut q = pt.clone();
                        q.push((p.clone(), v.clone()));
                        next.push(q);
                    }
                }
                points = next;
            }
            Ok(points.into_iter().map(|p| (None, p)).collect())
        }
        (Some(v), None) => Err(sweep_err(
            file,
            "grid",
            format!("expected a table of parameter lists, found {}", v.type_str()),
        )),
        (None, Some(Value::Array(items))) => {
            if items.is_empty() {
                return Err(sweep_err(file, "point", "empty list of points".into()));
            }
            let mut points = Vec::new();
            for (i, it) in items.iter().enumerate() {
                let Value::Table(t) = it else {
                    return Err(sweep_err(
                        file,
                        &format!("point[{i}]"),
                        format!("expected a table, found {}", it.type_str()),
                    ));
                };
                let mut t = t.clone();
                let name = match t.remove("name") {
                    None => None,
                    Some(Value::String(s)) if !s.is_empty() => Some(s),
                    Some(v) => {
                        return Err(sweep_err(
                            file,
                            &format!("point[{i}].name"),
                            format!("expected a non-empty string naming the point, found {v}"),
                        ));
                    }
                };
                if let Some(n) = &name
                    && points
                        .iter()
                        .any(|(m, _): &(Option<String>, _)| m.as_ref() == Some(n))
                {
                    return Err(sweep_err(
                        file,
                        &format!("point[{i}].name"),
                        format!("\"{n}\" names two points; names must be unique"),
                    ));
                }
                let mut vals = Vec::new();
                flatten("", &t, &mut vals);
                no_duplicates(&vals, file, &format!("point[{i}]"))?;
                points.push((name, vals));
            }
            Ok(points)
        }
        (None, Some(v)) => Err(sweep_err(
            file,
            "point",
            format!("expected [[point]] tables, found {}", v.type_str()),
        )),
    }
}

/// Why [`set_path`] cannot set a dotted path in a scene document. Typed, so that callers
/// (sweeps here, perturbations in the baseline crate) can keep it as the cause of their own
/// error; the message names the part of the path at fault and what is allowed there.
#[derive(Debug, Clone, PartialEq)]
pub enum EditError {
    /// The path has an empty segment (`a..b`, a leading or trailing dot).
    Malformed {
        /// The dotted path.
        path: String,
    },
    /// The path has no segment left to set (an editor invariant, not a user mistake).
    NoSegment {
        /// The dotted path.
        path: String,
    },
    /// The path indexes a list the scene does not have.
    NoList {
        /// The list's dotted path.
        list: String,
        /// The index segment.
        index: String,
    },
    /// A table on the way cannot be entered (an editor invariant, not a user mistake).
    Unknown {
        /// The dotted path.
        path: String,
    },
    /// The segment after a list is not an index.
    NotIndex {
        /// The list's dotted path.
        list: String,
        /// Its length.
        len: usize,
        /// The segment found.
        found: String,
    },
    /// The index is past the end of the list.
    NoIndex {
        /// The list's dotted path.
        list: String,
        /// Its length.
        len: usize,
        /// The index.
        index: usize,
    },
    /// The path goes through a value that is neither a table nor a list.
    NotContainer {
        /// The value's dotted path.
        at: String,
        /// Its TOML type.
        found: &'static str,
    },
}

impl std::fmt::Display for EditError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EditError::Malformed { path } => write!(
                f,
                "malformed parameter path {path:?}; expected dotted keys like linkbot.0.theta_c"
            ),
            EditError::NoSegment { path } => write!(f, "malformed parameter path {path:?}"),
            EditError::NoList { list, index } => write!(
                f,
                "unknown parameter path: the scene has no {list} list to index with {index}"
            ),
            EditError::Unknown { path } => write!(f, "unknown parameter path {path}"),
            EditError::NotIndex { list, len, found } => write!(
                f,
                "unknown parameter path: {list} is a list; the next part must be an index 0..{len}, found {found:?}"
            ),
            EditError::NoIndex { list, len, index } => write!(
                f,
                "unknown parameter path: {list} has {len} entries, so index {index} does not exist (allowed: 0..={})",
                len.saturating_sub(1)
            ),
            EditError::NotContainer { at, found } => write!(
                f,
                "unknown parameter path: {at} is a {found}, not a table or list"
            ),
        }
    }
}

impl std::error::Error for EditError {}

/// Sets the value at a dotted path of a TOML document.
///
/// Missing tables on the way are created (so `physics.v0` works on a scene without
/// `[physics]`) and a missing final key is inserted: whether it is a known key is for the scene
/// parser to say, with its list of allowed keys. A numeric segment indexes an array (an array of
/// tables such as `[[linkbot]]`, or a value array such as `position`); indexing past the end, or
/// into something that does not exist, is an error here.
pub fn set_path(doc: &mut Table, path: &str, value: Value) -> Result<(), EditError> {
    let segs: Vec<&str> = path.split('.').collect();
    if segs.iter().any(|s| s.is_empty()) {
        return Err(EditError::Malformed { path: path.into() });
    }
    let mut root = Value::Table(std::mem::take(doc));
    let r = set_in(&mut root, &segs, value, path, 0);
    if let Value::Table(t) = root {
        *doc = t;
    }
    r
}

fn set_in(
    cur: &mut Value,
    segs: &[&str],
    value: Value,
    path: &str,
    depth: usize,
) -> Result<(), EditError> {
    let Some((s, rest)) = segs.split_first() else {
        return Err(EditError::NoSegment { path: path.into() });
    };
    let here = |d: usize| segs_prefix(path, d);
    match cur {
        Value::Table(t) => {
            if rest.is_empty() {
                t.insert((*s).to_string(), value);
                return Ok(());
            }
            let next_is_index = rest[0].parse::<usize>().is_ok();
            if !t.contains_key(*s) {
                if next_is_index {
                    return Err(EditError::NoList {
                        list: here(depth + 1),
                        index: rest[0].to_string(),
                    });
                }
                t.insert((*s).to_string(), Value::Table(Table::new()));
            }
            match t.get_mut(*s) {
                Some(child) => set_in(child, rest, value, path, depth + 1),
                None => Err(EditError::Unknown { path: path.into() }),
            }
        }
        Value::Array(a) => {
            let len = a.len();
            let i: usize = s.parse().map_err(|_| EditError::NotIndex {
                list: here(depth),
                len,
                found: (*s).to_string(),
            })?;
            let Some(child) = a.get_mut(i) else {
                return Err(EditError::NoIndex {
                    list: here(depth),
                    len,
                    index: i,
                });
            };
            if rest.is_empty() {
                *child = value;
                return Ok(());
            }
            set_in(child, rest, value, path, depth + 1)
        }
        other => Err(EditError::NotContainer {
            at: here(depth),
            found: other.type_str(),
        }),
    }
}

/// The first `d` segments of a dotted path.
fn segs_prefix(path: &str, d: usize) -> String {
    path.split('.').take(d).collect::<Vec<_>>().join(".")
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn set_path_edits_arrays_of_tables_and_creates_tables() {
        let mut t: Table = "[[linkbot]]\nn = 7\n".parse().unwrap();
        set_path(&mut t, "linkbot.0.theta_c", Value::Integer(30)).unwrap();
        set_path(&mut t, "physics.v0", Value::Float(4.0)).unwrap();
        let s = t.to_string();
        assert!(s.contains("theta_c = 30"), "{s}");
        assert!(s.contains("v0 = 4.0"), "{s}");
        let e = set_path(&mut t, "linkbot.3.n", Value::Integer(5)).unwrap_err();
        assert!(e.to_string().contains("1 entries"), "{e}");
        let e = set_path(&mut t, "wall.0.gap", Value::Integer(5)).unwrap_err();
        assert!(e.to_string().contains("no wall list"), "{e}");
    }
}
