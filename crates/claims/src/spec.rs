//! The claims file (`pipelines/claims.toml`): what each claim says, read and checked into a
//! [`Statement`] before any table is opened, so a typo fails before an evaluation.

use crate::condition::Condition;
use crate::error::Error;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A table name or several (pooled).
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
enum Names {
    One(String),
    Many(Vec<String>),
}

impl Names {
    fn list(&self) -> Vec<String> {
        match self {
            Names::One(s) => vec![s.clone()],
            Names::Many(v) => v.clone(),
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    alpha: f64,
    #[serde(rename = "claim")]
    claims: Vec<RawClaim>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSide {
    table: Names,
    #[serde(default)]
    select: toml::Table,
    among: Option<Vec<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStatistic {
    msd_exponent: Option<[f64; 2]>,
    msd_speed: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawClaim {
    id: String,
    quote: String,
    panel: String,
    figure: String,
    why: String,
    family: Option<String>,
    kind: String,
    #[serde(alias = "tables")]
    table: Option<Names>,
    select: Option<toml::Table>,
    event: Option<Vec<String>>,
    events: Option<Vec<Vec<String>>>,
    among: Option<Vec<String>>,
    above: Option<f64>,
    below: Option<f64>,
    combine: Option<String>,
    a: Option<RawSide>,
    b: Option<RawSide>,
    value: Option<String>,
    scores: Option<BTreeMap<String, f64>>,
    mode: Option<String>,
    margin: Option<f64>,
    relative_margin: Option<bool>,
    step_margin: Option<f64>,
    effect: Option<f64>,
    along: Option<String>,
    direction: Option<String>,
    across: Option<String>,
    reference: Option<toml::Value>,
    by: Option<String>,
    statistic: Option<RawStatistic>,
    range: Option<[f64; 2]>,
}

/// The claims file, checked.
#[derive(Debug, Clone)]
pub struct Spec {
    /// The file it was read from.
    pub path: PathBuf,
    /// Family-wise error rate of each verdict.
    pub alpha: f64,
    /// The claims in file order.
    pub claims: Vec<Claim>,
}

/// One claim: the paper's words and the statement that tests them.
#[derive(Debug, Clone)]
pub struct Claim {
    /// Unique id.
    pub id: String,
    /// The paper's words.
    pub quote: String,
    /// Where the paper says it.
    pub panel: String,
    /// The linkbots figure that shows it (`reports/figures/<figure>.png`).
    pub figure: String,
    /// How the threshold or margin reads the paper's words.
    pub why: String,
    /// When and why it was registered, for the report's separate counts.
    pub family: Family,
    /// The statement.
    pub statement: Statement,
}

/// When a claim entered the file: the headline counts each family on its own, so checks added
/// after contradictions were seen and restatements of weak readings do not mix with the first
/// registration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Family {
    /// Registered before the first 1000-seed evaluation (6a6a7dc).
    Registered,
    /// A pre-registered test of an explanation of a contradiction, added after the
    /// contradiction was seen (`family = "check"`).
    Check,
    /// A registered claim restated at the strength of the paper's words, or an outcome the
    /// paper states that had no claim (`family = "restated"`).
    Restated,
}

impl Family {
    /// Every family, in report order.
    pub const ALL: [Family; 3] = [Family::Registered, Family::Check, Family::Restated];

    /// The word in the file and the report.
    pub fn word(self) -> &'static str {
        match self {
            Family::Registered => "registered",
            Family::Check => "check",
            Family::Restated => "restated",
        }
    }
}

/// Points of one or more tables: `select` matches points.csv columns; `among` filters runs.
#[derive(Debug, Clone)]
pub struct Selection {
    /// Table names (directories under the tables root), pooled.
    pub tables: Vec<String>,
    /// points.csv column = allowed values (numbers compare to 1e-9 relative).
    pub select: Vec<(String, Vec<toml::Value>)>,
    /// Run-level conditions every counted run meets (default `status == 0`).
    pub among: Vec<Condition>,
}

/// What is measured on a selection's runs.
#[derive(Debug, Clone)]
pub enum Measure {
    /// The fraction of runs meeting every condition.
    Event(Vec<Condition>),
    /// The mean of a runs.csv column (numbers, or text mapped by `scores`).
    Value {
        /// The column.
        column: String,
        /// Text value -> score; `None` for a numeric column.
        scores: Option<BTreeMap<String, f64>>,
    },
}

/// How a probability claim over several points combines them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Combine {
    /// One probability over all the points' runs.
    Pooled,
    /// Every point on its own (intersection-union: the largest p-value).
    Each,
    /// At least one point (Bonferroni over the points).
    Any,
}

/// Where a range claim's estimate comes from (`msd.csv`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RangeStatistic {
    /// ln(MSD(t2) / MSD(t1)) / ln(t2 / t1).
    MsdExponent(f64, f64),
    /// sqrt(MSD(t)) / t.
    MsdSpeed(f64),
}

/// A claim's statistical statement, by kind.
#[derive(Debug, Clone)]
pub enum Statement {
    /// P(event) above (`true`) or below a threshold.
    Probability {
        /// The runs.
        sel: Selection,
        /// The event.
        event: Vec<Condition>,
        /// The threshold.
        threshold: f64,
        /// Above (`true`) or below.
        above: bool,
        /// How several points combine.
        combine: Combine,
    },
    /// measure(a) > measure(b) + margin.
    Ordering {
        /// The condition claimed larger.
        a: Selection,
        /// The other.
        b: Selection,
        /// What is compared.
        measure: Measure,
        /// The difference claimed at least.
        margin: f64,
    },
    /// The measure rises (`increasing`) or falls along a points.csv column.
    Trend {
        /// The runs.
        sel: Selection,
        /// The swept column.
        along: String,
        /// What trends: run-level (Jonckheere) or a shape mode's amplitude (weighted slope).
        measure: TrendMeasure,
        /// Rising or falling.
        increasing: bool,
    },
    /// The measure moves one way along a points.csv column at every step and by at least
    /// `effect` from the first level to the last: no adjacent step goes the other way by more
    /// than `step_margin` (an intersection-union test over the steps and the total).
    Monotone {
        /// The runs.
        sel: Selection,
        /// The swept column.
        along: String,
        /// What moves.
        measure: Measure,
        /// Rising or falling.
        increasing: bool,
        /// The largest step the other way that still counts as monotone.
        step_margin: f64,
        /// The smallest change from the first level to the last that counts as the effect.
        effect: f64,
    },
    /// Every level of `across` within `margin` of the reference level (per `by` level).
    Equivalence {
        /// The runs.
        sel: Selection,
        /// The column whose levels are compared.
        across: String,
        /// The reference level.
        reference: toml::Value,
        /// Compare within each level of this column.
        by: Option<String>,
        /// The measures, each compared.
        measures: Vec<Measure>,
        /// The equivalence margin (probability or the value's unit; with `relative`, a
        /// fraction of the reference level's estimate).
        margin: f64,
        /// Whether `margin` is relative to the reference level's estimate ("independent of"
        /// read as "within a fraction of", whatever the level's size).
        relative: bool,
    },
    /// An estimate from the MSD table inside [lo, hi].
    Range {
        /// The point.
        sel: Selection,
        /// The estimate.
        statistic: RangeStatistic,
        /// Bounds.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },
}

/// A trend's measure.
#[derive(Debug, Clone)]
pub enum TrendMeasure {
    /// Run-level values.
    Runs(Measure),
    /// shape_modes.csv `per_run_amplitude_cm` of the mode of this kind (`flapping`, ...).
    Mode(String),
}

/// Reads and checks a claims file.
pub fn load(path: &Path) -> Result<Spec, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse(&text, path)
}

/// A TOML error of `text` as one line, `line L: message` (the parser's own `Display` quotes the
/// line with a caret under it, over several lines). Also the design goals' reader's.
pub fn syntax_message(text: &str, e: &toml::de::Error) -> String {
    let line = linkbots_message::line_at(text, e.span().map_or(0, |s| s.start));
    format!("line {line}: {}", e.message().replace('\n', " "))
}

/// Parses and checks claims text (`path` names errors).
pub fn parse(text: &str, path: &Path) -> Result<Spec, Error> {
    let file: File = toml::from_str(text).map_err(|e| Error::Syntax {
        path: path.to_path_buf(),
        message: syntax_message(text, &e),
    })?;
    if !(file.alpha > 0.0 && file.alpha < 0.5) {
        return Err(Error::Syntax {
            path: path.to_path_buf(),
            message: format!("alpha = {}: must be in (0, 0.5)", file.alpha),
        });
    }
    let mut claims = Vec::new();
    for raw in file.claims {
        if claims.iter().any(|c: &Claim| c.id == raw.id) {
            return Err(bad(
                path,
                &raw.id,
                "id",
                "appears twice; ids must be unique",
            ));
        }
        let statement = statement(&raw, path)?;
        let family = match raw.family.as_deref() {
            None | Some("registered") => Family::Registered,
            Some("check") => Family::Check,
            Some("restated") => Family::Restated,
            Some(other) => {
                return Err(bad(
                    path,
                    &raw.id,
                    "family",
                    &format!("\"{other}\": allowed registered, check, restated"),
                ));
            }
        };
        claims.push(Claim {
            id: raw.id,
            quote: raw.quote,
            panel: raw.panel,
            figure: raw.figure,
            why: raw.why,
            family,
            statement,
        });
    }
    for c in &claims {
        check_columns(c, text, path)?;
    }
    Ok(Spec {
        path: path.to_path_buf(),
        alpha: file.alpha,
        claims,
    })
}

/// Every column a claim names, against the analysis tables' schema: `select`, `along`,
/// `across` and `by` name points.csv columns, conditions and `value` runs.csv columns. A
/// renamed or mistyped column fails here, when the file is loaded, not when a table is read.
fn check_columns(c: &Claim, text: &str, path: &Path) -> Result<(), Error> {
    use linkbots_tables::schema::{POINTS, RUNS};
    let mut sels: Vec<&Selection> = Vec::new();
    let mut measures: Vec<&Measure> = Vec::new();
    // (field, column) of points.csv and of runs.csv.
    let mut points: Vec<(&str, &str)> = Vec::new();
    let mut runs: Vec<(&str, &str)> = Vec::new();
    match &c.statement {
        Statement::Probability { sel, event, .. } => {
            sels.push(sel);
            runs.extend(event.iter().map(|k| ("event", k.column.as_str())));
        }
        Statement::Ordering { a, b, measure, .. } => {
            sels.extend([a, b]);
            measures.push(measure);
        }
        Statement::Trend {
            sel,
            along,
            measure,
            ..
        } => {
            sels.push(sel);
            points.push(("along", along));
            if let TrendMeasure::Runs(m) = measure {
                measures.push(m);
            }
        }
        Statement::Monotone {
            sel,
            along,
            measure,
            ..
        } => {
            sels.push(sel);
            points.push(("along", along));
            measures.push(measure);
        }
        Statement::Equivalence {
            sel,
            across,
            by,
            measures: ms,
            ..
        } => {
            sels.push(sel);
            points.push(("across", across));
            points.extend(by.as_deref().map(|b| ("by", b)));
            measures.extend(ms);
        }
        Statement::Range { sel, .. } => sels.push(sel),
    }
    for s in sels {
        points.extend(s.select.iter().map(|(k, _)| ("select", k.as_str())));
        runs.extend(s.among.iter().map(|k| ("among", k.column.as_str())));
    }
    for m in measures {
        match m {
            Measure::Event(e) => runs.extend(e.iter().map(|k| ("event", k.column.as_str()))),
            Measure::Value { column, .. } => runs.push(("value", column)),
        }
    }
    let uses = points
        .into_iter()
        .map(|u| (&POINTS, u))
        .chain(runs.into_iter().map(|u| (&RUNS, u)));
    for (table, (field, column)) in uses {
        table.check(column).map_err(|problem| Error::Column {
            path: path.to_path_buf(),
            line: id_line(text, &c.id),
            id: c.id.clone(),
            field: field.to_string(),
            problem,
        })?;
    }
    Ok(())
}

/// The 1-based line of `id = "ID"` in a claims or goal file (0 when it cannot be found).
pub fn id_line(text: &str, id: &str) -> usize {
    text.lines()
        .position(|l| {
            let l = l.trim_start();
            l.strip_prefix("id")
                .map(str::trim_start)
                .and_then(|r| r.strip_prefix('='))
                .map(str::trim)
                .is_some_and(|v| v.trim_matches('"') == id)
        })
        .map_or(0, |i| i + 1)
}

fn bad(path: &Path, id: &str, field: &str, problem: &str) -> Error {
    Error::Claim {
        path: path.to_path_buf(),
        id: id.to_string(),
        field: field.to_string(),
        problem: problem.to_string(),
    }
}

fn conditions(
    list: &[String],
    path: &Path,
    id: &str,
    field: &str,
) -> Result<Vec<Condition>, Error> {
    list.iter()
        .map(|s| Condition::parse(s).map_err(|p| bad(path, id, field, &p)))
        .collect()
}

fn selection(
    tables: Option<&Names>,
    select: Option<&toml::Table>,
    among: Option<&Vec<String>>,
    path: &Path,
    id: &str,
) -> Result<Selection, Error> {
    let tables = tables.map(Names::list).ok_or_else(|| {
        bad(
            path,
            id,
            "table",
            "missing: name the table(s) under reports/tables",
        )
    })?;
    if tables.is_empty() {
        return Err(bad(
            path,
            id,
            "table",
            "an empty list; name at least one table",
        ));
    }
    let select = select
        .map(|t| {
            t.iter()
                .map(|(k, v)| match v {
                    toml::Value::Array(a) => (k.clone(), a.clone()),
                    other => (k.clone(), vec![other.clone()]),
                })
                .collect()
        })
        .unwrap_or_default();
    let among = match among {
        Some(a) => conditions(a, path, id, "among")?,
        None => vec![Condition::parse("status == 0").map_err(|p| bad(path, id, "among", &p))?],
    };
    Ok(Selection {
        tables,
        select,
        among,
    })
}

fn measure(raw: &RawClaim, path: &Path) -> Result<Measure, Error> {
    let id = &raw.id;
    match (&raw.event, &raw.value) {
        (Some(e), None) => Ok(Measure::Event(conditions(e, path, id, "event")?)),
        (None, Some(v)) => Ok(Measure::Value {
            column: v.clone(),
            scores: raw.scores.clone(),
        }),
        _ => Err(bad(
            path,
            id,
            "event",
            "give exactly one of `event` (a list of conditions) or `value` (a runs.csv column)",
        )),
    }
}

fn statement(raw: &RawClaim, path: &Path) -> Result<Statement, Error> {
    let id = &raw.id;
    let sel = || {
        selection(
            raw.table.as_ref(),
            raw.select.as_ref(),
            raw.among.as_ref(),
            path,
            id,
        )
    };
    let direction = || match raw.direction.as_deref() {
        Some("increasing") => Ok(true),
        Some("decreasing") => Ok(false),
        _ => Err(bad(
            path,
            id,
            "direction",
            "must be \"increasing\" or \"decreasing\"",
        )),
    };
    match raw.kind.as_str() {
        "probability" => {
            let event = raw
                .event
                .as_ref()
                .ok_or_else(|| bad(path, id, "event", "missing: a list of run conditions"))?;
            let (threshold, above) = match (raw.above, raw.below) {
                (Some(t), None) => (t, true),
                (None, Some(t)) => (t, false),
                _ => {
                    return Err(bad(
                        path,
                        id,
                        "above",
                        "give exactly one of `above` or `below`",
                    ));
                }
            };
            if !(threshold > 0.0 && threshold < 1.0) {
                return Err(bad(
                    path,
                    id,
                    "above/below",
                    "the threshold must be in (0, 1)",
                ));
            }
            let combine = match raw.combine.as_deref() {
                None | Some("pooled") => Combine::Pooled,
                Some("each") => Combine::Each,
                Some("any") => Combine::Any,
                Some(_) => return Err(bad(path, id, "combine", "must be pooled, each or any")),
            };
            Ok(Statement::Probability {
                sel: sel()?,
                event: conditions(event, path, id, "event")?,
                threshold,
                above,
                combine,
            })
        }
        "ordering" => {
            let side = |s: Option<&RawSide>, name: &str| {
                let s =
                    s.ok_or_else(|| bad(path, id, name, "missing: {table, select, [among]}"))?;
                selection(Some(&s.table), Some(&s.select), s.among.as_ref(), path, id)
            };
            Ok(Statement::Ordering {
                a: side(raw.a.as_ref(), "a")?,
                b: side(raw.b.as_ref(), "b")?,
                measure: measure(raw, path)?,
                margin: raw.margin.unwrap_or(0.0),
            })
        }
        "trend" => {
            let along = raw
                .along
                .clone()
                .ok_or_else(|| bad(path, id, "along", "missing: the points.csv column swept"))?;
            let measure = match &raw.mode {
                Some(m) => TrendMeasure::Mode(m.clone()),
                None => TrendMeasure::Runs(measure(raw, path)?),
            };
            Ok(Statement::Trend {
                sel: sel()?,
                along,
                measure,
                increasing: direction()?,
            })
        }
        "monotone" => Ok(Statement::Monotone {
            sel: sel()?,
            along: raw
                .along
                .clone()
                .ok_or_else(|| bad(path, id, "along", "missing: the points.csv column swept"))?,
            measure: measure(raw, path)?,
            increasing: direction()?,
            step_margin: raw
                .step_margin
                .filter(|m| m.is_finite() && *m >= 0.0)
                .ok_or_else(|| bad(path, id, "step_margin", "missing or negative"))?,
            effect: raw
                .effect
                .filter(|m| m.is_finite() && *m > 0.0)
                .ok_or_else(|| bad(path, id, "effect", "missing or not positive"))?,
        }),
        "equivalence" => {
            let margin = raw
                .margin
                .filter(|m| *m > 0.0)
                .ok_or_else(|| bad(path, id, "margin", "missing or not positive"))?;
            let measures = match &raw.events {
                Some(list) => list
                    .iter()
                    .map(|e| conditions(e, path, id, "events").map(Measure::Event))
                    .collect::<Result<Vec<_>, _>>()?,
                None => vec![measure(raw, path)?],
            };
            Ok(Statement::Equivalence {
                sel: sel()?,
                across: raw
                    .across
                    .clone()
                    .ok_or_else(|| bad(path, id, "across", "missing: the points.csv column"))?,
                reference: raw
                    .reference
                    .clone()
                    .ok_or_else(|| bad(path, id, "reference", "missing: the reference level"))?,
                by: raw.by.clone(),
                measures,
                margin,
                relative: raw.relative_margin.unwrap_or(false),
            })
        }
        "range" => {
            let st = raw
                .statistic
                .as_ref()
                .ok_or_else(|| bad(path, id, "statistic", "missing"))?;
            let statistic = match (st.msd_exponent, st.msd_speed) {
                (Some([t1, t2]), None) if t1 > 0.0 && t2 > t1 => {
                    RangeStatistic::MsdExponent(t1, t2)
                }
                (None, Some(t)) if t > 0.0 => RangeStatistic::MsdSpeed(t),
                _ => {
                    return Err(bad(
                        path,
                        id,
                        "statistic",
                        "give msd_exponent = [t1, t2] with 0 < t1 < t2, or msd_speed = t > 0 (lags in s)",
                    ));
                }
            };
            let [lo, hi] = raw
                .range
                .filter(|[lo, hi]| lo < hi)
                .ok_or_else(|| bad(path, id, "range", "missing or not [lo, hi] with lo < hi"))?;
            Ok(Statement::Range {
                sel: sel()?,
                statistic,
                lo,
                hi,
            })
        }
        other => Err(bad(
            path,
            id,
            "kind",
            &format!(
                "\"{other}\" is not one of probability, ordering, trend, monotone, equivalence, range"
            ),
        )),
    }
}
