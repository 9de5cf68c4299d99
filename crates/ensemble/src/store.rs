//! The on-disk layout of an ensemble: block files, point files, the lock (see
//! `docs/data-format.md`, "Ensembles").
//!
//! `hdf5-pure` writes whole files only, so kill-safety comes from granularity: every finished
//! block is its own small atomic file, and a point file is written (atomically) only by merging
//! the complete set of its block files. A point file is therefore always the same function of
//! the same block files, whichever process, thread count or shard produced them: that is what
//! makes outputs bit-identical across `--threads`, resumes and shards.

use crate::Error;
use crate::record::{Dims, Records};
use crate::sweep::{Point, Sweep};
use linkbots_h5::{ALLOW_NONFINITE, Attr, Data, Dataset, FileSpec, H5Reader};
use linkbots_sim::Plan;
use linkbots_sim::scene::Resolved;
use std::path::{Path, PathBuf};
use toml::Value;

/// Layout version of ensemble files (bump on any change of the "Ensembles" section).
pub const FORMAT_VERSION: i64 = 1;

/// The lock file that ties a directory to one sweep.
pub const LOCK: &str = "sweep.lock";

/// `DIR/point-NNNN.h5`.
pub fn point_path(dir: &Path, p: usize) -> PathBuf {
    dir.join(format!("point-{p:04}.h5"))
}

/// `DIR/parts/point-NNNN`.
pub fn parts_dir(dir: &Path, p: usize) -> PathBuf {
    dir.join("parts").join(format!("point-{p:04}"))
}

/// `DIR/parts/point-NNNN/block-BBBB.h5`.
pub fn block_path(dir: &Path, p: usize, b: usize) -> PathBuf {
    parts_dir(dir, p).join(format!("block-{b:04}.h5"))
}

fn s(v: &str) -> Attr {
    Attr::Str(v.to_string())
}

/// A swept TOML value as an attribute: numbers as f64 (integers are exact below 2^53),
/// everything else as its TOML text.
fn value_attr(v: &Value) -> Attr {
    match v {
        Value::Integer(i) => Attr::F64(*i as f64),
        Value::Float(f) => Attr::F64(*f),
        Value::String(t) => Attr::Str(t.clone()),
        other => Attr::Str(other.to_string()),
    }
}

/// Every resolved parameter of a point in interface units (the engine's one list:
/// scene-wide ones keyed `table.key`, per-chain ones `linkbot<i>.key`).
fn parameter_attrs(plan: &Plan) -> Vec<(String, Attr)> {
    linkbots_sim::scene::resolved(&plan.scene)
        .into_iter()
        .map(|(k, v)| match v {
            Resolved::Num(x) => (k, Attr::F64(x)),
            Resolved::Text(t) => (k, s(t)),
        })
        .collect()
}

/// What a file of point `p` says about itself. `block` is `Some(b)` for a block file.
fn root_attrs(
    sweep: &Sweep,
    point: &Point,
    plan: &Plan,
    block: Option<usize>,
) -> Vec<(String, Attr)> {
    let seeds: Vec<i64> = match block {
        Some(b) => sweep.block_seeds(b).iter().map(|&k| k as i64).collect(),
        None => (0..sweep.seeds as i64).collect(),
    };
    vec![
        ("format_version".into(), Attr::I64(FORMAT_VERSION)),
        ("linkbots_version".into(), s(linkbots_sim::VERSION)),
        ("created".into(), s(&linkbots_h5::now_iso8601())),
        (
            "kind".into(),
            s(if block.is_some() { "block" } else { "point" }),
        ),
        ("block".into(), Attr::I64(block.map_or(-1, |b| b as i64))),
        ("sweep_file".into(), s(&sweep.file.display().to_string())),
        ("sweep_text".into(), s(&sweep.text)),
        ("sweep_fingerprint".into(), s(&sweep.fingerprint())),
        ("point".into(), Attr::I64(point.index as i64)),
        ("point_name".into(), s(point.name.as_deref().unwrap_or(""))),
        ("points".into(), Attr::I64(sweep.points.len() as i64)),
        (
            "scene_file".into(),
            s(&sweep.scene_file.display().to_string()),
        ),
        ("scene_file_text".into(), s(&sweep.scene_file_text)),
        ("scene_text".into(), s(&point.scene_text)),
        ("scene_name".into(), s(&plan.scene.name)),
        ("base_seed".into(), Attr::I64(sweep.base_seed as i64)),
        ("seeds".into(), Attr::I64s(seeds)),
        ("seed_count".into(), Attr::I64(sweep.seeds as i64)),
        ("full_tracks".into(), Attr::I64(sweep.full_tracks as i64)),
        ("dt".into(), Attr::F64(plan.dt)),
        ("steps".into(), Attr::I64(plan.steps as i64)),
        (
            "record_every".into(),
            Attr::I64(plan.scene.integrator.record_every.max(1) as i64),
        ),
        (
            "kernels".into(),
            s(&plan
                .kernels
                .iter()
                .map(|k| k.name())
                .collect::<Vec<_>>()
                .join(",")),
        ),
        (
            "events.touch_distance".into(),
            Attr::F64(sweep.events.touch_distance),
        ),
        (
            "events.leave_distance".into(),
            Attr::F64(sweep.events.leave_distance),
        ),
        (
            "events.boundary_radius".into(),
            Attr::F64(sweep.events.boundary_radius),
        ),
        (
            "events.boundary_box".into(),
            Attr::F64s(
                sweep
                    .events
                    .boundary_box
                    .map(|[a, b]| vec![a[0], a[1], b[0], b[1]])
                    .unwrap_or_default(),
            ),
        ),
    ]
}

/// Dataset paths and their shapes for `runs` runs (`full` of them with full tracks).
fn shapes(d: &Dims, runs: usize, full: usize) -> Vec<(String, Vec<usize>)> {
    let mut v = vec![
        ("runs/seed_index".to_string(), vec![runs]),
        ("runs/status".into(), vec![runs]),
        ("runs/failure_step".into(), vec![runs]),
        ("runs/failure_bot".into(), vec![runs]),
        ("runs/valid_frames".into(), vec![runs]),
        ("time".into(), vec![d.frames]),
        ("step".into(), vec![d.frames]),
        ("centre/value".into(), vec![runs, d.frames, d.chains, 3]),
        ("events/touched_surface".into(), vec![runs, d.chains]),
        ("events/left_surface".into(), vec![runs, d.chains]),
        ("events/reached_boundary".into(), vec![runs, d.chains]),
        (
            "events/centre_crossed_wall".into(),
            vec![runs, d.chains, d.walls],
        ),
        (
            "events/chain_crossed_wall".into(),
            vec![runs, d.chains, d.walls],
        ),
        (
            "events/chain_last_crossed_wall".into(),
            vec![runs, d.chains, d.walls],
        ),
    ];
    if d.objects > 0 {
        v.push(("objects/value".into(), vec![runs, d.frames, d.objects, 3]));
        v.push(("objects/gap".into(), vec![runs, d.frames, d.objects]));
    }
    for (i, &n) in d.chain_len.iter().enumerate() {
        v.push((format!("final/linkbot{i}/position"), vec![runs, n, 2]));
    }
    if full > 0 {
        for (i, &n) in d.chain_len.iter().enumerate() {
            v.push((
                format!("full/linkbot{i}/position"),
                vec![full, d.frames, n, 2],
            ));
            v.push((format!("full/linkbot{i}/heading"), vec![full, d.frames, n]));
        }
    }
    v
}

/// Every dataset path of a point file (for tests and tools that compare files).
pub fn dataset_paths(sweep: &Sweep, p: usize) -> Vec<String> {
    let Some(point) = sweep.points.get(p) else {
        return Vec::new();
    };
    let (plan, lines) = crate::record::plan_point(point);
    let d = Dims::of(&plan, &lines);
    let full = sweep.full_tracks.min(sweep.seeds) as usize;
    shapes(&d, sweep.seeds as usize, full)
        .into_iter()
        .map(|(p, _)| p)
        .collect()
}

/// The file for records `r` of a point (a block when `block` is `Some`).
pub fn file_spec(
    sweep: &Sweep,
    point: &Point,
    plan: &Plan,
    d: &Dims,
    r: &Records,
    block: Option<usize>,
) -> FileSpec {
    let runs = r.seed_index.len();
    let mut spec = FileSpec {
        root_attrs: root_attrs(sweep, point, plan, block),
        groups: vec![
            ("parameters".into(), parameter_attrs(plan)),
            (
                "point".into(),
                point
                    .values
                    .iter()
                    .map(|(k, v)| (k.clone(), value_attr(v)))
                    .collect(),
            ),
            (
                "runs".into(),
                vec![(
                    "status_codes".into(),
                    s("0 ok, 1 non-finite (failure_step, failure_bot), 2 no initial condition"),
                )],
            ),
        ],
        datasets: Vec::new(),
    };
    let steps: Vec<i64> = (0..d.frames as u64).map(|f| (f * d.every) as i64).collect();
    let time: Vec<f64> = steps.iter().map(|&k| k as f64 * d.dt).collect();
    // Chunks: 8 runs (one block) by up to 1024 frames, so one run's track or one block's
    // frames are read without decompressing the rest.
    let ds = |path: &str, shape: Vec<usize>, data: Data, unit: Option<&str>| {
        let mut chunk = shape.clone();
        let mut attrs = Vec::new();
        if let Some(u) = unit {
            attrs.push(("unit".to_string(), s(u)));
        }
        if matches!(data, Data::F64(_)) {
            // NaN marks frames after a failure and "no row" for runs that never started.
            attrs.push((ALLOW_NONFINITE.to_string(), Attr::I64(1)));
        }
        let empty = shape.contains(&0);
        if !empty {
            if shape.len() > 1 && path != "time" && path != "step" {
                chunk[0] = chunk[0].min(crate::BLOCK);
                if shape.len() > 2 {
                    chunk[1] = chunk[1].min(1024);
                }
            } else {
                chunk[0] = chunk[0].min(1024 * 8);
            }
        }
        Dataset {
            path: path.to_string(),
            shape,
            data,
            chunk: (!empty).then_some(chunk),
            compress: !empty,
            attrs,
        }
    };
    let i64d = |v: &[i64]| Data::I64(v.to_vec());
    let f64d = |v: &[f64]| Data::F64(v.to_vec());
    for (path, shape) in shapes(d, runs, r.full_runs) {
        let (data, unit) = match path.as_str() {
            "runs/seed_index" => (i64d(&r.seed_index), None),
            "runs/status" => (i64d(&r.status), None),
            "runs/failure_step" => (i64d(&r.failure_step), None),
            "runs/failure_bot" => (i64d(&r.failure_bot), None),
            "runs/valid_frames" => (i64d(&r.valid_frames), None),
            "time" => (f64d(&time), Some("s")),
            "step" => (i64d(&steps), None),
            "centre/value" => (f64d(&r.centre), Some("cm, cm, rad")),
            "objects/value" => (f64d(&r.objects), Some("cm, cm, rad")),
            "objects/gap" => (f64d(&r.object_gap), Some("cm")),
            "events/touched_surface" => (f64d(&r.touched), Some("s")),
            "events/left_surface" => (f64d(&r.left_surface), Some("s")),
            "events/reached_boundary" => (f64d(&r.reached_boundary), Some("s")),
            "events/centre_crossed_wall" => (f64d(&r.centre_crossed), Some("s")),
            "events/chain_crossed_wall" => (f64d(&r.chain_crossed), Some("s")),
            "events/chain_last_crossed_wall" => (f64d(&r.chain_last_crossed), Some("s")),
            other => {
                let (i, what) = full_key(other);
                let v = if other.starts_with("final/") {
                    &r.final_pos[i]
                } else if what == "position" {
                    &r.full_pos[i]
                } else {
                    &r.full_heading[i]
                };
                (f64d(v), Some(if what == "position" { "cm" } else { "rad" }))
            }
        };
        spec.datasets.push(ds(&path, shape, data, unit));
    }
    spec
}

/// `full/linkbot<i>/<what>` -> (i, what).
fn full_key(path: &str) -> (usize, &str) {
    let mut it = path.split('/').skip(1);
    let i = it
        .next()
        .and_then(|s| s.strip_prefix("linkbot"))
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    (i, it.next().unwrap_or(""))
}

/// Reads records of `runs` runs back, checking that the file belongs to this sweep and that
/// every dataset has the expected shape. Errors name the file and the dataset.
pub fn read_records(
    path: &Path,
    fingerprint: &str,
    d: &Dims,
    runs: usize,
    full: usize,
) -> Result<Records, Error> {
    let shown = path.display();
    let bad = |m: String| Error::new(format!("{shown}: {m}"));
    let r = H5Reader::open(path).map_err(|e| bad(format!("cannot open ({e})")))?;
    match r.attr("", "sweep_fingerprint") {
        Ok(Attr::Str(f)) if f == fingerprint => {}
        Ok(Attr::Str(f)) => {
            return Err(bad(format!(
                "written by a different sweep (fingerprint {f}, this sweep {fingerprint})"
            )));
        }
        _ => {
            return Err(bad(
                "no sweep_fingerprint attribute: not an ensemble file".into()
            ));
        }
    }
    let chains = d.chain_len.len();
    let mut rec = Records {
        seed_index: Vec::new(),
        status: Vec::new(),
        failure_step: Vec::new(),
        failure_bot: Vec::new(),
        valid_frames: Vec::new(),
        centre: Vec::new(),
        objects: Vec::new(),
        object_gap: Vec::new(),
        full_runs: full,
        full_pos: vec![Vec::new(); chains],
        full_heading: vec![Vec::new(); chains],
        final_pos: vec![Vec::new(); chains],
        touched: Vec::new(),
        left_surface: Vec::new(),
        reached_boundary: Vec::new(),
        centre_crossed: Vec::new(),
        chain_crossed: Vec::new(),
        chain_last_crossed: Vec::new(),
    };
    for (p, want) in shapes(d, runs, full) {
        let wrong =
            |got: &[usize]| bad(format!("dataset /{p} has shape {got:?}, expected {want:?}"));
        let is_int = p.starts_with("runs/") || p == "step";
        if is_int {
            let (shape, v) = r.i64s(&p).map_err(|e| bad(format!("{e}")))?;
            if shape != want {
                return Err(wrong(&shape));
            }
            match p.as_str() {
                "runs/seed_index" => rec.seed_index = v,
                "runs/status" => rec.status = v,
                "runs/failure_step" => rec.failure_step = v,
                "runs/failure_bot" => rec.failure_bot = v,
                "runs/valid_frames" => rec.valid_frames = v,
                _ => {}
            }
        } else {
            let (shape, v) = r.f64s(&p).map_err(|e| bad(format!("{e}")))?;
            if shape != want {
                return Err(wrong(&shape));
            }
            match p.as_str() {
                "time" => {}
                "centre/value" => rec.centre = v,
                "objects/value" => rec.objects = v,
                "objects/gap" => rec.object_gap = v,
                "events/touched_surface" => rec.touched = v,
                "events/left_surface" => rec.left_surface = v,
                "events/reached_boundary" => rec.reached_boundary = v,
                "events/centre_crossed_wall" => rec.centre_crossed = v,
                "events/chain_crossed_wall" => rec.chain_crossed = v,
                "events/chain_last_crossed_wall" => rec.chain_last_crossed = v,
                other => {
                    let (i, what) = full_key(other);
                    if let Some(slot) = if other.starts_with("final/") {
                        rec.final_pos.get_mut(i)
                    } else if what == "position" {
                        rec.full_pos.get_mut(i)
                    } else {
                        rec.full_heading.get_mut(i)
                    } {
                        *slot = v;
                    }
                }
            }
        }
    }
    Ok(rec)
}

/// Appends `b` (the next block) to `a`.
pub fn append(a: &mut Records, b: Records) {
    a.seed_index.extend(b.seed_index);
    a.status.extend(b.status);
    a.failure_step.extend(b.failure_step);
    a.failure_bot.extend(b.failure_bot);
    a.valid_frames.extend(b.valid_frames);
    a.centre.extend(b.centre);
    a.objects.extend(b.objects);
    a.object_gap.extend(b.object_gap);
    a.full_runs += b.full_runs;
    for (x, y) in a.full_pos.iter_mut().zip(b.full_pos) {
        x.extend(y);
    }
    for (x, y) in a.full_heading.iter_mut().zip(b.full_heading) {
        x.extend(y);
    }
    for (x, y) in a.final_pos.iter_mut().zip(b.final_pos) {
        x.extend(y);
    }
    a.touched.extend(b.touched);
    a.left_surface.extend(b.left_surface);
    a.reached_boundary.extend(b.reached_boundary);
    a.centre_crossed.extend(b.centre_crossed);
    a.chain_crossed.extend(b.chain_crossed);
    a.chain_last_crossed.extend(b.chain_last_crossed);
}

/// The lock text: the fingerprint and a readable list of the resolved points.
pub fn lock_text(sweep: &Sweep) -> String {
    let mut t = String::new();
    t.push_str("# linkbots ensemble: this directory belongs to one sweep (do not edit).\n");
    t.push_str(&format!("fingerprint = \"{}\"\n", sweep.fingerprint()));
    t.push_str(&format!(
        "sweep_file = {}\n",
        Value::String(sweep.file.display().to_string())
    ));
    // Absolute, so `linkbots ensemble merge DIR` finds the sweep from any working directory.
    let abs = std::fs::canonicalize(&sweep.file).unwrap_or_else(|_| sweep.file.clone());
    t.push_str(&format!(
        "sweep_path = {}\n",
        Value::String(abs.display().to_string())
    ));
    t.push_str(&format!(
        "seeds = {}\nbase_seed = {}\n",
        sweep.seeds, sweep.base_seed
    ));
    t.push_str(&format!(
        "points = {}\nblocks_per_point = {}\n",
        sweep.points.len(),
        sweep.blocks_per_point()
    ));
    for p in &sweep.points {
        let vals: Vec<String> = p.values.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        t.push_str(&format!("# point {:04}: {}\n", p.index, vals.join(", ")));
    }
    t
}

/// The fingerprint recorded in an existing lock, if any.
pub fn lock_fingerprint(dir: &Path) -> Result<Option<String>, Error> {
    let path = dir.join(LOCK);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(Error::new(format!("{}: cannot read: {e}", path.display()))),
    };
    let t: toml::Table = text
        .parse()
        .map_err(|_| Error::new(format!("{}: corrupt lock file (not TOML)", path.display())))?;
    match t.get("fingerprint") {
        Some(Value::String(f)) => Ok(Some(f.clone())),
        _ => Err(Error::new(format!(
            "{}: corrupt lock file (no fingerprint)",
            path.display()
        ))),
    }
}

/// Creates `dir` and its lock, or checks that an existing lock belongs to this sweep.
pub fn claim(dir: &Path, sweep: &Sweep) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| {
        Error::new(format!(
            "{}: cannot create output directory: {e}",
            dir.display()
        ))
    })?;
    let fp = sweep.fingerprint();
    match lock_fingerprint(dir)? {
        Some(f) if f == fp => return Ok(()),
        Some(f) => {
            return Err(Error::new(format!(
                "{}: refusing to mix results: the directory holds sweep {f} ({}), this is sweep {fp} ({}); use another --out or delete the directory",
                dir.display(),
                dir.join(LOCK).display(),
                sweep.file.display()
            )));
        }
        None => {}
    }
    // Written under a per-process name and renamed, so concurrent shards never see half a lock.
    let tmp = dir.join(format!("{LOCK}.{}.partial", std::process::id()));
    let path = dir.join(LOCK);
    std::fs::write(&tmp, lock_text(sweep))
        .and_then(|()| std::fs::rename(&tmp, &path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            Error::new(format!(
                "{}: cannot write the lock file: {e}",
                path.display()
            ))
        })
}

/// Removes the `.partial` leftover of a killed writer of `path`; returns whether there was one.
///
/// Only a file's own writer could be writing it, and each block belongs to exactly one shard,
/// so a shard removes only the leftovers of its own files (never those of a concurrent shard).
pub fn remove_partial(path: &Path) -> bool {
    let mut name = path.as_os_str().to_owned();
    name.push(".partial");
    std::fs::remove_file(PathBuf::from(name)).is_ok()
}

/// Removes stale `sweep.lock.<pid>.partial` files (a killed process between write and rename).
pub fn remove_lock_partials(dir: &Path) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let n = e.file_name();
        let n = n.to_string_lossy();
        if n.starts_with(LOCK) && n.ends_with(".partial") {
            let _ = std::fs::remove_file(e.path());
        }
    }
}
