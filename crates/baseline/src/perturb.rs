//! Physical perturbations of every scene of the check ensemble (`linkbots check --perturb`).
//!
//! The check's power (does it catch a change that moves the physics?) has to be measured
//! without editing engine code, so a perturbation edits the resolved scene of every sweep point
//! after the sweep applied its values, exactly as a changed default or a changed kernel would
//! change the physics: `linkbot.0.theta_c+3`, `physics.d_r*2`, `linkbot.0.inverted=["left_end"]`.
//! The edited scene goes through the scene crate's validation like any scene. Fingerprints are
//! taken before perturbing, so the check compares the perturbed runs with the baseline as if
//! the code had changed.

use crate::error::{Error, PerturbProblem};
use linkbots_ensemble::sweep::{Point, set_path};
use linkbots_sim::params::{Section, spec};
use toml::{Table, Value};

/// How a value is changed.
#[derive(Debug, Clone, PartialEq)]
pub enum Op {
    /// Add this number.
    Add(f64),
    /// Multiply by this number.
    Mul(f64),
    /// Replace by this value.
    Set(Value),
}

/// One perturbation: a dotted scene path and an operation.
#[derive(Debug, Clone, PartialEq)]
pub struct Perturbation {
    /// Dotted path into the scene document (`linkbot.0.theta_c`, `physics.d_r`).
    pub path: String,
    /// The change.
    pub op: Op,
    /// The text as given, for messages.
    pub text: String,
}

impl Perturbation {
    /// Parses `PATH+X`, `PATH-X`, `PATH*X` or `PATH=TOML_VALUE`.
    pub fn parse(s: &str) -> Result<Perturbation, Error> {
        let end = s
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '.'))
            .unwrap_or(s.len());
        let (path, rest) = s.split_at(end);
        let usage = || Error::PerturbUsage {
            text: s.to_string(),
        };
        if path.is_empty() || path.starts_with('.') || path.ends_with('.') || rest.is_empty() {
            return Err(usage());
        }
        let (op, arg) = rest.split_at(1);
        let num = || arg.trim().parse::<f64>().ok().filter(|x| x.is_finite());
        let op = match op {
            "+" => Op::Add(num().ok_or_else(usage)?),
            "-" => Op::Add(-num().ok_or_else(usage)?),
            "*" => Op::Mul(num().ok_or_else(usage)?),
            "=" => {
                let t: Table = format!("v = {arg}").parse().map_err(|_| usage())?;
                Op::Set(t.get("v").cloned().ok_or_else(usage)?)
            }
            _ => return Err(usage()),
        };
        Ok(Perturbation {
            path: path.to_string(),
            op,
            text: s.to_string(),
        })
    }
}

fn get<'a>(doc: &'a Table, path: &str) -> Option<&'a Value> {
    let mut segs = path.split('.');
    let mut cur = doc.get(segs.next()?)?;
    for s in segs {
        cur = match cur {
            Value::Table(t) => t.get(s)?,
            Value::Array(a) => a.get(s.parse::<usize>().ok()?)?,
            _ => return None,
        };
    }
    Some(cur)
}

/// The default of a parameter a scene leaves out, from the engine's parameter table.
fn default_value(path: &str) -> Option<f64> {
    let segs: Vec<&str> = path.split('.').collect();
    let section = match *segs.first()? {
        "physics" => Section::Physics,
        "linkbot" => Section::Linkbot,
        "integrator" => Section::Integrator,
        _ => return None,
    };
    spec(section, segs.last()?).map(|p| p.default)
}

/// Applies the perturbations to one point (its document, text and validated scene). A
/// perturbation of something the scene does not have (`linkbot.0` in the free-bot scene) is
/// skipped: returns the texts of those applied. `scene_file`/`scene_name` are for messages.
pub fn apply(
    point: &mut Point,
    perturbations: &[Perturbation],
    scene_file: &str,
    scene_name: &str,
) -> Result<Vec<String>, Error> {
    let mut doc = point.scene_doc.clone();
    let mut applied = Vec::new();
    for p in perturbations {
        let container = p.path.rsplit_once('.').map_or("", |(c, _)| c);
        let global = matches!(p.path.split('.').next(), Some("physics" | "integrator"));
        if !global && !container.is_empty() && get(&doc, container).is_none() {
            continue;
        }
        let new = match (&p.op, get(&doc, &p.path)) {
            (Op::Set(v), _) => v.clone(),
            (op, current) => {
                let x = match current {
                    Some(Value::Float(f)) => *f,
                    Some(Value::Integer(i)) => *i as f64,
                    Some(v) => {
                        return Err(Error::Perturb {
                            text: p.text.clone(),
                            problem: PerturbProblem::NotANumber {
                                path: p.path.clone(),
                                found: v.type_str(),
                            },
                        });
                    }
                    None => default_value(&p.path).ok_or_else(|| Error::Perturb {
                        text: p.text.clone(),
                        problem: PerturbProblem::Missing {
                            scene_file: scene_file.to_string(),
                            path: p.path.clone(),
                        },
                    })?,
                };
                Value::Float(match op {
                    Op::Add(d) => x + d,
                    Op::Mul(m) => x * m,
                    Op::Set(_) => x,
                })
            }
        };
        set_path(&mut doc, &p.path, new).map_err(|m| Error::Perturb {
            text: p.text.clone(),
            problem: PerturbProblem::Set(m),
        })?;
        applied.push(p.text.clone());
    }
    if applied.is_empty() {
        return Ok(applied);
    }
    let text = doc.to_string();
    let scene = linkbots_scene::parse(&text, scene_file, scene_name).map_err(|source| {
        Error::PerturbedScene {
            applied: applied.clone(),
            source,
        }
    })?;
    point.scene_doc = doc;
    point.scene_text = text;
    point.scene = scene;
    Ok(applied)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn parses_every_form() {
        let p = Perturbation::parse("linkbot.0.theta_c+3").unwrap();
        assert_eq!(
            (p.path.as_str(), &p.op),
            ("linkbot.0.theta_c", &Op::Add(3.0))
        );
        assert_eq!(
            Perturbation::parse("linkbot.0.alpha_s-2.5").unwrap().op,
            Op::Add(-2.5)
        );
        assert_eq!(
            Perturbation::parse("physics.d_r*2").unwrap().op,
            Op::Mul(2.0)
        );
        let p = Perturbation::parse("linkbot.0.inverted=[\"left_end\"]").unwrap();
        assert!(matches!(p.op, Op::Set(Value::Array(_))));
        for bad in ["theta_c", "+3", "physics.d_r*x", "a.b=", "physics.d_r/2"] {
            assert!(Perturbation::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn missing_parameters_use_the_table_default() {
        assert_eq!(default_value("physics.d_r"), Some(2.0));
        assert_eq!(default_value("wall.0.gap"), None);
    }
}
