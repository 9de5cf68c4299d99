//! Command-line overrides of a loaded scene (`--dt`, `--duration`, ...), checked like the file.

use crate::{Problem, SceneError};
use linkbots_sim::Plan;
use linkbots_sim::params::{Section, spec};
use linkbots_sim::scene::{Scene, Scheme};

/// Command-line replacements for scene values (interface units).
#[derive(Debug, Clone, Default)]
pub struct Overrides {
    /// `--dt` (s).
    pub dt: Option<f64>,
    /// `--duration` (s).
    pub duration: Option<f64>,
    /// `--record-every` (steps).
    pub record_every: Option<u64>,
    /// `--scheme`.
    pub scheme: Option<Scheme>,
}

/// Applies command-line overrides with the same range and stability checks as the file.
pub fn with_overrides(mut scene: Scene, o: &Overrides) -> Result<Scene, SceneError> {
    let check = |flag: &str, key: &str, v: f64| -> Result<f64, SceneError> {
        let s = spec(Section::Integrator, key).ok_or_else(|| {
            flag_error(
                flag,
                Problem::Internal("internal: no such parameter".into()),
            )
        })?;
        if s.allows(v) {
            Ok(v)
        } else {
            Err(flag_error(
                flag,
                Problem::FlagOutOfRange {
                    value: v,
                    allowed: s.range_text(),
                    unit: s.unit,
                },
            ))
        }
    };
    if let Some(v) = o.dt {
        scene.integrator.dt = check("--dt", "dt", v)?;
    }
    if let Some(v) = o.duration {
        scene.integrator.duration = check("--duration", "duration", v)?;
    }
    if let Some(v) = o.record_every {
        scene.integrator.record_every = check("--record-every", "record_every", v as f64)? as u64;
    }
    if let Some(v) = o.scheme {
        scene.integrator.scheme = v;
    }
    let lim = Plan::compile(&scene).stability_limit();
    if scene.integrator.dt >= lim.dt_max {
        return Err(flag_error(
            "--dt",
            Problem::AboveStabilityLimit {
                dt: scene.integrator.dt,
                effect: lim.effect,
                dt_max: lim.dt_max,
            },
        ));
    }
    Ok(scene)
}

/// An error about a command-line flag: there is no file or line to name.
fn flag_error(flag: &str, problem: Problem) -> SceneError {
    SceneError {
        file: "(command line)".into(),
        line: None,
        field: flag.into(),
        message: Box::new(problem),
    }
}
