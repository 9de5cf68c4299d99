//! Every column of every analysis table, defined once: its name, type, unit and meaning.
//!
//! The tables (`runs`, `points`, `msd`, `survival`, `shape_modes`, `phase`) are what the
//! figures, the claims and the design goals read. Their readers check the names they use
//! against this schema when they are loaded (a claims file or a goal naming a column no table
//! has fails at load, with the file, the line and the known columns; a figure asking for an
//! unknown column fails when it is built), `docs/analysis.md`'s "Tables" section is generated
//! from it ([`markdown`], `linkbots columns --markdown`) and checked against it by a test, and
//! `tests/schema.rs` checks that every column of every committed table is here with its type,
//! and every column here is in some committed table.
//!
//! Besides fixed names, a table has families of columns ([`Family`]): the swept and fixed
//! scene parameters of the `points` table (`linkbot0.theta_c`, `wall.0.gap`, ...), and the
//! per-chain copies of run outcomes (`passage_time_s_chain1`).

/// What a column holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// 64-bit integers (counts, indices, flags).
    Int,
    /// 64-bit floats; null where not applicable.
    Float,
    /// Text (class names, file names).
    Text,
    /// A scene parameter: a number, or the TOML text of a string or list.
    Param,
}

impl Kind {
    /// The word the docs use.
    pub fn word(self) -> &'static str {
        match self {
            Kind::Int => "int",
            Kind::Float => "float",
            Kind::Text => "text",
            Kind::Param => "number or text",
        }
    }
}

/// One column.
#[derive(Clone, Copy, Debug)]
pub struct Column {
    /// Its name in the CSV header and the Parquet schema.
    pub name: &'static str,
    /// What it holds.
    pub kind: Kind,
    /// Unit (`-` for none).
    pub unit: &'static str,
    /// What it means.
    pub meaning: &'static str,
}

/// A family of columns named by a rule.
#[derive(Clone, Copy, Debug)]
pub enum Family {
    /// A scene parameter, under its dotted path: `linkbot<i>.<key>` for chain i, the path of
    /// any other key (`physics.v0`, `integrator.dt`, `wall.0.gap`, `object.0.shape`).
    Param,
    /// `<base>_chain<c>` for chain c >= 1 of a scene with several chains, where `<base>` is one
    /// of the given columns of the same table.
    PerChain(&'static [&'static str]),
}

impl Family {
    fn matches(&self, name: &str) -> bool {
        match self {
            Family::Param => is_param(name),
            Family::PerChain(bases) => name.rsplit_once("_chain").is_some_and(|(b, c)| {
                bases.contains(&b)
                    && !c.is_empty()
                    && c.bytes().all(|x| x.is_ascii_digit())
                    && c != "0"
            }),
        }
    }

    /// The family in words (for the docs and `linkbots columns`).
    pub fn describe(&self) -> String {
        match self {
            Family::Param => "scene parameters: `linkbot<i>.<key>` for chain i (e.g. `linkbot0.theta_c`, deg), the dotted path of any other key (`physics.v0`, `integrator.dt`, `wall.0.gap`, `object.0.shape`); numbers in interface units, strings and lists as their TOML text; null where a point does not set the key".into(),
            Family::PerChain(bases) => format!(
                "`<column>_chain<c>`: the same outcome for chain c >= 1 of a scene with several chains, for {}",
                bases.iter().map(|b| format!("`{b}`")).collect::<Vec<_>>().join(", ")
            ),
        }
    }
}

/// Whether `name` is a scene parameter column ([`Family::Param`]).
fn is_param(name: &str) -> bool {
    let Some((head, rest)) = name.split_once('.') else {
        return false;
    };
    if rest.is_empty() {
        return false;
    }
    let chain = head
        .strip_prefix("linkbot")
        .is_some_and(|i| !i.is_empty() && i.bytes().all(|b| b.is_ascii_digit()));
    chain || ["integrator", "physics", "paper", "bot", "wall", "object"].contains(&head)
}

/// One table.
#[derive(Clone, Copy, Debug)]
pub struct Table {
    /// File stem (`runs` -> `runs.csv`, `runs.parquet`).
    pub name: &'static str,
    /// What one row is.
    pub row: &'static str,
    /// Its fixed columns, in the order the docs list them.
    pub columns: &'static [Column],
    /// Its families of columns.
    pub families: &'static [Family],
}

impl Table {
    /// The column named `name`: a fixed one, or `None` for a family member or an unknown name.
    pub fn column(&self, name: &str) -> Option<&'static Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    /// Whether the table can have a column named `name`.
    pub fn knows(&self, name: &str) -> bool {
        self.column(name).is_some() || self.families.iter().any(|f| f.matches(name))
    }

    /// The kind of column `name` (a family's: `Param` for parameters, the base's for a
    /// per-chain copy).
    pub fn kind(&self, name: &str) -> Option<Kind> {
        if let Some(c) = self.column(name) {
            return Some(c.kind);
        }
        self.families
            .iter()
            .find(|f| f.matches(name))
            .map(|f| match f {
                Family::Param => Kind::Param,
                Family::PerChain(_) => name
                    .rsplit_once("_chain")
                    .and_then(|(b, _)| self.column(b))
                    .map_or(Kind::Float, |c| c.kind),
            })
    }

    /// The fixed names and the families' forms, for an error message.
    pub fn known(&self) -> String {
        let mut v: Vec<String> = self.columns.iter().map(|c| c.name.to_string()).collect();
        for f in self.families {
            v.push(match f {
                Family::Param => "linkbot<i>.<key> and other scene parameter paths".into(),
                Family::PerChain(_) => "<column>_chain<c>".into(),
            });
        }
        v.join(", ")
    }

    /// `Err` naming the table, the column and the known ones when the table has no `name`.
    pub fn check(&self, name: &str) -> Result<(), String> {
        if self.knows(name) {
            Ok(())
        } else {
            Err(format!(
                "no column \"{name}\" in {}.csv (known: {})",
                self.name,
                self.known()
            ))
        }
    }
}

const fn col(name: &'static str, kind: Kind, unit: &'static str, meaning: &'static str) -> Column {
    Column {
        name,
        kind,
        unit,
        meaning,
    }
}

use Kind::{Float, Int, Text};

/// `runs`: one row per run.
pub const RUNS: Table = Table {
    name: "runs",
    row: "one run (a seed of a point)",
    columns: &[
        col("point", Int, "-", "point index in the sweep"),
        col(
            "seed_index",
            Int,
            "-",
            "seed index within the point (0-based)",
        ),
        col(
            "status",
            Int,
            "-",
            "0 ok; otherwise the run failed (non-finite state, or no initial condition)",
        ),
        col(
            "v_angle_end_deg",
            Float,
            "deg",
            "V angle of chain 0 at the centre bot at the last valid frame; null below three bots",
        ),
        col(
            "gait",
            Text,
            "-",
            "translation, oscillation, stationary or unclassified (`docs/analysis.md`, Gaits)",
        ),
        col(
            "drift_speed",
            Float,
            "cm/s",
            "mean speed along the wall, signed",
        ),
        col("mean_speed", Float, "cm/s", "mean |v| of the centre bot"),
        col(
            "reversals",
            Int,
            "-",
            "reversals of the smoothed along-wall velocity",
        ),
        col("osc_period_s", Float, "s", "oscillation period"),
        col("osc_amplitude_cm", Float, "cm", "oscillation amplitude"),
        col(
            "gait_range_cm",
            Float,
            "cm",
            "width of the band the smoothed along-wall position stayed in",
        ),
        col(
            "gait_window_s",
            Float,
            "s",
            "the window the gait was classified on",
        ),
        col(
            "boundary_time_s",
            Float,
            "s",
            "first time the chain reached the scene's boundary; null = never",
        ),
        col(
            "passage_time_s",
            Float,
            "s",
            "time chain 0 was wholly through the walls; null = never",
        ),
        col(
            "leave_time_s",
            Float,
            "s",
            "time from first touch to leaving a curved surface; null = never",
        ),
        col(
            "arc_length_cm",
            Float,
            "cm",
            "arc length travelled along the surface before leaving it",
        ),
        col("channel_speed", Float, "cm/s", "speed along a channel"),
        col(
            "ended_through",
            Int,
            "-",
            "1 when at the end every bot of chain 0 is past the barrier, 0 when not, -1 without a barrier",
        ),
        col(
            "gap_outcome",
            Text,
            "-",
            "end state at a gap: passed, blocked, ...",
        ),
        col(
            "gap_offset_cm",
            Float,
            "cm",
            "the chain's offset from the gap's centre line at the end",
        ),
        col(
            "gap_aligned",
            Float,
            "-",
            "alignment of the chain with the gap at the end",
        ),
        col(
            "two_chain_outcome",
            Text,
            "-",
            "end state of two link-bots at a gap",
        ),
        col(
            "barrier_outcome",
            Text,
            "-",
            "at walls without a gap: passed, trapped, moving or unclassified",
        ),
        col(
            "transport",
            Text,
            "-",
            "transport class: push, pull, pass, wrap, enclosure or none",
        ),
        col(
            "object_displacement_cm",
            Float,
            "cm",
            "object displacement over the run",
        ),
        col(
            "object_net_displacement_cm",
            Float,
            "cm",
            "object net displacement (start to end)",
        ),
        col("object_path_cm", Float, "cm", "object path length"),
        col(
            "object_held_fraction",
            Float,
            "-",
            "fraction of the run the object was held by the chain",
        ),
        col(
            "object_first_contact_s",
            Float,
            "s",
            "first contact of the chain with the object; null = never",
        ),
    ],
    families: &[Family::PerChain(&["passage_time_s", "ended_through"])],
};

/// `points`: one row per sweep point.
pub const POINTS: Table = Table {
    name: "points",
    row: "one point of the sweep",
    columns: &[
        col("point", Int, "-", "point index in the sweep"),
        col(
            "file",
            Text,
            "-",
            "the point file's name in the ensemble directory (`point-0000.h5`)",
        ),
        col(
            "point_name",
            Text,
            "-",
            "the sweep's `name` of a `[[point]]`; empty if none",
        ),
        col("runs", Int, "-", "runs of the point"),
        col("ok_runs", Int, "-", "runs with status 0"),
        col("failed_runs", Int, "-", "runs that failed"),
        col("duration_s", Float, "s", "simulated time per run"),
        col("frame_dt_s", Float, "s", "time between recorded frames"),
        col(
            "fit_d_t",
            Float,
            "cm^2/s",
            "active Brownian fit of the MSD: translational diffusion (free scenes only)",
        ),
        col("fit_d_t_se", Float, "cm^2/s", "its bootstrap SE over runs"),
        col("fit_d_r", Float, "rad^2/s", "fit: rotational diffusion"),
        col("fit_d_r_se", Float, "rad^2/s", "its bootstrap SE"),
        col("fit_v0", Float, "cm/s", "fit: self-propulsion speed"),
        col("fit_v0_se", Float, "cm/s", "its bootstrap SE"),
        col("gait_classified", Int, "-", "runs with a gait"),
        col("gait_unclassified", Int, "-", "runs without one"),
        col("n_translation", Int, "-", "runs translating"),
        col(
            "p_translation",
            Float,
            "-",
            "their fraction of the classified runs",
        ),
        col("p_translation_lo", Float, "-", "Wilson 95 % lower bound"),
        col("p_translation_hi", Float, "-", "Wilson 95 % upper bound"),
        col("n_oscillation", Int, "-", "runs oscillating"),
        col("p_oscillation", Float, "-", "their fraction"),
        col("p_oscillation_lo", Float, "-", "Wilson lower bound"),
        col("p_oscillation_hi", Float, "-", "Wilson upper bound"),
        col("n_stationary", Int, "-", "runs stationary"),
        col("p_stationary", Float, "-", "their fraction"),
        col("p_stationary_lo", Float, "-", "Wilson lower bound"),
        col("p_stationary_hi", Float, "-", "Wilson upper bound"),
        col(
            "translation_speed",
            Float,
            "cm/s",
            "mean drift speed of the translating runs",
        ),
        col("translation_speed_se", Float, "cm/s", "its SE"),
        col("mean_speed", Float, "cm/s", "mean speed over runs"),
        col("mean_speed_se", Float, "cm/s", "its SE"),
        col("osc_period_s", Float, "s", "mean oscillation period"),
        col("osc_period_s_se", Float, "s", "its SE"),
        col(
            "osc_amplitude_cm",
            Float,
            "cm",
            "mean oscillation amplitude",
        ),
        col("osc_amplitude_cm_se", Float, "cm", "its SE"),
        col(
            "boundary_runs",
            Int,
            "-",
            "runs counted for reaching the boundary",
        ),
        col("boundary_events", Int, "-", "runs that reached it"),
        col(
            "boundary_censored",
            Int,
            "-",
            "runs that did not by the end",
        ),
        col(
            "boundary_prob",
            Float,
            "-",
            "Kaplan-Meier probability of reaching it by the end",
        ),
        col("boundary_prob_lo", Float, "-", "its 95 % lower bound"),
        col("boundary_prob_hi", Float, "-", "its 95 % upper bound"),
        col(
            "boundary_median_s",
            Float,
            "s",
            "median time to reach it; null when below one half",
        ),
        col("passage_runs", Int, "-", "runs counted for passage"),
        col("passage_events", Int, "-", "runs that passed"),
        col(
            "passage_censored",
            Int,
            "-",
            "runs that did not pass by the end",
        ),
        col(
            "passage_prob",
            Float,
            "-",
            "Kaplan-Meier probability of passage by the end",
        ),
        col("passage_prob_lo", Float, "-", "its 95 % lower bound"),
        col("passage_prob_hi", Float, "-", "its 95 % upper bound"),
        col("passage_median_s", Float, "s", "median passage time"),
        col(
            "leave_surface_runs",
            Int,
            "-",
            "runs that touched the curved surface",
        ),
        col("leave_surface_events", Int, "-", "runs that left it"),
        col(
            "leave_surface_censored",
            Int,
            "-",
            "runs still on it at the end",
        ),
        col(
            "leave_surface_prob",
            Float,
            "-",
            "Kaplan-Meier probability of leaving it",
        ),
        col("leave_surface_prob_lo", Float, "-", "its 95 % lower bound"),
        col("leave_surface_prob_hi", Float, "-", "its 95 % upper bound"),
        col(
            "leave_surface_median_s",
            Float,
            "s",
            "median time from touch to leaving",
        ),
        col(
            "arc_length_before_leaving_cm",
            Float,
            "cm",
            "mean arc length along the surface before leaving",
        ),
        col("arc_length_before_leaving_cm_se", Float, "cm", "its SE"),
        col(
            "channel_speed",
            Float,
            "cm/s",
            "mean speed along the channel",
        ),
        col("channel_speed_se", Float, "cm/s", "its SE"),
        col("object_shape", Text, "-", "the object's shape"),
        col("transport_runs", Int, "-", "runs with a transport class"),
        col("n_push", Int, "-", "runs pushing the object"),
        col("p_push", Float, "-", "their fraction"),
        col("p_push_lo", Float, "-", "Wilson lower bound"),
        col("p_push_hi", Float, "-", "Wilson upper bound"),
        col("n_pull", Int, "-", "runs pulling it"),
        col("p_pull", Float, "-", "their fraction"),
        col("p_pull_lo", Float, "-", "Wilson lower bound"),
        col("p_pull_hi", Float, "-", "Wilson upper bound"),
        col("n_pass", Int, "-", "runs passing it"),
        col("p_pass", Float, "-", "their fraction"),
        col("p_pass_lo", Float, "-", "Wilson lower bound"),
        col("p_pass_hi", Float, "-", "Wilson upper bound"),
        col("n_wrap", Int, "-", "runs wrapping it"),
        col("p_wrap", Float, "-", "their fraction"),
        col("p_wrap_lo", Float, "-", "Wilson lower bound"),
        col("p_wrap_hi", Float, "-", "Wilson upper bound"),
        col("n_enclosure", Int, "-", "runs enclosing it"),
        col("p_enclosure", Float, "-", "their fraction"),
        col("p_enclosure_lo", Float, "-", "Wilson lower bound"),
        col("p_enclosure_hi", Float, "-", "Wilson upper bound"),
        col("n_none", Int, "-", "runs with no transport"),
        col("p_none", Float, "-", "their fraction"),
        col("p_none_lo", Float, "-", "Wilson lower bound"),
        col("p_none_hi", Float, "-", "Wilson upper bound"),
        col(
            "object_displacement_cm",
            Float,
            "cm",
            "mean object displacement",
        ),
        col("object_displacement_cm_se", Float, "cm", "its SE"),
        col(
            "breathing_amplitude_cm",
            Float,
            "cm",
            "RMS amplitude of the strongest breathing (mirror-symmetric) shape mode",
        ),
        col("breathing_amplitude_se", Float, "cm", "its SE across runs"),
        col(
            "breathing_variance_fraction",
            Float,
            "-",
            "its share of the shape variance",
        ),
        col(
            "flapping_amplitude_cm",
            Float,
            "cm",
            "RMS amplitude of the strongest flapping (mirror-antisymmetric) mode",
        ),
        col("flapping_amplitude_se", Float, "cm", "its SE across runs"),
        col(
            "flapping_variance_fraction",
            Float,
            "-",
            "its share of the shape variance",
        ),
        col("shape_runs", Int, "-", "runs in the shape analysis"),
    ],
    families: &[Family::Param],
};

/// `msd`: one row per (point, lag).
pub const MSD: Table = Table {
    name: "msd",
    row: "one lag of one point",
    columns: &[
        col("point", Int, "-", "point index"),
        col("lag_frames", Int, "-", "lag in frames"),
        col("lag_s", Float, "s", "lag in seconds"),
        col(
            "msd",
            Float,
            "cm^2",
            "mean squared displacement of the centre bot",
        ),
        col("msd_se", Float, "cm^2", "its SE across runs"),
        col("runs", Int, "-", "runs averaged"),
    ],
    families: &[],
};

/// `survival`: one row per (point, event, time).
pub const SURVIVAL: Table = Table {
    name: "survival",
    row: "one step of a Kaplan-Meier curve",
    columns: &[
        col("point", Int, "-", "point index"),
        col("event", Text, "-", "boundary, passage or leave_surface"),
        col("time_s", Float, "s", "time of the step"),
        col("at_risk", Int, "-", "runs at risk just before it"),
        col("events", Int, "-", "events at that time"),
        col("censored", Int, "-", "runs censored at that time"),
        col(
            "survival",
            Float,
            "-",
            "probability that the event has not happened yet",
        ),
        col("survival_se", Float, "-", "its Greenwood SE"),
    ],
    families: &[],
};

/// `shape_modes`: one row per (point, mode).
pub const SHAPE_MODES: Table = Table {
    name: "shape_modes",
    row: "one shape mode of one point",
    columns: &[
        col("point", Int, "-", "point index"),
        col("mode", Int, "-", "mode index, strongest first"),
        col(
            "kind",
            Text,
            "-",
            "breathing or flapping (the sign of `symmetry`)",
        ),
        col("amplitude_cm", Float, "cm", "RMS amplitude of the mode"),
        col(
            "variance_fraction",
            Float,
            "-",
            "its share of the shape variance",
        ),
        col(
            "symmetry",
            Float,
            "-",
            "mirror symmetry v . (M v): +1 breathing-like, -1 flapping-like",
        ),
        col(
            "per_run_amplitude_cm",
            Float,
            "cm",
            "mean over runs of each run's RMS amplitude",
        ),
        col("per_run_amplitude_se", Float, "cm", "its SE across runs"),
    ],
    families: &[],
};

/// `phase`: one row per (theta_c, alpha_s) cell of a gait sweep.
pub const PHASE: Table = Table {
    name: "phase",
    row: "one (theta_c, alpha_s) cell of the gait map",
    columns: &[
        col(
            "linkbot0.theta_c",
            Float,
            "deg",
            "link angle theta_c of chain 0",
        ),
        col(
            "linkbot0.alpha_s",
            Float,
            "deg",
            "notch angle alpha_s of chain 0",
        ),
        col("points", Int, "-", "points in the cell"),
        col("runs", Int, "-", "classified runs in the cell"),
        col("n_translation", Int, "-", "runs translating"),
        col("n_oscillation", Int, "-", "runs oscillating"),
        col("n_stationary", Int, "-", "runs stationary"),
        col("p_translation", Float, "-", "their fraction"),
        col("p_translation_lo", Float, "-", "Wilson lower bound"),
        col("p_translation_hi", Float, "-", "Wilson upper bound"),
        col("p_oscillation", Float, "-", "fraction oscillating"),
        col("p_oscillation_lo", Float, "-", "Wilson lower bound"),
        col("p_oscillation_hi", Float, "-", "Wilson upper bound"),
        col("p_stationary", Float, "-", "fraction stationary"),
        col("p_stationary_lo", Float, "-", "Wilson lower bound"),
        col("p_stationary_hi", Float, "-", "Wilson upper bound"),
        col(
            "dominant_gait",
            Text,
            "-",
            "the most frequent gait; null without classified runs",
        ),
    ],
    families: &[],
};

/// The labelled set (`data/labels/labels.csv`, `docs/analysis.md`, "Labelled runs"): written by
/// hand, not by the analysis, so it is not one of [`TABLES`].
pub const LABELS: Table = Table {
    name: "labels",
    row: "one run labelled by eye from its contact sheet",
    columns: &[
        col("id", Text, "-", "opaque id the labeller saw (`r000`, ...)"),
        col(
            "sweep",
            Text,
            "-",
            "sweep file stem: its tables are `<tables>/<sweep>/runs.csv`",
        ),
        col("point", Int, "-", "point index"),
        col("seed_index", Int, "-", "seed index"),
        col(
            "drawn",
            Text,
            "-",
            "`random` per point, or `stratified` from a rare predicted class",
        ),
        col("label", Text, "-", "the eye's class"),
        col("confidence", Text, "-", "`sure` or `unsure`"),
        col("reason", Text, "-", "one line: what the labeller saw"),
    ],
    families: &[],
};

/// Every table, in the order of the docs.
pub const TABLES: &[Table] = &[RUNS, POINTS, MSD, SURVIVAL, SHAPE_MODES, PHASE];

/// The table named `name` (`runs`, `points`, ...).
pub fn table(name: &str) -> Option<&'static Table> {
    TABLES.iter().find(|t| t.name == name)
}

/// The "Tables" section of `docs/analysis.md`: one Markdown table per analysis table.
pub fn markdown() -> String {
    let mut s = String::new();
    for t in TABLES {
        s.push_str(&format!(
            "### `{}` (one row: {})\n\n| column | type | unit | meaning |\n|---|---|---|---|\n",
            t.name, t.row
        ));
        for c in t.columns {
            s.push_str(&format!(
                "| `{}` | {} | {} | {} |\n",
                c.name,
                c.kind.word(),
                c.unit,
                c.meaning
            ));
        }
        for f in t.families {
            s.push_str(&format!("| (family) | | | {} |\n", f.describe()));
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn families_match_what_they_say() {
        assert!(POINTS.knows("linkbot0.theta_c"));
        assert!(POINTS.knows("linkbot12.position.0"));
        assert!(POINTS.knows("wall.0.gap") && POINTS.knows("object.0.shape"));
        assert!(!POINTS.knows("linkbot.theta_c") && !POINTS.knows("linkbotx.n"));
        assert!(!POINTS.knows("theta_c") && !POINTS.knows("walls.0.gap"));
        assert!(RUNS.knows("passage_time_s_chain1") && RUNS.knows("ended_through_chain12"));
        assert!(!RUNS.knows("passage_time_s_chain0") && !RUNS.knows("gait_chain1"));
        assert_eq!(RUNS.kind("ended_through_chain2"), Some(Kind::Int));
        assert_eq!(POINTS.kind("wall.0.gap"), Some(Kind::Param));
        let e = RUNS.check("gaits").unwrap_err();
        assert!(
            e.contains("no column \"gaits\" in runs.csv") && e.contains("gait,"),
            "{e}"
        );
    }

    #[test]
    fn names_are_unique_within_a_table() {
        for t in TABLES {
            let mut names: Vec<&str> = t.columns.iter().map(|c| c.name).collect();
            names.sort_unstable();
            let n = names.len();
            names.dedup();
            assert_eq!(names.len(), n, "{}", t.name);
        }
    }
}
