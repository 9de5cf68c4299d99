//! Physical perturbations of every scene of the check ensemble (`linkbots check --perturb`).
//!
//! The check's power (does it catch a change that moves the physics?) has to be measured
//! without editing engine code, so a perturbation edits the resolved scene of every sweep point
//! after the sweep applied its values, exactly as a changed default or a changed kernel would
//! change the physics: `linkbot.0.theta_c+3`, `physics.d_r*2`, `linkbot.0.inverted=["left_end"]`.
//! A `*` segment stands for every entry of the list or table there (`linkbot.*.alpha_s+3`: every
//! link-bot of the scene, as a changed default would; `wall.*.arc.radius*1.05`: every arc wall).
//! A `SCENE:` prefix (the scene file's stem) limits a perturbation to that scene's sweeps:
//! `two-linkbots-gap:linkbot.1.inverted=["left_end"]`; perturbations apply in the order given, so
//! a later scene-qualified one can replace an earlier global one there.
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
    /// Only the sweeps of this scene (its file stem, `two-linkbots-gap`); `None`: every scene.
    pub scene: Option<String>,
    /// Dotted path into the scene document (`linkbot.0.theta_c`, `physics.d_r`).
    pub path: String,
    /// The change.
    pub op: Op,
    /// The text as given, for messages.
    pub text: String,
}

impl Perturbation {
    /// Parses `[SCENE:]PATH+X`, `PATH-X`, `PATH*X` or `PATH=TOML_VALUE`; a segment of PATH may
    /// be `*` (every entry there), told from the `*` operator by the dots around it.
    pub fn parse(text: &str) -> Result<Perturbation, Error> {
        let usage = || Error::PerturbUsage {
            text: text.to_string(),
        };
        // A scene qualifier: the text before the first ':' when it holds no '=' (a TOML value
        // after '=' may hold ':').
        let (scene, s) = match text.split_once(':') {
            Some((sc, rest)) if !sc.contains('=') && !sc.contains('"') => {
                if sc.is_empty() {
                    return Err(usage());
                }
                (Some(sc.to_string()), rest)
            }
            _ => (None, text),
        };
        let b = s.as_bytes();
        let end = (0..b.len())
            .find(|&i| {
                let c = b[i];
                let wildcard = c == b'*'
                    && i > 0
                    && b[i - 1] == b'.'
                    && b.get(i + 1).is_some_and(|&n| n == b'.');
                !(c.is_ascii_alphanumeric() || c == b'_' || c == b'.' || wildcard)
            })
            .unwrap_or(s.len());
        let (path, rest) = s.split_at(end);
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
            scene,
            path: path.to_string(),
            op,
            text: text.to_string(),
        })
    }
}

/// The concrete paths of `path` in `doc`: every `*` segment replaced by each index of the list
/// (or key of the table) there; none when the list is missing or empty.
fn expand(doc: &Table, path: &str) -> Vec<String> {
    let mut out = vec![String::new()];
    for seg in path.split('.') {
        let mut next = Vec::new();
        for pre in &out {
            let join = |s: &str| {
                if pre.is_empty() {
                    s.to_string()
                } else {
                    format!("{pre}.{s}")
                }
            };
            if seg == "*" {
                let keys: Vec<String> = match get(doc, pre) {
                    Some(Value::Array(a)) => (0..a.len()).map(|i| i.to_string()).collect(),
                    Some(Value::Table(t)) => t.keys().cloned().collect(),
                    _ => Vec::new(),
                };
                next.extend(keys.iter().map(|k| join(k)));
            } else {
                next.push(join(seg));
            }
        }
        out = next;
    }
    out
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
/// perturbation of something the scene does not have (`linkbot.0` in the free-bot scene), or
/// qualified with another scene, is skipped: returns the texts of those applied. `scene_name`
/// (the scene file's stem) is what a qualifier is compared with; `scene_file` is for messages.
pub fn apply(
    point: &mut Point,
    perturbations: &[Perturbation],
    scene_file: &str,
    scene_name: &str,
) -> Result<Vec<String>, Error> {
    let mut doc = point.scene_doc.clone();
    let mut applied = Vec::new();
    for p in perturbations {
        if p.scene.as_ref().is_some_and(|sc| sc != scene_name) {
            continue;
        }
        let mut hit = false;
        for path in expand(&doc, &p.path) {
            hit |= apply_one(&mut doc, p, &path, scene_file)?;
        }
        if hit {
            applied.push(p.text.clone());
        }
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

/// Applies `p` at the concrete `path` (no `*`); false when the scene does not have what the path
/// points into (skipped).
fn apply_one(
    doc: &mut Table,
    p: &Perturbation,
    path: &str,
    scene_file: &str,
) -> Result<bool, Error> {
    let container = path.rsplit_once('.').map_or("", |(c, _)| c);
    let global = matches!(path.split('.').next(), Some("physics" | "integrator"));
    if !global && !container.is_empty() && get(doc, container).is_none() {
        return Ok(false);
    }
    let new = match (&p.op, get(doc, path)) {
        (Op::Set(v), _) => v.clone(),
        (op, current) => {
            let x = match current {
                Some(Value::Float(f)) => *f,
                Some(Value::Integer(i)) => *i as f64,
                Some(v) => {
                    return Err(Error::Perturb {
                        text: p.text.clone(),
                        problem: PerturbProblem::NotANumber {
                            path: path.to_string(),
                            found: v.type_str(),
                        },
                    });
                }
                None => default_value(path).ok_or_else(|| Error::Perturb {
                    text: p.text.clone(),
                    problem: PerturbProblem::Missing {
                        scene_file: scene_file.to_string(),
                        path: path.to_string(),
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
    set_path(doc, path, new).map_err(|m| Error::Perturb {
        text: p.text.clone(),
        problem: PerturbProblem::Set(m),
    })?;
    Ok(true)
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
    fn a_star_segment_is_every_entry() {
        let p = Perturbation::parse("linkbot.*.theta_c*2").unwrap();
        assert_eq!(
            (p.path.as_str(), &p.op),
            ("linkbot.*.theta_c", &Op::Mul(2.0))
        );
        let p = Perturbation::parse("wall.*.arc.radius+0.1").unwrap();
        assert_eq!(p.path, "wall.*.arc.radius");
        let p = Perturbation::parse("two-linkbots-gap:linkbot.1.inverted=[\"left_end\"]").unwrap();
        assert_eq!(p.scene.as_deref(), Some("two-linkbots-gap"));
        assert_eq!(p.path, "linkbot.1.inverted");
        let p = Perturbation::parse("linkbot.0.name=\"a:b\"").unwrap();
        assert_eq!((p.scene, p.path.as_str()), (None, "linkbot.0.name"));
        for bad in ["*.d_r+1", "linkbot.*", "linkbot.0.*+3", ":physics.d_r*2"] {
            assert!(Perturbation::parse(bad).is_err(), "{bad}");
        }
        let doc: Table = "[[linkbot]]\nn = 15\n[[linkbot]]\nn = 7\n[physics]\nd_r = 2.0\n"
            .parse()
            .unwrap();
        assert_eq!(
            expand(&doc, "linkbot.*.theta_c"),
            ["linkbot.0.theta_c", "linkbot.1.theta_c"]
        );
        assert_eq!(expand(&doc, "physics.d_r"), ["physics.d_r"]);
        assert!(expand(&doc, "wall.*.arc.radius").is_empty());
        let mut d = doc.clone();
        let p = Perturbation::parse("linkbot.*.theta_c+3").unwrap();
        for path in expand(&doc, &p.path) {
            assert!(apply_one(&mut d, &p, &path, "scene.toml").unwrap());
        }
        for i in 0..2 {
            let t = get(&d, &format!("linkbot.{i}.theta_c")).unwrap();
            assert_eq!(t.as_float(), Some(23.0), "chain {i}: default 20 + 3");
        }
    }

    #[test]
    fn missing_parameters_use_the_table_default() {
        assert_eq!(default_value("physics.d_r"), Some(2.0));
        assert_eq!(default_value("wall.0.gap"), None);
    }
}
