//! The scene crate's error: where in which file a value is wrong ([`SceneError`]), and what is
//! wrong and allowed ([`Problem`]), with the values a message names kept as fields so callers
//! and tests can check them without parsing text.

use linkbots_message::one_line;

/// A problem with a scene file. Display gives `file:line: field: message`, on one line (a key or
/// value quoted from the file shows its control characters escaped).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}{}: {field}: {message}", at_line(*line), file = one_line(.file), field = one_line(.field), message = one_line(.message))]
pub struct SceneError {
    /// The scene file (or `<string>`).
    pub file: String,
    /// 1-based line, when it can be located.
    pub line: Option<usize>,
    /// Dotted field path, e.g. `linkbot[1].theta_c`.
    pub field: String,
    /// What is wrong and what is allowed (its Display is the message). Boxed, so that every
    /// `Result` of the scene readers stays small.
    pub message: Box<Problem>,
}

/// What is wrong with a field, and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Problem {
    /// The file could not be read (the OS's reason).
    #[error("cannot read scene file: {0}")]
    CannotRead(String),
    /// The text is not valid TOML (the parser's message).
    #[error("{0}")]
    Syntax(String),
    /// A bug: a parameter the code asks for has no spec.
    #[error("{0}")]
    Internal(String),
    /// A key this table does not define.
    #[error("unknown field `{key}`; allowed here: {}", allowed.join(", "))]
    UnknownField {
        /// The key.
        key: String,
        /// The keys allowed here.
        allowed: Vec<String>,
    },
    /// A value of the wrong TOML type or shape.
    #[error("expected {expected}, found {found}")]
    WrongType {
        /// What was expected, e.g. `a number`.
        expected: String,
        /// What was found, e.g. `string`.
        found: String,
    },
    /// A number outside its allowed range.
    #[error(
        "{key} = {value}{} is out of range; allowed: {allowed}{}",
        with_unit(unit),
        with_unit(unit)
    )]
    OutOfRange {
        /// The key.
        key: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range, e.g. `(0, 0.1]`.
        allowed: String,
        /// The unit printed after numbers (empty for none).
        unit: &'static str,
    },
    /// A command-line value outside its allowed range.
    #[error("{value} {unit} is out of range; allowed: {allowed} {unit}")]
    FlagOutOfRange {
        /// The value given.
        value: f64,
        /// The allowed range.
        allowed: String,
        /// The unit.
        unit: &'static str,
    },
    /// A string value that is not one of the choices.
    #[error("unknown value \"{value}\"; allowed: {}", allowed.join(", "))]
    UnknownValue {
        /// The value given.
        value: String,
        /// The choices.
        allowed: Vec<String>,
    },
    /// An `[[object]]` shape that is not one of the known kinds.
    #[error("unknown shape \"{shape}\"; allowed: {}", allowed.join(", "))]
    UnknownShape {
        /// The shape given.
        shape: String,
        /// The known kinds.
        allowed: Vec<String>,
    },
    /// A point coordinate outside [-1e4, 1e4] cm.
    #[error("coordinate {value} cm outside [-1e4, 1e4] cm")]
    CoordinateOutOfRange {
        /// The coordinate (cm).
        value: f64,
    },
    /// The time step is at or above the scene's stability limit.
    #[error(
        "dt = {dt} s is above the stability limit of this scene's stiffest effect ({effect}): dt must be below {dt_max:.4e} s"
    )]
    AboveStabilityLimit {
        /// The time step (s).
        dt: f64,
        /// The stiffest effect, which sets the limit.
        effect: &'static str,
        /// The limit (s): dt must be below it.
        dt_max: f64,
    },
    /// Bots, links, walls or objects overlap in the initial configuration (without jitter).
    #[error("initial bots overlap: {detail}")]
    InitialOverlap {
        /// The chain (in the engine's chain order) of the first overlapping bot or link.
        chain: usize,
        /// The engine's description of the overlap.
        detail: String,
    },
    /// `notch_onset` is not below a chain's narrowest joint, so the barrier never vanishes.
    #[error(
        "notch_onset = {onset_deg} deg must be below the narrowest joint of linkbot {chain} ({limit_deg} deg: min(theta_c, theta_s))"
    )]
    NotchOnsetTooWide {
        /// The onset (degrees).
        onset_deg: f64,
        /// The `[[linkbot]]` chain index.
        chain: usize,
        /// The narrowest joint of that chain (degrees).
        limit_deg: f64,
    },
    /// No `[[linkbot]]` and no `[[bot]]`.
    #[error("a scene needs at least one [[linkbot]] or [[bot]]")]
    NoBots,
    /// A chain with an even number of bots (a V needs a centre bot).
    #[error("n = {n} is even; a V needs an odd number of bots, allowed: odd integers in [3, 31]")]
    EvenChain {
        /// The bot count given.
        n: usize,
    },
    /// A link no longer than the bot diameter.
    #[error("l = {l} cm must exceed the bot diameter d = {d} cm (allowed: ({d}, 10] cm)")]
    LinkTooShort {
        /// The link length (cm).
        l: f64,
        /// The bot diameter (cm).
        d: f64,
    },
    /// Both `shape` and `positions` are given.
    #[error("give either shape or positions, not both")]
    ShapeAndPositions,
    /// `positions` does not give one point per bot.
    #[error("{given} points given, but n = {n}: give one [x, y] per bot")]
    PositionCount {
        /// Points given.
        given: usize,
        /// Bots in the chain.
        n: usize,
    },
    /// Shape jitter with explicit positions (it needs a generated shape).
    #[error(
        "shape jitter needs a generated shape (neutral); explicit positions take position and heading jitter only"
    )]
    ShapeJitterWithPositions,
    /// An `inverted` entry that names no link.
    #[error(
        "invalid link {given}; allowed: \"left_end\", \"right_end\" or link indices 0..={max} (link j joins bots j and j+1)"
    )]
    InvalidLink {
        /// What was given, described.
        given: String,
        /// The largest link index of the chain.
        max: usize,
    },
    /// `gap` or `gap_at` on an arc wall.
    #[error("gap applies to segment walls only")]
    GapOnArc,
    /// A segment wall whose end points coincide.
    #[error("segment has zero length; give two distinct end points")]
    ZeroLengthSegment,
    /// A gap that does not fit inside its segment at `gap_at`.
    #[error("a gap of {gap} cm at gap_at = {gap_at} does not fit inside the {len} cm segment")]
    GapDoesNotFit {
        /// The gap width (cm).
        gap: f64,
        /// Where it is centred (fraction of the length).
        gap_at: f64,
        /// The segment's length (cm).
        len: f64,
    },
    /// An arc wall without a radius.
    #[error("arc needs a radius in cm")]
    ArcWithoutRadius,
    /// A wall that is neither a segment nor an arc.
    #[error(
        "a wall is either segment = [[x1, y1], [x2, y2]] or arc = {{ center, radius, start, sweep }}"
    )]
    NotAWall,
}

/// `:LINE` after the file name, when the line is known.
fn at_line(line: Option<usize>) -> String {
    line.map(|l| format!(":{l}")).unwrap_or_default()
}

/// A unit printed after a number (` cm`), or nothing for a unitless value.
fn with_unit(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}
