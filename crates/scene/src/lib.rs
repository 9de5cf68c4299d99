//! linkbots-scene: scene files in TOML.
//!
//! The "low" half of the two-phase configuration: this crate reads what a user wrote, rejects
//! anything unknown, mistyped or out of range with an error that names the file, the line, the
//! field and the allowed range, and only then builds a [`linkbots_sim::Scene`] in internal units
//! (degrees become radians here and nowhere else). Numeric ranges and defaults come from
//! [`linkbots_sim::params::PARAMS`], so this crate holds no numbers of its own.

mod document;
mod entries;
mod error;
mod field;
mod linkbot;
mod locate;
mod obstacles;
mod overrides;
mod read;

pub use entries::{WallEntry, wall_entries};
pub use error::{Problem, SceneError};
pub use overrides::{Overrides, with_overrides};

use field::{FieldPath, chain_path};
use linkbots_sim::scene::Scene;
use linkbots_sim::{Plan, check_initial_overlap};
use read::Cx;
use std::path::Path;
use toml::Table;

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
        message: Box::new(Problem::CannotRead(e.to_string())),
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
    parse_document(text, file, name).map(|(scene, _)| scene)
}

/// [`parse`], also handing back the TOML document the scene was read from: a reader that needs
/// entries as written (a gap wall before it is split, an object's shape name:
/// [`wall_entries`]) takes them from it instead of parsing the text a second time.
pub fn parse_document(text: &str, file: &str, name: &str) -> Result<(Scene, Table), SceneError> {
    let root: Table = text.parse::<Table>().map_err(|e| {
        let line = e.span().map(|s| locate::line_of_offset(text, s.start));
        SceneError {
            file: file.into(),
            line,
            field: "(syntax)".into(),
            message: Box::new(Problem::Syntax(e.message().to_string())),
        }
    })?;
    let scene = from_document(&root, text, file, name)?;
    Ok((scene, root))
}

/// Validates a scene document that is already parsed (a sweep's point: the scene file with the
/// point's values set); `text` is the document's text, used only to put errors on lines.
pub fn from_document(
    root: &Table,
    text: &str,
    file: &str,
    name: &str,
) -> Result<Scene, SceneError> {
    let mut cx = Cx { text, file };
    let scene = cx.scene(root, name)?;
    let plan = Plan::compile(&scene);
    let lim = plan.stability_limit();
    if scene.integrator.dt >= lim.dt_max {
        return Err(cx.err(
            &FieldPath::key("integrator", "dt"),
            Problem::AboveStabilityLimit {
                dt: scene.integrator.dt,
                effect: lim.effect,
                dt_max: lim.dt_max,
            },
        ));
    }
    check_initial_overlap(&plan).map_err(|e| {
        cx.err(
            &chain_path(&scene, e.chain),
            Problem::InitialOverlap {
                chain: e.chain,
                detail: e.message,
            },
        )
    })?;
    Ok(scene)
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod messages;
