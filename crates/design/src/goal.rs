//! The goal file (`pipelines/designs/*.toml`): the design space, the scenes a design is run in,
//! the targets (probability statements in the claims' language, all of which must hold), the
//! objective to maximise among designs that meet them, and the search's settings. The format is
//! documented in docs/design.md; every error names the file, the field and what is allowed.

use crate::error::Error;
use crate::space::{Param, Space};
use linkbots_claims::condition::Condition;
use linkbots_claims::runs::{RunStatement, Side};
use std::path::{Path, PathBuf};
use toml::{Table, Value};

const TOP_KEYS: &[&str] = &[
    "description",
    "seed",
    "confidence",
    "initial_seeds",
    "max_seeds",
    "certify_seeds",
    "certify_top",
    "coarse",
    "paper",
    "space",
    "scene",
    "target",
    "objective",
];

/// A scene a design is run in: a scene file, how long, what to record, fixed edits.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSpec {
    /// Name the targets refer to.
    pub name: String,
    /// The scene file (absolute or relative to the working directory).
    pub file: PathBuf,
    /// Run length (s).
    pub duration: f64,
    /// Record every k-th step.
    pub record_every: u64,
    /// Fixed edits applied to every design (`wall.0.gap = 4.0`).
    pub set: Vec<(String, Value)>,
    /// The sweep's `[events]` table, if any.
    pub events: Option<Table>,
}

/// One target: a probability of an event among runs of a scene, or the mean of a runs column
/// over them, above or below a threshold.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// Its id.
    pub id: String,
    /// Index into [`Goal::scenes`].
    pub scene: usize,
    /// The event and its denominator, in the claims' condition language (a mean target's
    /// event is empty: its runs are those meeting `among`).
    pub statement: RunStatement,
    /// For a mean target, the runs column averaged (`value = "channel_speed"`).
    pub mean: Option<String>,
    /// The required side of the threshold.
    pub side: Side,
    /// How the threshold reads the task's words.
    pub why: String,
}

/// What to maximise among designs that meet every target.
#[derive(Debug, Clone, PartialEq)]
pub enum Objective {
    /// The smallest margin over the targets (p - t, or t - p): the design that meets them
    /// most clearly.
    Margin,
    /// One target's probability.
    Probability(usize),
    /// The mean of a numeric runs column over the runs of a scene meeting `among`.
    Mean {
        /// Index into [`Goal::scenes`].
        scene: usize,
        /// The runs column.
        column: String,
        /// Which runs count.
        among: Vec<Condition>,
    },
}

/// How the search runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// The search seed: every engine seed the search and the certification use derives from it.
    pub seed: u64,
    /// Confidence of the certified bounds and of the search's exclusions (family-wise).
    pub confidence: f64,
    /// Seeds each design gets when first run.
    pub initial_seeds: u64,
    /// Most seeds a design gets during the search.
    pub max_seeds: u64,
    /// Fresh seeds per certified design.
    pub certify_seeds: u64,
    /// How many of the best designs are certified.
    pub certify_top: usize,
    /// The first round runs every `coarse`-th value of each numeric parameter.
    pub coarse: usize,
}

/// A parsed goal file.
#[derive(Debug, Clone)]
pub struct Goal {
    /// The file.
    pub file: PathBuf,
    /// Its text, verbatim (fingerprinted with every batch).
    pub text: String,
    /// What the task is, in words.
    pub description: String,
    /// The design space.
    pub space: Space,
    /// Scenes.
    pub scenes: Vec<SceneSpec>,
    /// Targets, all of which must hold.
    pub targets: Vec<Target>,
    /// The objective.
    pub objective: Objective,
    /// Search settings.
    pub settings: Settings,
    /// The paper's design for this task, certified beside the search's (rediscovery).
    pub paper: Option<usize>,
}

/// Reads and parses a goal file.
pub fn load(path: &Path) -> Result<Goal, Error> {
    let text = std::fs::read_to_string(path).map_err(crate::error::io(path, "reading the goal"))?;
    parse(&text, path)
}

/// Parses a goal file's text (`path` for messages and for resolving scene files).
pub fn parse(text: &str, path: &Path) -> Result<Goal, Error> {
    let err = |field: &str, problem: String| Error::Goal {
        file: path.to_path_buf(),
        field: field.to_string(),
        problem,
    };
    let root: Table = text.parse().map_err(|e: toml::de::Error| {
        err("(syntax)", linkbots_claims::spec::syntax_message(text, &e))
    })?;
    for k in root.keys() {
        if !TOP_KEYS.contains(&k.as_str()) {
            return Err(err(
                k,
                format!("unknown key; allowed: {}", TOP_KEYS.join(", ")),
            ));
        }
    }
    let description = match root.get("description") {
        Some(Value::String(s)) => s.clone(),
        _ => {
            return Err(err(
                "description",
                "missing: say what the task is (a string)".into(),
            ));
        }
    };
    let int = |key: &str, default: u64, lo: u64, hi: u64| -> Result<u64, Error> {
        match root.get(key) {
            None => Ok(default),
            Some(Value::Integer(v)) if *v >= lo as i64 && *v <= hi as i64 => Ok(*v as u64),
            Some(v) => Err(err(
                key,
                format!("expected an integer in [{lo}, {hi}], found {v}"),
            )),
        }
    };
    let confidence = match root.get("confidence") {
        None => 0.95,
        Some(Value::Float(c)) if *c >= 0.5 && *c < 1.0 => *c,
        Some(v) => {
            return Err(err(
                "confidence",
                format!("expected a number in [0.5, 1), found {v}"),
            ));
        }
    };
    let settings = Settings {
        // seed x 2^32 + 2^31 + 2^30 must stay below 2^63 (the sweeps' base_seed is a TOML integer).
        seed: int("seed", 1, 0, (1 << 31) - 2)?,
        confidence,
        initial_seeds: int("initial_seeds", 16, 2, 100_000)?,
        max_seeds: int("max_seeds", 512, 2, 1_000_000)?,
        certify_seeds: int("certify_seeds", 1000, 10, 1_000_000)?,
        certify_top: int("certify_top", 3, 1, 20)? as usize,
        coarse: int("coarse", 2, 1, 10)? as usize,
    };
    if settings.max_seeds < settings.initial_seeds {
        return Err(err(
            "max_seeds",
            format!(
                "{} is below initial_seeds = {}",
                settings.max_seeds, settings.initial_seeds
            ),
        ));
    }
    let space = parse_space(root.get("space"), &err)?;
    let scenes = parse_scenes(root.get("scene"), path, &err)?;
    let targets = parse_targets(root.get("target"), &scenes, &err)?;
    let objective = parse_objective(root.get("objective"), &scenes, &targets, &err)?;
    // Every runs column a target or the objective names, against the tables' schema: a
    // mistyped column fails here, with the line of the target, not after a search has run.
    let runs = &linkbots_tables::schema::RUNS;
    for t in &targets {
        let line = linkbots_claims::spec::id_line(text, &t.id);
        for c in t.statement.columns().into_iter().chain(t.mean.as_deref()) {
            runs.check(c)
                .map_err(|p| err(&format!("target \"{}\" (line {line})", t.id), p))?;
        }
    }
    if let Objective::Mean { column, among, .. } = &objective {
        for c in std::iter::once(column.as_str()).chain(among.iter().map(|c| c.column.as_str())) {
            runs.check(c).map_err(|p| err("objective", p))?;
        }
    }
    if targets.is_empty() && objective == Objective::Margin {
        return Err(err(
            "target",
            "a goal needs at least one [[target]] or an [objective] to maximise".into(),
        ));
    }
    let paper = match root.get("paper") {
        None => None,
        Some(Value::Table(t)) => {
            let mut want = Vec::new();
            flatten("", t, &mut want);
            Some(space.find(&want).ok_or_else(|| {
                err(
                    "paper",
                    "must give one value of the space for every parameter of [space]".into(),
                )
            })?)
        }
        Some(v) => {
            return Err(err(
                "paper",
                format!("expected a table of parameter values, found {v}"),
            ));
        }
    };
    Ok(Goal {
        file: path.to_path_buf(),
        text: text.to_string(),
        description,
        space,
        scenes,
        targets,
        objective,
        settings,
        paper,
    })
}

/// Dotted keys (`linkbot.0.theta_c = ...` or `"linkbot.0.theta_c" = ...`) as `(path, value)`;
/// a table with `from` is a range leaf, not a nesting level.
fn flatten(prefix: &str, t: &Table, out: &mut Vec<(String, Value)>) {
    for (k, v) in t {
        let path = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            Value::Table(sub) if !sub.contains_key("from") => flatten(&path, sub, out),
            other => out.push((path, other.clone())),
        }
    }
}

type ErrFn<'a> = dyn Fn(&str, String) -> Error + 'a;

fn parse_space(v: Option<&Value>, err: &ErrFn) -> Result<Space, Error> {
    let Some(Value::Table(t)) = v else {
        return Err(err(
            "space",
            "missing: a [space] table of parameter ranges or lists".into(),
        ));
    };
    let mut leaves = Vec::new();
    flatten("", t, &mut leaves);
    if leaves.is_empty() {
        return Err(err("space", "needs at least one parameter".into()));
    }
    let mut params = Vec::new();
    for (path, v) in leaves {
        let field = format!("space.{path}");
        let values: Vec<Value> = match &v {
            Value::Array(a) if !a.is_empty() => a.clone(),
            Value::Table(r) => range(r).map_err(|p| err(&field, p))?,
            _ => {
                return Err(err(
                    &field,
                    format!("expected a non-empty list or {{ from, to, step }}, found {v}"),
                ));
            }
        };
        let numeric = values
            .iter()
            .all(|x| matches!(x, Value::Integer(_) | Value::Float(_)));
        let p = Param {
            path,
            values,
            numeric,
        };
        if numeric && (1..p.values.len()).any(|i| p.number(i) <= p.number(i - 1)) {
            return Err(err(
                &field,
                "numeric values must be strictly ascending".into(),
            ));
        }
        params.push(p);
    }
    let designs = params
        .iter()
        .try_fold(1usize, |acc, p| acc.checked_mul(p.values.len()));
    if designs.is_none_or(|n| n > 1_000_000) {
        return Err(err("space", "more than 1000000 designs".into()));
    }
    let space = Space { params };
    if space.len() > 1_000_000 {
        return Err(err(
            "space",
            format!("{} designs; at most 1000000", space.len()),
        ));
    }
    Ok(space)
}

/// `{ from, to, step }` as its values (integers stay integers).
fn range(r: &Table) -> Result<Vec<Value>, String> {
    for k in r.keys() {
        if !["from", "to", "step"].contains(&k.as_str()) {
            return Err(format!("unknown key {k}; a range has from, to, step"));
        }
    }
    let get = |k: &str| match r.get(k) {
        Some(Value::Integer(v)) => Ok((*v as f64, true)),
        Some(Value::Float(v)) => Ok((*v, false)),
        _ => Err(format!("a range needs a number `{k}`")),
    };
    let ((from, i1), (to, i2), (step, i3)) = (get("from")?, get("to")?, get("step")?);
    if step.is_nan() || step <= 0.0 || to < from || ((to - from) / step) > 100_000.0 {
        return Err(format!(
            "needs from <= to and step > 0 with at most 100000 values, found from = {from}, to = {to}, step = {step}"
        ));
    }
    let n = ((to - from) / step + 1e-9).floor() as usize + 1;
    Ok((0..n)
        .map(|k| {
            let x = from + step * k as f64;
            if i1 && i2 && i3 {
                Value::Integer(x.round() as i64)
            } else {
                Value::Float(x)
            }
        })
        .collect())
}

fn parse_scenes(v: Option<&Value>, goal: &Path, err: &ErrFn) -> Result<Vec<SceneSpec>, Error> {
    let Some(Value::Array(items)) = v else {
        return Err(err("scene", "missing: one or more [[scene]] tables".into()));
    };
    let base = goal.parent().unwrap_or(Path::new("."));
    let mut out: Vec<SceneSpec> = Vec::new();
    for (i, it) in items.iter().enumerate() {
        let f = |k: &str| format!("scene[{i}].{k}");
        let Value::Table(t) = it else {
            return Err(err(&format!("scene[{i}]"), "expected a table".into()));
        };
        for k in t.keys() {
            if !["name", "scene", "duration", "record_every", "set", "events"].contains(&k.as_str())
            {
                return Err(err(
                    &f(k),
                    "unknown key; allowed: name, scene, duration, record_every, set, events".into(),
                ));
            }
        }
        let name = match t.get("name") {
            Some(Value::String(s)) if !s.is_empty() => s.clone(),
            _ => {
                return Err(err(
                    &f("name"),
                    "missing: a non-empty name the targets use".into(),
                ));
            }
        };
        if out.iter().any(|s| s.name == name) {
            return Err(err(&f("name"), format!("\"{name}\" names two scenes")));
        }
        let file = match t.get("scene") {
            Some(Value::String(s)) => base.join(s),
            _ => {
                return Err(err(
                    &f("scene"),
                    "missing: the scene file, relative to the goal file".into(),
                ));
            }
        };
        let duration = match t.get("duration") {
            Some(Value::Integer(v)) if *v > 0 => *v as f64,
            Some(Value::Float(v)) if *v > 0.0 => *v,
            _ => {
                return Err(err(
                    &f("duration"),
                    "missing: the run length in s (> 0)".into(),
                ));
            }
        };
        let record_every = match t.get("record_every") {
            None => 20,
            Some(Value::Integer(v)) if *v >= 1 => *v as u64,
            Some(v) => {
                return Err(err(
                    &f("record_every"),
                    format!("expected an integer >= 1, found {v}"),
                ));
            }
        };
        let mut set = Vec::new();
        match t.get("set") {
            None => {}
            Some(Value::Table(s)) => flatten("", s, &mut set),
            Some(v) => {
                return Err(err(
                    &f("set"),
                    format!("expected a table of fixed values, found {v}"),
                ));
            }
        }
        let events = match t.get("events") {
            None => None,
            Some(Value::Table(e)) => Some(e.clone()),
            Some(v) => {
                return Err(err(
                    &f("events"),
                    format!("expected a sweep [events] table, found {v}"),
                ));
            }
        };
        out.push(SceneSpec {
            name,
            file,
            duration,
            record_every,
            set,
            events,
        });
    }
    if out.is_empty() {
        return Err(err("scene", "needs at least one [[scene]]".into()));
    }
    Ok(out)
}

fn strings(v: Option<&Value>, field: &str, err: &ErrFn) -> Result<Option<Vec<String>>, Error> {
    match v {
        None => Ok(None),
        Some(Value::Array(a)) => a
            .iter()
            .map(|x| match x {
                Value::String(s) => Ok(s.clone()),
                other => Err(err(
                    field,
                    format!("expected condition strings, found {other}"),
                )),
            })
            .collect::<Result<Vec<_>, _>>()
            .map(Some),
        Some(v) => Err(err(
            field,
            format!("expected a list of conditions, found {v}"),
        )),
    }
}

fn scene_index(
    v: Option<&Value>,
    scenes: &[SceneSpec],
    field: &str,
    err: &ErrFn,
) -> Result<usize, Error> {
    let names = || {
        scenes
            .iter()
            .map(|s| s.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    match v {
        None if scenes.len() == 1 => Ok(0),
        Some(Value::String(s)) => scenes.iter().position(|x| x.name == *s).ok_or_else(|| {
            err(
                field,
                format!("no scene named \"{s}\"; scenes: {}", names()),
            )
        }),
        _ => Err(err(field, format!("name one of the scenes: {}", names()))),
    }
}

fn parse_targets(
    v: Option<&Value>,
    scenes: &[SceneSpec],
    err: &ErrFn,
) -> Result<Vec<Target>, Error> {
    let items = match v {
        None => return Ok(Vec::new()),
        Some(Value::Array(a)) => a,
        Some(v) => {
            return Err(err(
                "target",
                format!("expected [[target]] tables, found {v}"),
            ));
        }
    };
    let mut out: Vec<Target> = Vec::new();
    for (i, it) in items.iter().enumerate() {
        let f = |k: &str| format!("target[{i}].{k}");
        let Value::Table(t) = it else {
            return Err(err(&format!("target[{i}]"), "expected a table".into()));
        };
        for k in t.keys() {
            if ![
                "id", "scene", "event", "value", "among", "above", "below", "why",
            ]
            .contains(&k.as_str())
            {
                return Err(err(
                    &f(k),
                    "unknown key; allowed: id, scene, event or value, among, above, below, why"
                        .into(),
                ));
            }
        }
        let id = match t.get("id") {
            Some(Value::String(s)) if !s.is_empty() => s.clone(),
            _ => return Err(err(&f("id"), "missing: a non-empty id".into())),
        };
        if out.iter().any(|x| x.id == id) {
            return Err(err(&f("id"), format!("\"{id}\" names two targets")));
        }
        let scene = scene_index(t.get("scene"), scenes, &f("scene"), err)?;
        let event = strings(t.get("event"), &f("event"), err)?.unwrap_or_default();
        let among = strings(t.get("among"), &f("among"), err)?;
        // Each list on its own first, so an error names the list it is in.
        RunStatement::parse(&["status == 0".to_string()], among.as_deref())
            .map_err(|p| err(&f("among"), p))?;
        let mean = match t.get("value") {
            None => None,
            Some(Value::String(c)) if !c.is_empty() && event.is_empty() => Some(c.clone()),
            Some(Value::String(_)) => {
                return Err(err(
                    &f("value"),
                    "a target has an event (a probability) or a value (a mean), not both".into(),
                ));
            }
            Some(v) => {
                return Err(err(
                    &f("value"),
                    format!("expected a runs column name, found {v}"),
                ));
            }
        };
        let statement = if mean.is_some() {
            let mut s = RunStatement::parse(&["status == 0".to_string()], among.as_deref())
                .map_err(|p| err(&f("among"), p))?;
            s.event.clear();
            s
        } else {
            RunStatement::parse(&event, among.as_deref()).map_err(|p| err(&f("event"), p))?
        };
        // A probability's threshold lies in [0, 1]; a mean's is any finite number.
        let prob = |k: &str| match t.get(k) {
            None => Ok(None),
            Some(Value::Float(x)) if mean.is_some() && x.is_finite() => Ok(Some(*x)),
            Some(Value::Integer(x)) if mean.is_some() => Ok(Some(*x as f64)),
            Some(Value::Float(x)) if (0.0..=1.0).contains(x) => Ok(Some(*x)),
            Some(Value::Integer(x)) if (0..=1).contains(x) => Ok(Some(*x as f64)),
            Some(v) if mean.is_some() => {
                Err(err(&f(k), format!("expected a finite number, found {v}")))
            }
            Some(v) => Err(err(
                &f(k),
                format!("expected a probability in [0, 1], found {v}"),
            )),
        };
        let side = match (prob("above")?, prob("below")?) {
            (Some(a), None) => Side::Above(a),
            (None, Some(b)) => Side::Below(b),
            _ => {
                return Err(err(
                    &f("above"),
                    "give exactly one of above or below".into(),
                ));
            }
        };
        let why = match t.get("why") {
            Some(Value::String(s)) => s.clone(),
            _ => {
                return Err(err(
                    &f("why"),
                    "missing: how the threshold reads the task's words".into(),
                ));
            }
        };
        out.push(Target {
            id,
            scene,
            statement,
            mean,
            side,
            why,
        });
    }
    Ok(out)
}

fn parse_objective(
    v: Option<&Value>,
    scenes: &[SceneSpec],
    targets: &[Target],
    err: &ErrFn,
) -> Result<Objective, Error> {
    let t = match v {
        None => return Ok(Objective::Margin),
        Some(Value::Table(t)) => t,
        Some(v) => return Err(err("objective", format!("expected a table, found {v}"))),
    };
    for k in t.keys() {
        if !["maximize", "scene", "value", "among"].contains(&k.as_str()) {
            return Err(err(
                &format!("objective.{k}"),
                "unknown key; allowed: maximize (a target id or \"margin\"), or scene, value, among".into(),
            ));
        }
    }
    match (t.get("maximize"), t.get("value")) {
        (Some(Value::String(m)), None) if m == "margin" => Ok(Objective::Margin),
        (Some(Value::String(m)), None) => targets
            .iter()
            .position(|x| x.id == *m)
            .map(Objective::Probability)
            .ok_or_else(|| err("objective.maximize", format!("no target \"{m}\" (or write \"margin\")"))),
        (None, Some(Value::String(col))) => {
            let scene = scene_index(t.get("scene"), scenes, "objective.scene", err)?;
            let among = strings(t.get("among"), "objective.among", err)?
                .unwrap_or_else(|| vec!["status == 0".into()]);
            let among = among
                .iter()
                .map(|c| Condition::parse(c))
                .collect::<Result<Vec<_>, _>>()
                .map_err(|p| err("objective.among", p))?;
            Ok(Objective::Mean {
                scene,
                column: col.clone(),
                among,
            })
        }
        _ => Err(err(
            "objective",
            "give `maximize = \"TARGET\"` (or \"margin\"), or `value = \"COLUMN\"` with an optional scene and among".into(),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOAL: &str = r#"
description = "blocks a gap"
paper = { linkbot.0.theta_c = 90, linkbot.0.n = 15 }
[space]
linkbot.0.theta_c = { from = 10, to = 180, step = 10 }
linkbot.0.n = [7, 11, 15]
[[scene]]
name = "gap"
scene = "../scenes/gap.toml"
duration = 20
set = { wall.0.gap = 4.0 }
[[target]]
id = "blocks"
event = ["gap_outcome == blocked"]
above = 0.9
why = "the paper's blocker"
"#;

    #[test]
    fn every_shipped_goal_loads() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../pipelines/designs");
        let mut n = 0;
        for e in std::fs::read_dir(&dir).expect("pipelines/designs") {
            let p = e.expect("entry").path();
            if p.extension().is_some_and(|x| x == "toml") {
                load(&p).unwrap_or_else(|e| panic!("{e}"));
                n += 1;
            }
        }
        assert!(n >= 7, "{n} goals");
    }

    #[test]
    fn parses_a_goal_and_names_fields_in_errors() {
        let g = parse(GOAL, Path::new("pipelines/designs/g.toml")).expect("valid");
        assert_eq!(g.space.len(), 18 * 3);
        // Parameters in sorted path order, like a sweep's [grid].
        assert_eq!(g.space.params[1].values.len(), 18);
        assert_eq!(
            g.scenes[0].set,
            [("wall.0.gap".to_string(), Value::Float(4.0))]
        );
        assert_eq!(
            g.scenes[0].file,
            Path::new("pipelines/designs/../scenes/gap.toml")
        );
        assert_eq!(g.targets[0].side, Side::Above(0.9));
        assert_eq!(g.paper, Some(2 * 18 + 8));
        assert_eq!(g.objective, Objective::Margin);
        let bad = |from: &str, to: &str| {
            parse(&GOAL.replace(from, to), Path::new("g.toml"))
                .expect_err("invalid")
                .to_string()
        };
        assert_eq!(
            bad("above = 0.9", "above = 1.5"),
            "g.toml: target[0].above: expected a probability in [0, 1], found 1.5"
        );
        assert!(
            bad("step = 10", "step = 0")
                .starts_with("g.toml: space.linkbot.0.theta_c: needs from <= to")
        );
        assert!(bad("[7, 11, 15]", "[15, 7]").contains("strictly ascending"));
        assert!(bad("gap_outcome == blocked", "gap_outcome blocked").contains("target[0].event"));
        // A column no runs table has fails at load, naming the target, its line and the known
        // columns.
        let e = bad("gap_outcome == blocked", "gap_outcom == blocked");
        assert!(
            e.contains("target \"")
                && e.contains("(line ")
                && e.contains("no column \"gap_outcom\" in runs.csv (known: point, seed_index"),
            "{e}"
        );
        assert!(bad("linkbot.0.n = 15", "linkbot.0.n = 9").contains("paper"));
        assert!(bad("description", "descr").starts_with("g.toml: descr: unknown key"));
        // A mean target: any finite threshold, no event.
        let mean = GOAL.replace(
            "event = [\"gap_outcome == blocked\"]\nabove = 0.9",
            "value = \"channel_speed\"\nabove = 6.5",
        );
        let g = parse(&mean, Path::new("g.toml")).expect("mean target");
        assert_eq!(g.targets[0].mean.as_deref(), Some("channel_speed"));
        assert_eq!(g.targets[0].side, Side::Above(6.5));
        assert!(g.targets[0].statement.event.is_empty());
        let both = mean.replace("value = ", "event = [\"gait == translation\"]\nvalue = ");
        let e = parse(&both, Path::new("g.toml")).expect_err("both");
        assert!(
            e.to_string()
                .contains("target[0].value: a target has an event"),
            "{e}"
        );
    }
}
