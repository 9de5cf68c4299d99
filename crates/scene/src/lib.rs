//! linkbots-scene: scene files in TOML.
//!
//! The "low" half of the two-phase configuration: this crate reads what a user wrote, rejects
//! anything unknown, mistyped or out of range with an error that names the file, the line, the
//! field and the allowed range, and only then builds a [`linkbots_sim::Scene`] in internal units
//! (degrees become radians here and nowhere else). Numeric ranges and defaults come from
//! [`linkbots_sim::params::PARAMS`], so this crate holds no numbers of its own.

mod locate;

use linkbots_sim::geometry::{OBJECT_KINDS, named_shape};
use linkbots_sim::params::{ParamSpec, Section, spec};
use linkbots_sim::scene::{Jitter, LinkbotSpec, NotchForm, ObjectSpec, Scene, Scheme, Shape, Wall};
use linkbots_sim::{Plan, check_initial_overlap};
use std::fmt;
use std::path::Path;
use toml::{Table, Value};

/// A problem with a scene file. Display gives `file:line: field: message`.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The scene file (or `<string>`).
    pub file: String,
    /// 1-based line, when it can be located.
    pub line: Option<usize>,
    /// Dotted field path, e.g. `linkbot[1].theta_c`.
    pub field: String,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{}: {}: {}", self.file, l, self.field, self.message),
            None => write!(f, "{}: {}: {}", self.file, self.field, self.message),
        }
    }
}

impl std::error::Error for SceneError {}

/// A parsed scene plus the text it came from (recorded in outputs).
#[derive(Debug, Clone)]
pub struct LoadedScene {
    /// The validated scene.
    pub scene: Scene,
    /// The file's text, verbatim.
    pub text: String,
}

/// Reads and validates a scene file.
pub fn load(path: &Path) -> Result<LoadedScene, SceneError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| SceneError {
        file: file.clone(),
        line: None,
        field: "(file)".into(),
        message: format!("cannot read scene file: {e}"),
    })?;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scene".into());
    let scene = parse(&text, &file, &name)?;
    Ok(LoadedScene { scene, text })
}

/// Parses and validates scene text; `file` is used in messages, `name` when the text has none.
pub fn parse(text: &str, file: &str, name: &str) -> Result<Scene, SceneError> {
    let root: Table = text.parse::<Table>().map_err(|e| {
        let line = e.span().map(|s| locate::line_of_offset(text, s.start));
        SceneError {
            file: file.into(),
            line,
            field: "(syntax)".into(),
            message: e.message().to_string(),
        }
    })?;
    let mut cx = Cx { text, file };
    let scene = cx.scene(&root, name)?;
    let plan = Plan::compile(&scene);
    let lim = plan.stability_limit();
    if scene.integrator.dt >= lim.dt_max {
        return Err(cx.err(
            &Path_::key("integrator", "dt"),
            format!(
                "dt = {} s is above the stability limit of this scene's stiffest effect ({}): dt must be below {:.4e} s",
                scene.integrator.dt, lim.effect, lim.dt_max
            ),
        ));
    }
    check_initial_overlap(&plan).map_err(|e| {
        let idx = e
            .message
            .split("of linkbot ")
            .nth(1)
            .and_then(|s| s.split_whitespace().next())
            .and_then(|s| s.parse::<usize>().ok());
        let at = match idx {
            Some(i) => chain_path(&scene, i),
            None => Path_::table("linkbot"),
        };
        cx.err(&at, format!("initial bots overlap: {}", e.message))
    })?;
    Ok(scene)
}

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
        let s = spec(Section::Integrator, key).ok_or_else(|| SceneError {
            file: "(command line)".into(),
            line: None,
            field: flag.into(),
            message: "internal: no such parameter".into(),
        })?;
        if s.allows(v) {
            Ok(v)
        } else {
            Err(SceneError {
                file: "(command line)".into(),
                line: None,
                field: flag.into(),
                message: format!(
                    "{v} {} is out of range; allowed: {} {}",
                    s.unit,
                    s.range_text(),
                    s.unit
                ),
            })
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
        return Err(SceneError {
            file: "(command line)".into(),
            line: None,
            field: "--dt".into(),
            message: format!(
                "dt = {} s is above the stability limit of this scene's stiffest effect ({}): dt must be below {:.4e} s",
                scene.integrator.dt, lim.effect, lim.dt_max
            ),
        });
    }
    Ok(scene)
}

/// Path to the table a chain came from: chains from `[[linkbot]]` come first, then `[[bot]]`.
fn chain_path(scene: &Scene, i: usize) -> Path_ {
    let chains = scene.linkbots.iter().filter(|c| c.n > 1).count();
    if i < chains {
        Path_::item("linkbot", i, "position")
    } else {
        Path_::item("bot", i - chains, "position")
    }
}

/// A field location: table, optional array index, optional key.
#[derive(Debug, Clone)]
struct Path_ {
    table: Option<&'static str>,
    index: Option<usize>,
    key: Option<String>,
}

impl Path_ {
    fn table(t: &'static str) -> Self {
        Path_ {
            table: Some(t),
            index: None,
            key: None,
        }
    }
    fn key(t: &'static str, k: &str) -> Self {
        Path_ {
            table: Some(t),
            index: None,
            key: Some(k.into()),
        }
    }
    fn item(t: &'static str, i: usize, k: &str) -> Self {
        Path_ {
            table: Some(t),
            index: Some(i),
            key: (!k.is_empty()).then(|| k.to_string()),
        }
    }
    fn top(k: &str) -> Self {
        Path_ {
            table: None,
            index: None,
            key: (!k.is_empty()).then(|| k.to_string()),
        }
    }
    fn display(&self) -> String {
        let mut s = String::new();
        if let Some(t) = self.table {
            s.push_str(t);
        }
        if let Some(i) = self.index {
            s.push_str(&format!("[{i}]"));
        }
        if let Some(k) = &self.key {
            if !s.is_empty() {
                s.push('.');
            }
            s.push_str(k);
        }
        s
    }
}

struct Cx<'a> {
    text: &'a str,
    file: &'a str,
}

const TOP_KEYS: &[&str] = &[
    "name",
    "description",
    "integrator",
    "physics",
    "paper",
    "linkbot",
    "bot",
    "wall",
    "object",
];

impl Cx<'_> {
    fn err(&self, at: &Path_, message: String) -> SceneError {
        SceneError {
            file: self.file.into(),
            line: locate::line_of(self.text, at.table, at.index, at.key.as_deref()),
            field: at.display(),
            message,
        }
    }

    fn unknown_keys(&self, t: &Table, allowed: &[&str], at: &Path_) -> Result<(), SceneError> {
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
    fn param(&self, t: &Table, section: Section, key: &str, at: &Path_) -> Result<f64, SceneError> {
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

    fn number(&self, v: &Value, at: &Path_) -> Result<f64, SceneError> {
        match v {
            Value::Float(f) => Ok(*f),
            Value::Integer(i) => Ok(*i as f64),
            other => Err(self.err(at, format!("expected a number, found {}", other.type_str()))),
        }
    }

    /// A number with an explicit range (for fields that are not model parameters).
    fn ranged(
        &self,
        t: &Table,
        key: &str,
        default: f64,
        (lo, hi): (f64, f64),
        unit: &str,
        at: &Path_,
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

    fn point(&self, v: &Value, at: &Path_) -> Result<[f64; 2], SceneError> {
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

    fn string<'v>(
        &self,
        t: &'v Table,
        key: &str,
        at: &Path_,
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

    fn choice<T: Copy>(
        &self,
        t: &Table,
        key: &str,
        options: &[(&str, T)],
        default: T,
        at: &Path_,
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

    fn subtable<'v>(
        &self,
        root: &'v Table,
        key: &'static str,
    ) -> Result<Option<&'v Table>, SceneError> {
        match root.get(key) {
            None => Ok(None),
            Some(Value::Table(t)) => Ok(Some(t)),
            Some(other) => Err(self.err(
                &Path_::top(key),
                format!("expected a table [{key}], found {}", other.type_str()),
            )),
        }
    }

    fn array_of_tables<'v>(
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
                        &Path_::item(key, i, ""),
                        format!("expected a table [[{key}]], found {}", other.type_str()),
                    )),
                })
                .collect(),
            Some(other) => Err(self.err(
                &Path_::top(key),
                format!("expected [[{key}]] tables, found {}", other.type_str()),
            )),
        }
    }

    fn scene(&mut self, root: &Table, name: &str) -> Result<Scene, SceneError> {
        self.unknown_keys(
            root,
            TOP_KEYS,
            &Path_ {
                table: None,
                index: None,
                key: None,
            },
        )?;
        let mut scene = Scene::empty(self.string(root, "name", &Path_::top(""))?.unwrap_or(name));
        if let Some(t) = self.subtable(root, "integrator")? {
            let at = Path_::table("integrator");
            self.unknown_keys(
                t,
                &["scheme", "dt", "duration", "record_every", "substeps"],
                &at,
            )?;
            let it = &mut scene.integrator;
            it.scheme = self.choice(t, "scheme", &Scheme::ALL, Scheme::Consistent, &at)?;
            it.dt = self.param(t, Section::Integrator, "dt", &at)?;
            it.duration = self.param(t, Section::Integrator, "duration", &at)?;
            it.record_every = self.param(t, Section::Integrator, "record_every", &at)? as u64;
            it.substeps = self.param(t, Section::Integrator, "substeps", &at)? as u64;
        }
        if let Some(t) = self.subtable(root, "physics")? {
            let at = Path_::table("physics");
            let mut keys = section_keys(Section::Physics);
            keys.push("notch_form");
            self.unknown_keys(t, &keys, &at)?;
            let ph = &mut scene.physics;
            let g = |k| self.param(t, Section::Physics, k, &at);
            ph.d = g("d")?;
            ph.v0 = g("v0")?;
            ph.d_t = g("d_t")?;
            ph.d_r = g("d_r")?;
            ph.link_rate = g("link_rate")?;
            ph.steric_rate = g("steric_rate")?;
            ph.notch_rate = g("notch_rate")?;
            ph.notch_onset = g("notch_onset")?.to_radians();
            ph.align_length = g("align_length")?;
            ph.contact_rate = g("contact_rate")?;
            ph.link_width = g("link_width")?;
            ph.link_iterations = g("link_iterations")? as u64;
            ph.notch_form = self.choice(
                t,
                "notch_form",
                &[
                    ("literal", NotchForm::Literal),
                    ("continuous", NotchForm::Continuous),
                ],
                NotchForm::Continuous,
                &at,
            )?;
        }
        if let Some(t) = self.subtable(root, "paper")? {
            let at = Path_::table("paper");
            self.unknown_keys(t, &section_keys(Section::Paper), &at)?;
            scene.paper.k = self.param(t, Section::Paper, "k", &at)?;
            scene.paper.noise = self.param(t, Section::Paper, "noise", &at)?;
        }
        let d = scene.physics.d;
        for (i, t) in self
            .array_of_tables(root, "linkbot")?
            .into_iter()
            .enumerate()
        {
            let ch = self.linkbot(t, i, d)?;
            scene.linkbots.push(ch);
        }
        for (i, t) in self.array_of_tables(root, "bot")?.into_iter().enumerate() {
            let at = Path_::item("bot", i, "");
            self.unknown_keys(t, &["position", "heading", "jitter"], &at)?;
            let (pos, heading, jitter) = self.placement(t, &at)?;
            let mut b = LinkbotSpec::free_bot(pos[0], pos[1], heading);
            b.jitter = jitter;
            scene.linkbots.push(b);
        }
        for (i, t) in self.array_of_tables(root, "wall")?.into_iter().enumerate() {
            scene.walls.extend(self.wall(t, i)?);
        }
        for (i, t) in self
            .array_of_tables(root, "object")?
            .into_iter()
            .enumerate()
        {
            scene.objects.push(self.object(t, i)?);
        }
        // The barrier must switch off when a joint's windows are aligned, or it never vanishes
        // and flips sign at delta = 0: the onset must stay below every joint's half-width sum.
        for (i, ch) in scene.linkbots.iter().enumerate().filter(|(_, c)| c.n > 1) {
            let limit = if ch.n > 3 {
                ch.theta_c.min(ch.theta_s)
            } else {
                ch.theta_c
            };
            if scene.physics.notch_onset >= limit {
                return Err(self.err(
                    &Path_::key("physics", "notch_onset"),
                    format!(
                        "notch_onset = {} deg must be below the narrowest joint of linkbot {i} ({} deg: min(theta_c, theta_s))",
                        scene.physics.notch_onset.to_degrees(),
                        limit.to_degrees()
                    ),
                ));
            }
        }
        if scene.linkbots.is_empty() {
            return Err(self.err(
                &Path_::top("linkbot"),
                "a scene needs at least one [[linkbot]] or [[bot]]".into(),
            ));
        }
        Ok(scene)
    }

    fn placement(&self, t: &Table, at: &Path_) -> Result<([f64; 2], f64, Jitter), SceneError> {
        let mut p = at.clone();
        p.key = Some("position".into());
        let pos = match t.get("position") {
            Some(v) => self.point(v, &p)?,
            None => [0.0, 0.0],
        };
        let heading = self
            .ranged(t, "heading", 90.0, (-360.0, 360.0), "deg", at)?
            .to_radians();
        let jitter = self.jitter(t, at)?;
        Ok((pos, heading, jitter))
    }

    fn jitter(&self, t: &Table, at: &Path_) -> Result<Jitter, SceneError> {
        let mut jp = at.clone();
        jp.key = Some("jitter".into());
        match t.get("jitter") {
            None => Ok(Jitter::default()),
            Some(Value::Table(j)) => {
                self.unknown_keys(j, &["position", "heading", "shape"], &jp)?;
                Ok(Jitter {
                    position: self.ranged(j, "position", 0.0, (0.0, 100.0), "cm", &jp)?,
                    heading: self
                        .ranged(j, "heading", 0.0, (0.0, 180.0), "deg", &jp)?
                        .to_radians(),
                    shape: self
                        .ranged(j, "shape", 0.0, (0.0, 90.0), "deg", &jp)?
                        .to_radians(),
                })
            }
            Some(other) => Err(self.err(
                &jp,
                format!(
                    "expected a table {{ position, heading, shape }}, found {}",
                    other.type_str()
                ),
            )),
        }
    }

    fn linkbot(&self, t: &Table, i: usize, d: f64) -> Result<LinkbotSpec, SceneError> {
        let at = Path_::item("linkbot", i, "");
        let mut keys = section_keys(Section::Linkbot);
        keys.extend([
            "inverted",
            "position",
            "heading",
            "shape",
            "positions",
            "jitter",
        ]);
        self.unknown_keys(t, &keys, &at)?;
        let g = |k| self.param(t, Section::Linkbot, k, &at);
        let n = g("n")? as usize;
        if n.is_multiple_of(2) {
            return Err(self.err(
                &Path_::item("linkbot", i, "n"),
                format!("n = {n} is even; a V needs an odd number of bots, allowed: odd integers in [3, 31]"),
            ));
        }
        let l = g("l")?;
        if l <= d {
            return Err(self.err(
                &Path_::item("linkbot", i, "l"),
                format!(
                    "l = {l} cm must exceed the bot diameter d = {d} cm (allowed: ({d}, 10] cm)"
                ),
            ));
        }
        let (pos, heading, jitter) = self.placement(t, &at)?;
        let mut shape = self
            .choice(t, "shape", &[("neutral", 0u8), ("straight", 1u8)], 0u8, &at)
            .map(|k| {
                if k == 0 {
                    Shape::Neutral
                } else {
                    Shape::Straight
                }
            })?;
        if let Some(v) = t.get("positions") {
            let p = Path_::item("linkbot", i, "positions");
            if t.get("shape").is_some() {
                return Err(self.err(&p, "give either shape or positions, not both".into()));
            }
            let Value::Array(items) = v else {
                return Err(self.err(
                    &p,
                    format!(
                        "expected a list of {n} points [x, y] in cm, found {}",
                        v.type_str()
                    ),
                ));
            };
            if items.len() != n {
                return Err(self.err(
                    &p,
                    format!(
                        "{} points given, but n = {n}: give one [x, y] per bot",
                        items.len()
                    ),
                ));
            }
            let pts = items
                .iter()
                .map(|q| self.point(q, &p))
                .collect::<Result<Vec<_>, _>>()?;
            if jitter.shape != 0.0 {
                return Err(self.err(
                    &Path_::item("linkbot", i, "jitter"),
                    "shape jitter needs a generated shape (neutral); explicit positions take position and heading jitter only".into(),
                ));
            }
            shape = Shape::Explicit(pts);
        }
        // With explicit positions the chain's reference point is its centre bot.
        let pos = match &shape {
            Shape::Explicit(p) => p[(n - 1) / 2],
            _ => pos,
        };
        let inverted = self.inverted(t, i, n)?;
        Ok(LinkbotSpec {
            n,
            l,
            theta_c: g("theta_c")?.to_radians(),
            theta_s: g("theta_s")?.to_radians(),
            alpha_s: g("alpha_s")?.to_radians(),
            inverted,
            chirality: 1.0,
            x: pos[0],
            y: pos[1],
            heading,
            shape,
            jitter,
        })
    }

    /// `inverted = ["left_end"]`, `["right_end"]`, or link indices `[0, 5]`.
    fn inverted(&self, t: &Table, i: usize, n: usize) -> Result<Vec<usize>, SceneError> {
        let at = Path_::item("linkbot", i, "inverted");
        let Some(v) = t.get("inverted") else {
            return Ok(Vec::new());
        };
        let Value::Array(items) = v else {
            return Err(self.err(
                &at,
                format!("expected a list of links, found {}", v.type_str()),
            ));
        };
        let bad = |what: String| {
            self.err(
                &at,
                format!("{what}; allowed: \"left_end\", \"right_end\" or link indices 0..={} (link j joins bots j and j+1)", n - 2),
            )
        };
        items
            .iter()
            .map(|v| match v {
                Value::String(s) if s == "left_end" => Ok(0),
                Value::String(s) if s == "right_end" => Ok(n - 2),
                Value::Integer(k) if *k >= 0 && (*k as usize) < n - 1 => Ok(*k as usize),
                other => Err(bad(format!("invalid link {}", describe(other)))),
            })
            .collect()
    }

    /// One `[[wall]]` entry. A segment may have a centred `gap` (cm) at `gap_at` (fraction of
    /// its length, default 0.5): it then becomes two segments, so a gap width is one number a
    /// sweep can vary.
    fn wall(&self, t: &Table, i: usize) -> Result<Vec<Wall>, SceneError> {
        let at = Path_::item("wall", i, "");
        self.unknown_keys(t, &["segment", "arc", "gap", "gap_at"], &at)?;
        if t.get("arc").is_some() && (t.get("gap").is_some() || t.get("gap_at").is_some()) {
            return Err(self.err(
                &Path_::item("wall", i, "gap"),
                "gap applies to segment walls only".into(),
            ));
        }
        match (t.get("segment"), t.get("arc")) {
            (Some(Value::Array(ab)), None) if ab.len() == 2 => {
                let p = Path_::item("wall", i, "segment");
                let a = self.point(&ab[0], &p)?;
                let b = self.point(&ab[1], &p)?;
                if a == b {
                    return Err(self.err(&p, "segment has zero length; give two distinct end points".into()));
                }
                let len = linkbots_sim::geometry::dist2(a, b).sqrt();
                let gap = self.ranged(t, "gap", 0.0, (0.0, len), "cm", &at)?;
                let gap_at = self.ranged(t, "gap_at", 0.5, (0.0, 1.0), "-", &at)?;
                if gap == 0.0 {
                    return Ok(vec![Wall::Segment { a, b }]);
                }
                let lerp = |f: f64| [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
                let (f0, f1) = (gap_at - 0.5 * gap / len, gap_at + 0.5 * gap / len);
                if f0 < 0.0 || f1 > 1.0 {
                    return Err(self.err(
                        &Path_::item("wall", i, "gap"),
                        format!("a gap of {gap} cm at gap_at = {gap_at} does not fit inside the {len} cm segment"),
                    ));
                }
                let mut out = Vec::new();
                if f0 > 0.0 {
                    out.push(Wall::Segment { a, b: lerp(f0) });
                }
                if f1 < 1.0 {
                    out.push(Wall::Segment { a: lerp(f1), b });
                }
                Ok(out)
            }
            (None, Some(Value::Table(arc))) => {
                let p = Path_::item("wall", i, "arc");
                self.unknown_keys(arc, &["center", "radius", "start", "sweep"], &p)?;
                let mut cp = p.clone();
                cp.key = Some("center".into());
                let center = match arc.get("center") {
                    Some(v) => self.point(v, &cp)?,
                    None => [0.0, 0.0],
                };
                let radius = self.ranged(arc, "radius", f64::NAN, (1e-3, 1e4), "cm", &p)?;
                if radius.is_nan() {
                    return Err(self.err(&p, "arc needs a radius in cm".into()));
                }
                let start = self.ranged(arc, "start", 0.0, (-360.0, 360.0), "deg", &p)?;
                let sweep = self.ranged(arc, "sweep", 360.0, (1e-6, 360.0), "deg", &p)?;
                Ok(vec![Wall::Arc {
                    center,
                    radius,
                    start: start.to_radians(),
                    sweep: sweep.to_radians(),
                }])
            }
            _ => Err(self.err(
                &at,
                "a wall is either segment = [[x1, y1], [x2, y2]] or arc = { center, radius, start, sweep }".into(),
            )),
        }
    }

    fn object(&self, t: &Table, i: usize) -> Result<ObjectSpec, SceneError> {
        let at = Path_::item("object", i, "");
        self.unknown_keys(
            t,
            &[
                "shape",
                "size",
                "aspect",
                "position",
                "angle",
                "mobility",
                "rot_mobility",
                "jitter",
            ],
            &at,
        )?;
        let kind = self.string(t, "shape", &at)?.unwrap_or("disc").to_string();
        let size = self.ranged(t, "size", 4.0, (0.1, 100.0), "cm", &at)?;
        let aspect = self.ranged(t, "aspect", 0.5, (0.05, 1.0), "-", &at)?;
        let shape = named_shape(&kind, size, aspect).ok_or_else(|| {
            self.err(
                &Path_::item("object", i, "shape"),
                format!(
                    "unknown shape \"{kind}\"; allowed: {}",
                    OBJECT_KINDS.join(", ")
                ),
            )
        })?;
        let mut p = at.clone();
        p.key = Some("position".into());
        let pos = match t.get("position") {
            Some(v) => self.point(v, &p)?,
            None => [0.0, 0.0],
        };
        let angle = self
            .ranged(t, "angle", 0.0, (-360.0, 360.0), "deg", &at)?
            .to_radians();
        let jitter = self.jitter(t, &at)?;
        Ok(ObjectSpec {
            kind,
            shape,
            x: pos[0],
            y: pos[1],
            angle,
            mobility: self.ranged(t, "mobility", 0.5, (0.0, 100.0), "-", &at)?,
            rot_mobility: self.ranged(t, "rot_mobility", 1.0, (0.0, 100.0), "-", &at)?,
            jitter,
        })
    }
}

fn section_keys(section: Section) -> Vec<&'static str> {
    linkbots_sim::params::PARAMS
        .iter()
        .filter(|p| p.section == section)
        .map(|p| p.key)
        .collect()
}

fn describe(v: &Value) -> String {
    match v {
        Value::Array(a) => format!("an array of {} items", a.len()),
        other => other.type_str().to_string(),
    }
}

#[cfg(test)]
mod tests;
