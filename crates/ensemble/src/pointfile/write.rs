//! Writing block and point files from [`Records`]: the root attributes that make a file
//! self-describing, the resolved parameters, the swept values, and every dataset of the
//! schema's table with its unit and chunking.

use super::layout::{Dims, Field, Records, datasets};
use crate::sweep::{Point, Sweep};
use linkbots_h5::{ALLOW_NONFINITE, Attr, Data, Dataset, FileSpec};
use linkbots_sim::Plan;
use linkbots_sim::scene::Resolved;
use toml::Value;

/// Layout version of ensemble files (bump on any change of the "Ensembles" section).
pub const FORMAT_VERSION: i64 = 1;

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
        ("kernels".into(), s(&plan.kernel_names())),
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
    let mut r = r.clone();
    for spec_ds in datasets(d, runs, r.full_runs) {
        let data = match spec_ds.path.as_str() {
            "time" => Data::F64(time.clone()),
            "step" => Data::I64(steps.clone()),
            path => match r.field(path) {
                Some(Field::I64(v)) => Data::I64(std::mem::take(v)),
                Some(Field::F64(v)) => Data::F64(std::mem::take(v)),
                None => continue,
            },
        };
        spec.datasets
            .push(ds(&spec_ds.path, spec_ds.shape, data, spec_ds.unit));
    }
    spec
}
