//! Why an analysis could not be done, with the file, line, column or value the message names.
//!
//! Every variant keeps the fields its one-line message is built from, so a caller can match on
//! the kind of problem (a missing column, a point file that is not one, a run too short) without
//! parsing text; `Display` gives the line the command prints.

use std::fmt;
use std::path::PathBuf;

/// An analysis error: a file that cannot be read or written, or input that does not hold what
/// the analysis needs.
#[derive(Debug)]
pub enum Error {
    /// A file could not be read.
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// A directory could not be listed.
    ReadDir {
        /// The directory.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// A file could not be created.
    Create {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// An output directory could not be created.
    CreateDir {
        /// The directory.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// A written file could not be renamed from its `.partial` name into place.
    Rename {
        /// The final name.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// polars could not write a table file.
    Write {
        /// The table file.
        path: PathBuf,
        /// polars' reason.
        source: polars::prelude::PolarsError,
    },
    /// polars could not build a table from the per-point rows.
    Tables(polars::prelude::PolarsError),
    /// A table file (the labelled set, a runs table) could not be read.
    Table(linkbots_tables::Error),
    /// The ensemble's point-file reader rejected a point file.
    Point(linkbots_ensemble::Error),
    /// A point file's `scene_text` attribute is not a valid scene (or not TOML).
    SceneAttribute {
        /// The point file.
        path: PathBuf,
        /// The scene reader's reason.
        source: linkbots_scene::SceneError,
    },
    /// A directory is not (yet) an ensemble with point files.
    NotAnEnsemble {
        /// The directory.
        dir: PathBuf,
        /// What the directory has instead.
        why: NotEnsemble,
    },
    /// A table lacks a column.
    Column {
        /// The table file.
        table: PathBuf,
        /// The column.
        column: String,
    },
    /// A classifier's runs-table row lacks a column it reads (no file known at that level).
    Cell {
        /// The column.
        column: String,
    },
    /// A runs table lacks the `point` or `seed_index` column labels are matched by.
    RunsKey {
        /// The column.
        column: &'static str,
    },
    /// A field of the labelled set is not an integer.
    Label {
        /// The labels file.
        file: PathBuf,
        /// The line number (1-based).
        line: usize,
        /// The field.
        field: &'static str,
        /// The cell as written.
        value: String,
    },
    /// A label names a sweep no classifier covers.
    NoClassifier {
        /// The label's id.
        label: String,
        /// The sweep.
        sweep: String,
    },
    /// A label's run is not in its sweep's runs table.
    NoRun {
        /// The label's id.
        label: String,
        /// The label's point.
        point: i64,
        /// The label's seed index.
        seed: i64,
        /// The runs table (`<tables>/<sweep>/runs.csv`, as named in the message).
        table: PathBuf,
    },
    /// A line of an MSD CSV file is unusable.
    MsdLine {
        /// The file.
        path: PathBuf,
        /// The line number (1-based).
        line: usize,
        /// What is wrong with the line.
        problem: MsdProblem,
    },
    /// An MSD CSV file has too few data lines to fit.
    MsdRows {
        /// The file.
        path: PathBuf,
        /// Data lines read.
        rows: usize,
    },
    /// Too few usable points to fit the active-Brownian MSD.
    FitPoints {
        /// Usable points.
        got: usize,
    },
    /// A point's runs have fewer than two frames.
    Frames {
        /// The point file.
        file: PathBuf,
        /// Frames per run.
        frames: usize,
    },
    /// The maximum MSD lag asked for is longer than the runs.
    MaxLag {
        /// The point file.
        file: PathBuf,
        /// Run duration (s).
        duration: f64,
        /// Frames per run.
        frames: usize,
        /// Frame interval (s).
        dt: f64,
        /// The lag asked for (s).
        lag: f64,
        /// The longest lag the runs allow (s).
        longest: f64,
    },
    /// The minimum MSD lag is above the maximum.
    LagOrder {
        /// The point file.
        file: PathBuf,
        /// Minimum lag (s).
        min: f64,
        /// Maximum lag (s).
        max: f64,
    },
    /// An analysis does not apply to a point (an error when asked for explicitly, otherwise
    /// the same text becomes a note).
    NotApplicable {
        /// The point file.
        file: PathBuf,
        /// Why.
        why: NotApplicable,
    },
}

/// What a directory that is not an ensemble has instead of point files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NotEnsemble {
    /// Blocks under `parts/` only: the ensemble is not merged.
    Unmerged,
    /// A `sweep.lock` but no point files: no point has finished.
    Unfinished,
    /// Neither: not an ensemble directory at all.
    Nothing,
    /// Fewer point files than the sweep has points: the ensemble was stopped or is running.
    Partial {
        /// Point files present.
        have: usize,
        /// Points of the sweep (its `sweep.lock`).
        points: usize,
    },
}

/// What is wrong with a line of an MSD CSV file.
#[derive(Debug, Clone, PartialEq)]
pub enum MsdProblem {
    /// The header does not name the `lag` and `msd` columns.
    Header(String),
    /// The line lacks a column.
    Missing {
        /// The column (`lag`, `msd` or `se`).
        column: &'static str,
        /// Fields on the line.
        fields: usize,
    },
    /// A cell is not a number.
    NotANumber {
        /// The column.
        column: &'static str,
        /// The cell as written.
        value: String,
    },
    /// A cell is a number but not finite.
    NotFinite {
        /// The column.
        column: &'static str,
        /// The cell as written.
        value: String,
    },
    /// The lag or the MSD is negative.
    Negative {
        /// The lag.
        lag: f64,
        /// The MSD.
        msd: f64,
    },
}

/// Why an analysis does not apply to a point.
#[derive(Debug, Clone, PartialEq)]
pub enum NotApplicable {
    /// Gaits: the scene has no wall.
    NoWall,
    /// Gaits: the scene's first wall is an arc.
    ArcWall,
    /// Gaits: the runs are shorter than transient plus window.
    GaitRuns {
        /// Run duration (s).
        duration: f64,
        /// Transient (s).
        transient: f64,
        /// Minimum window (s).
        window: f64,
    },
    /// Transport: the scene has no object.
    NoObject,
    /// Shape modes: no usable full-chain tracks.
    NoShapeTracks,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Read { path, source } => write!(f, "{}: cannot read ({source})", path.display()),
            Error::ReadDir { path, source } => {
                write!(f, "{}: cannot read directory ({source})", path.display())
            }
            Error::Create { path, source } => {
                write!(f, "{}: cannot create ({source})", path.display())
            }
            Error::CreateDir { path, source } => {
                write!(f, "{}: cannot create directory ({source})", path.display())
            }
            Error::Rename { path, source } => {
                write!(f, "{}: cannot rename into place ({source})", path.display())
            }
            Error::Write { path, source } => {
                write!(f, "{}: cannot write ({source})", path.display())
            }
            Error::Tables(e) => write!(f, "building tables: {e}"),
            Error::Table(e) => write!(f, "{e}"),
            // A point file the reader refuses is damaged (truncated, corrupt, not ours): say what
            // makes it again. A point file is only ever renamed into place whole, so this is
            // a file changed or cut after it was written.
            Error::Point(e @ linkbots_ensemble::Error::File { .. }) => write!(
                f,
                "{e}; delete it and run `linkbots ensemble run` (or `linkbots reproduce`) again to recompute that point"
            ),
            Error::Point(e) => write!(f, "{e}"),
            Error::SceneAttribute { path, source } => {
                write!(f, "{}: attribute scene_text: {source}", path.display())
            }
            Error::NotAnEnsemble { dir, why } => {
                let d = dir.display();
                match why {
                    NotEnsemble::Unmerged => write!(
                        f,
                        "{d}: no point-NNNN.h5 files yet, only blocks under parts/: finish the ensemble (or run `linkbots ensemble merge {d}`)"
                    ),
                    NotEnsemble::Unfinished => write!(
                        f,
                        "{d}: has a sweep.lock but no point-NNNN.h5 files: the ensemble has not finished a point"
                    ),
                    NotEnsemble::Partial { have, points } => write!(
                        f,
                        "{d}: {have} of {points} point files: the ensemble is unfinished (stopped, or still running); run `linkbots ensemble run` (or `linkbots reproduce`) again to finish it"
                    ),
                    NotEnsemble::Nothing => write!(
                        f,
                        "{d}: not an ensemble directory (no sweep.lock and no point-NNNN.h5 files; make one with `linkbots ensemble run SWEEP.toml --out {d}`)"
                    ),
                }
            }
            Error::Column { table, column } => {
                write!(f, "{}: no column {column:?}", table.display())
            }
            Error::Cell { column } => write!(f, "no column {column:?}"),
            Error::RunsKey { column } => write!(f, "runs table without a {column} column"),
            Error::Label {
                file,
                line,
                field,
                value,
            } => write!(
                f,
                "{}: line {line}: {field} {value:?} is not an integer",
                file.display()
            ),
            Error::NoClassifier { label, sweep } => {
                write!(f, "label {label}: no classifier for sweep {sweep:?}")
            }
            Error::NoRun {
                label,
                point,
                seed,
                table,
            } => write!(
                f,
                "label {label}: no run (point {point}, seed {seed}) in {}",
                table.display()
            ),
            Error::MsdLine {
                path,
                line,
                problem,
            } => {
                write!(f, "{}:{line}: ", path.display())?;
                match problem {
                    MsdProblem::Header(h) => write!(
                        f,
                        "header {h:?} must name columns `lag` and `msd` (optional `se`)"
                    ),
                    MsdProblem::Missing { column, fields } => {
                        write!(f, "missing column {column} (line has {fields} fields)")
                    }
                    MsdProblem::NotANumber { column, value } => {
                        write!(f, "{column} = {value:?} is not a number")
                    }
                    MsdProblem::NotFinite { column, value } => {
                        write!(f, "{column} = {value} is not finite")
                    }
                    MsdProblem::Negative { lag, msd } => {
                        write!(f, "lag and msd must be >= 0 (got {lag}, {msd})")
                    }
                }
            }
            Error::MsdRows { path, rows } => write!(
                f,
                "{}: {rows} data line(s); need at least 3 (lag, msd) rows to fit D_t, D_r and v0",
                path.display()
            ),
            Error::FitPoints { got } => write!(
                f,
                "need at least 3 points with lag > 0 and msd > 0 to fit D_t, D_r and v0, got {got}"
            ),
            Error::Frames { file, frames } => write!(
                f,
                "{}: runs have {frames} frame(s): nothing to analyse",
                file.display()
            ),
            Error::MaxLag {
                file,
                duration,
                frames,
                dt,
                lag,
                longest,
            } => write!(
                f,
                "{}: runs are {duration:.3} s long ({frames} frames every {dt} s): too short for a maximum MSD lag of {lag} s (at most {longest:.3} s)",
                file.display()
            ),
            Error::LagOrder { file, min, max } => write!(
                f,
                "{}: minimum MSD lag {min} s is above the maximum {max} s",
                file.display()
            ),
            Error::NotApplicable { file, why } => {
                write!(f, "{}: ", file.display())?;
                match why {
                    NotApplicable::NoWall | NotApplicable::ArcWall => {
                        let wall = if *why == NotApplicable::NoWall {
                            "the scene has no [[wall]]"
                        } else {
                            "the scene's first [[wall]] is an arc, not a straight segment"
                        };
                        write!(
                            f,
                            "{wall}: gaits are defined by motion along a straight wall, no gait analysis"
                        )
                    }
                    NotApplicable::GaitRuns {
                        duration,
                        transient,
                        window,
                    } => write!(
                        f,
                        "runs are {duration} s long: too short for gaits (transient {transient} s + window {window} s)"
                    ),
                    NotApplicable::NoObject => {
                        f.write_str("the scene has no [[object]]: no transport analysis")
                    }
                    NotApplicable::NoShapeTracks => f.write_str(
                        "no usable full-chain tracks (sweep full_tracks = 0, or chain 0 has fewer than 3 bots): no shape modes",
                    ),
                }
            }
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Read { source, .. }
            | Error::ReadDir { source, .. }
            | Error::Create { source, .. }
            | Error::CreateDir { source, .. }
            | Error::Rename { source, .. } => Some(source),
            Error::Write { source, .. } | Error::Tables(source) => Some(source),
            Error::Table(e) => Some(e),
            Error::Point(e) => Some(e),
            Error::SceneAttribute { source, .. } => Some(source),
            _ => None,
        }
    }
}

impl From<linkbots_ensemble::Error> for Error {
    fn from(e: linkbots_ensemble::Error) -> Error {
        Error::Point(e)
    }
}

impl From<linkbots_tables::Error> for Error {
    fn from(e: linkbots_tables::Error) -> Error {
        Error::Table(e)
    }
}
