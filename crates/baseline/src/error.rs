//! Why the check or a baseline update could not run, with the file, statistic or seed the
//! message names and, where there is one, what to run.
//!
//! Every variant keeps the fields its one-line message is built from, so a caller (the CLI, a
//! test) can tell a stale baseline from a broken spec without parsing text; `Display` gives the
//! line `linkbots check` prints.

use crate::spec::one_line;
use crate::store::{FORMAT, UPDATE_HINT};
use std::fmt;
use std::path::PathBuf;

/// A check or baseline error.
#[derive(Debug)]
pub enum Error {
    /// The check spec cannot be read or is invalid.
    Spec {
        /// The spec file.
        path: PathBuf,
        /// What is wrong with it.
        problem: SpecProblem,
    },
    /// There is no baseline file (or it cannot be read).
    NoBaseline {
        /// The baseline file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The baseline file is not valid TOML of the baseline's form.
    MalformedBaseline {
        /// The baseline file.
        path: PathBuf,
        /// The TOML reader's reason.
        source: toml::de::Error,
    },
    /// The baseline file is of another format version.
    BaselineFormat {
        /// The baseline file.
        path: PathBuf,
        /// Its format.
        format: u32,
    },
    /// The baseline does not belong to the spec, sweeps and scenes of today.
    Stale {
        /// The baseline file, as shown.
        file: String,
        /// What changed.
        why: Stale,
    },
    /// The baseline's directory cannot be created.
    CreateDir {
        /// The directory.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The baseline cannot be serialised as TOML.
    Serialise(toml::ser::Error),
    /// The baseline file cannot be written or renamed into place.
    Write {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// `--seeds-offset` overflows the engine seed.
    SeedsOffset {
        /// The offset.
        offset: u64,
    },
    /// `--seeds-offset` gives the baseline's own engine seed.
    SeedsClash {
        /// The offset.
        offset: u64,
        /// The resulting engine seed.
        seed: u64,
        /// The baseline's sweep run with that seed.
        sweep: String,
    },
    /// A `--perturb` text does not parse.
    PerturbUsage {
        /// The text as given.
        text: String,
    },
    /// A `--perturb` could not be applied to a scene.
    Perturb {
        /// The perturbation as given.
        text: String,
        /// Why.
        problem: PerturbProblem,
    },
    /// The scene with the perturbations applied is rejected by the scene reader.
    PerturbedScene {
        /// The perturbations applied.
        applied: Vec<String>,
        /// The scene reader's reason.
        source: linkbots_scene::SceneError,
    },
    /// A sweep of the spec cannot be loaded or run.
    Ensemble(linkbots_ensemble::Error),
    /// A point file of the check ensemble cannot be read or analysed.
    Analysis(linkbots_analysis::Error),
    /// The analysis a statistic needs does not apply to its point (for example shape modes
    /// without full-chain tracks).
    PointAnalysis {
        /// The sweep file, as shown.
        file: String,
        /// The point index.
        point: usize,
        /// The statistics measured on that point.
        stats: Vec<String>,
        /// The analysis crate's reason (boxed: it is large and rare).
        source: Box<linkbots_analysis::Error>,
    },
    /// A statistic names a point its sweep does not have.
    NoPoint {
        /// The spec file.
        spec: PathBuf,
        /// The statistic.
        stat: String,
        /// The point index.
        point: usize,
        /// The sweep file, as shown.
        file: String,
        /// Points the sweep has.
        points: usize,
    },
    /// A statistic of the spec was never measured.
    NotMeasured {
        /// The statistic.
        stat: String,
    },
    /// The analysis of a point lacks the column a statistic is read from.
    NoColumn {
        /// The sweep file, as shown.
        file: String,
        /// The statistic.
        stat: String,
        /// The point index.
        point: usize,
        /// The missing column.
        column: String,
        /// The statistic's measure, as written in the spec.
        measure: String,
    },
    /// An MSD statistic's lag is not within the runs.
    MsdLag {
        /// The sweep file, as shown.
        file: String,
        /// The statistic.
        stat: String,
        /// The lag (s).
        lag_s: f64,
        /// Frame interval (s).
        dt: f64,
        /// Run length (s).
        duration: f64,
    },
}

/// What is wrong with the check spec.
#[derive(Debug)]
pub enum SpecProblem {
    /// It cannot be read.
    Read(std::io::Error),
    /// It is not TOML of the spec's form.
    Toml(toml::de::Error),
    /// `alpha` is outside (0, 0.5).
    Alpha(f64),
    /// `baseline_seeds_factor` is 0.
    SeedsFactor,
    /// The check's and the baseline's engine seeds are the same.
    SameSeeds(u64),
    /// A `[[stat]]` entry is invalid.
    Stat {
        /// Its index.
        index: usize,
        /// Its name.
        name: String,
        /// What is wrong with it.
        problem: StatProblem,
    },
    /// The spec has no `[[stat]]` entries.
    NoStats,
}

/// What is wrong with one `[[stat]]` entry of the spec.
#[derive(Debug, Clone, PartialEq)]
pub enum StatProblem {
    /// `measure = "msd"` without a positive `lag_s`.
    MsdLag,
    /// `lag_s` on another measure.
    LagNotMsd,
    /// An unknown measure.
    UnknownMeasure(String),
    /// The name is used by an earlier entry.
    DuplicateName,
}

/// What changed since the baseline was made.
#[derive(Debug, Clone, PartialEq)]
pub enum Stale {
    /// The check spec's fingerprint.
    Spec {
        /// The spec file.
        spec: PathBuf,
        /// Fingerprint in the baseline.
        stored: String,
        /// Fingerprint now.
        now: String,
    },
    /// The list of statistics.
    Stats {
        /// Names in the baseline.
        stored: Vec<String>,
        /// Names in the spec.
        now: Vec<String>,
    },
    /// A sweep the baseline has no record of.
    NoSweep {
        /// The sweep file.
        sweep: String,
    },
    /// A scene's fingerprint.
    Scene {
        /// The scene file.
        scene: String,
        /// Fingerprint in the baseline.
        stored: String,
        /// Fingerprint now.
        now: String,
        /// The sweep that uses it.
        sweep: String,
    },
    /// A sweep's fingerprint.
    Sweep {
        /// The sweep file.
        sweep: String,
        /// Fingerprint in the baseline.
        stored: String,
        /// Fingerprint now.
        now: String,
    },
}

/// Why a perturbation could not be applied.
#[derive(Debug, Clone, PartialEq)]
pub enum PerturbProblem {
    /// The value at the path is not a number (for `+`, `-`, `*`).
    NotANumber {
        /// The dotted path.
        path: String,
        /// The TOML type found.
        found: &'static str,
    },
    /// The scene lacks the path and it is not a parameter with a default.
    Missing {
        /// The scene file.
        scene_file: String,
        /// The dotted path.
        path: String,
    },
    /// The ensemble's document editor refused the path.
    Set(linkbots_ensemble::sweep::EditError),
    /// The scene qualifier names no scene of the check's sweeps.
    UnknownScene {
        /// The qualifier.
        scene: String,
        /// The scenes of the check (file stems).
        known: Vec<String>,
    },
}

const REGEN: &str = "if the change is intended, run `linkbots baseline update --reason \"...\"` (and commit data/baseline)";

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Spec { path, problem } => {
                write!(f, "{}: ", path.display())?;
                match problem {
                    SpecProblem::Read(e) => write!(f, "cannot read the check spec: {e}"),
                    SpecProblem::Toml(e) => f.write_str(&one_line(&e.to_string())),
                    SpecProblem::Alpha(a) => write!(f, "alpha = {a}: allowed (0, 0.5)"),
                    SpecProblem::SeedsFactor => f.write_str("baseline_seeds_factor: allowed >= 1"),
                    SpecProblem::SameSeeds(s) => write!(
                        f,
                        "check_base_seed = baseline_base_seed = {s}: the check's seeds must be disjoint from the baseline's"
                    ),
                    SpecProblem::Stat {
                        index,
                        name,
                        problem,
                    } => {
                        write!(f, "stat[{index}] ({}): ", linkbots_message::one_line(name))?;
                        match problem {
                            StatProblem::MsdLag => f.write_str("msd needs lag_s > 0 (s)"),
                            StatProblem::LagNotMsd => {
                                f.write_str("lag_s is only for measure = \"msd\"")
                            }
                            StatProblem::UnknownMeasure(m) => write!(
                                f,
                                "unknown measure {m:?}; allowed: {}",
                                crate::spec::MEASURES
                            ),
                            StatProblem::DuplicateName => f.write_str("name used twice"),
                        }
                    }
                    SpecProblem::NoStats => f.write_str("no [[stat]] entries"),
                }
            }
            Error::NoBaseline { path, source } => {
                let p = path.display();
                write!(
                    f,
                    "{p}: no baseline ({source}): {UPDATE_HINT} (or restore the committed one with `git checkout {p}`)"
                )
            }
            Error::MalformedBaseline { path, source } => {
                let p = path.display();
                write!(
                    f,
                    "{p}: malformed baseline ({}): {UPDATE_HINT} (or restore the committed one with `git checkout {p}`)",
                    one_line(source.message())
                )
            }
            Error::BaselineFormat { path, format } => write!(
                f,
                "{}: baseline format {format} (this linkbots reads format {FORMAT}): {UPDATE_HINT}",
                path.display()
            ),
            Error::Stale { file, why } => {
                write!(f, "{file}: ")?;
                match why {
                    Stale::Spec { spec, stored, now } => write!(
                        f,
                        "made for another version of the check spec {} (its statistics, alpha or seed design changed: fingerprint {stored} in the baseline, {now} now)",
                        spec.display()
                    )?,
                    Stale::Stats { stored, now } => write!(
                        f,
                        "its statistics ({}) are not the spec's ({})",
                        stored.join(", "),
                        now.join(", ")
                    )?,
                    Stale::NoSweep { sweep } => write!(f, "has no record of sweep {sweep}")?,
                    Stale::Scene {
                        scene,
                        stored,
                        now,
                        sweep,
                    } => write!(
                        f,
                        "made with a different version of the scene {scene} (fingerprint {stored} in the baseline, {now} now), used by sweep {sweep}"
                    )?,
                    Stale::Sweep { sweep, stored, now } => write!(
                        f,
                        "made with a different version of the sweep {sweep} (fingerprint {stored} in the baseline, {now} now)"
                    )?,
                }
                write!(f, ": {REGEN}")
            }
            Error::CreateDir { path, source } => {
                write!(f, "{}: cannot create: {source}", path.display())
            }
            Error::Serialise(e) => write!(f, "cannot serialise the baseline: {e}"),
            Error::Write { path, source } => {
                write!(f, "{}: cannot write: {source}", path.display())
            }
            Error::SeedsOffset { offset } => write!(f, "--seeds-offset {offset}: too large"),
            Error::SeedsClash {
                offset,
                seed,
                sweep,
            } => write!(
                f,
                "--seeds-offset {offset}: engine seed {seed} is the baseline's (sweep {sweep}): the check's seeds must be disjoint from the baseline's; pick another offset"
            ),
            Error::PerturbUsage { text } => write!(
                f,
                "--perturb {text:?}: expected [SCENE:]PATH+X, PATH-X, PATH*X or PATH=VALUE, e.g. linkbot.0.theta_c+3, linkbot.*.alpha_s+3 (every link-bot), physics.d_r*2, linkbot.0.inverted=[\"left_end\"], two-linkbots-gap:linkbot.1.theta_c+3 (that scene only)"
            ),
            Error::Perturb { text, problem } => {
                write!(f, "--perturb {text}: ")?;
                match problem {
                    PerturbProblem::NotANumber { path, found } => {
                        write!(f, "{path} is a {found}, not a number")
                    }
                    PerturbProblem::Missing { scene_file, path } => write!(
                        f,
                        "{scene_file} has no {path} and it is not a parameter with a default"
                    ),
                    PerturbProblem::Set(e) => write!(f, "{e}"),
                    PerturbProblem::UnknownScene { scene, known } => write!(
                        f,
                        "no sweep of the check uses a scene {scene:?}; its scenes: {}",
                        known.join(", ")
                    ),
                }
            }
            Error::PerturbedScene { applied, source } => write!(
                f,
                "--perturb {}: the perturbed scene is rejected: {}: {}",
                applied.join(" "),
                source.field,
                source.message
            ),
            Error::Ensemble(e) => write!(f, "{e}"),
            Error::Analysis(e) => write!(f, "{e}"),
            Error::PointAnalysis {
                file,
                point,
                stats,
                source,
            } => write!(
                f,
                "{file}: point {point} (stat {}): {source}",
                stats
                    .iter()
                    .map(|s| format!("{s:?}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            Error::NoPoint {
                spec,
                stat,
                point,
                file,
                points,
            } => write!(
                f,
                "{}: stat {stat:?}: point {point} does not exist ({file} has {points} point(s))",
                spec.display()
            ),
            Error::NotMeasured { stat } => write!(f, "stat {stat:?} was not measured"),
            Error::NoColumn {
                file,
                stat,
                point,
                column,
                measure,
            } => write!(
                f,
                "{file}: stat {stat:?}: the analysis of point {point} has no {column} (does measure {measure} fit this scene?)"
            ),
            Error::MsdLag {
                file,
                stat,
                lag_s,
                dt,
                duration,
            } => write!(
                f,
                "{file}: stat {stat:?}: MSD lag {lag_s} s is not between one frame ({dt} s) and the run length ({duration} s)"
            ),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Spec {
                problem: SpecProblem::Read(e),
                ..
            } => Some(e),
            Error::Spec {
                problem: SpecProblem::Toml(e),
                ..
            } => Some(e),
            Error::NoBaseline { source, .. }
            | Error::CreateDir { source, .. }
            | Error::Write { source, .. } => Some(source),
            Error::MalformedBaseline { source, .. } => Some(source),
            Error::Serialise(e) => Some(e),
            Error::PerturbedScene { source, .. } => Some(source),
            Error::Perturb {
                problem: PerturbProblem::Set(e),
                ..
            } => Some(e),
            Error::Ensemble(e) => Some(e),
            Error::Analysis(e) => Some(e),
            Error::PointAnalysis { source, .. } => Some(source.as_ref()),
            _ => None,
        }
    }
}

impl From<linkbots_ensemble::Error> for Error {
    fn from(e: linkbots_ensemble::Error) -> Error {
        Error::Ensemble(e)
    }
}

impl From<linkbots_analysis::Error> for Error {
    fn from(e: linkbots_analysis::Error) -> Error {
        Error::Analysis(e)
    }
}
