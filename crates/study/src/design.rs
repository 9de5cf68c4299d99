//! `linkbots design` and the pipeline's `design` stage around `linkbots_design` (the goal file,
//! the search, the certification and the report).

use linkbots_claims::correction::ErrorModel;
use linkbots_pipeline::Stage;
use std::path::{Path, PathBuf};

fn model(path: Option<&Path>) -> Result<Option<ErrorModel>, String> {
    let default = Path::new("data/labels/error-model.csv");
    match path {
        Some(p) => ErrorModel::read(p).map(Some).map_err(|e| e.to_string()),
        None if default.exists() => ErrorModel::read(default)
            .map(Some)
            .map_err(|e| e.to_string()),
        None => Ok(None),
    }
}

fn budget(v: f64) -> Result<u64, String> {
    if (1.0..1e18).contains(&v) {
        Ok(v as u64)
    } else {
        Err(format!("--budget {v}: expected bot-steps in [1, 1e18)"))
    }
}

fn go(
    goal: &Path,
    budget: u64,
    out: &Path,
    threads: Option<usize>,
    model: Option<ErrorModel>,
    grid: Option<u64>,
) -> Result<(), String> {
    let g = linkbots_design::load(goal).map_err(|e| e.to_string())?;
    let opts = linkbots_design::Options {
        budget,
        error_model: model,
        code_version: results_version(),
    };
    let say = |l: &str| eprintln!("design: {l}");
    let (o, _) = linkbots_design::run_engine(&g, out, &opts, threads, grid, &say)
        .map_err(|e| e.to_string())?;
    match o.answer() {
        Some(a) => println!("{}: {}", goal.display(), g.space.label(a.design)),
        None => println!("{}: no design meets every target", goal.display()),
    }
    println!(
        "search {:.3e} + certification {:.3e} bot-steps; report {}",
        o.search.bot_steps as f64,
        o.certify_bot_steps as f64,
        out.join("design.md").display()
    );
    Ok(())
}

/// The code that decides a design batch's tally: the engine (its probe version), the point
/// files and their analysis, and the claims' conditions. The design crate's own version is in
/// the stage's (its report), not here: a report edit keeps the tallies.
fn results_version() -> String {
    format!(
        "{}-{}-{}",
        crate::kinds::code_version("ensemble"),
        crate::kinds::code_version("analyze"),
        env!("LINKBOTS_CODE_CLAIMS")
    )
}

/// `linkbots design GOAL --budget N --out DIR`: `budget` in bot-steps, `error_model` (default
/// data/labels/error-model.csv when it exists) for corrected class probabilities, `grid` seeds
/// to also run every design at (the reference grid).
pub fn run(
    goal: &Path,
    budget_steps: f64,
    out: &Path,
    threads: Option<usize>,
    error_model: Option<&Path>,
    grid: Option<u64>,
) -> Result<(), String> {
    let m = model(error_model)?;
    go(goal, budget(budget_steps)?, out, threads, m, grid)
}

/// The `design` stage: inputs the goal file, then optionally the error model; output the
/// report directory; `budget = N` (bot-steps) in the stage or its profile, and optionally
/// `grid = SEEDS` (also run every design at SEEDS seeds and compare).
pub fn stage(
    st: &Stage,
    ins: &[PathBuf],
    outs: &[PathBuf],
    budget_param: Option<&toml::Value>,
    grid_param: Option<&toml::Value>,
) -> Result<(), String> {
    let goal = ins.first().ok_or_else(|| {
        format!(
            "stage \"{}\" (design) needs the goal file as input",
            st.name
        )
    })?;
    let out = outs
        .first()
        .ok_or_else(|| format!("stage \"{}\" (design) needs an output directory", st.name))?;
    let b = match budget_param {
        Some(toml::Value::Integer(v)) => *v as f64,
        Some(toml::Value::Float(v)) => *v,
        _ => {
            return Err(format!(
                "stage \"{}\" (design) needs `budget = BOT_STEPS`",
                st.name
            ));
        }
    };
    let m = match ins.get(1) {
        Some(p) => Some(ErrorModel::read(p).map_err(|e| e.to_string())?),
        None => None,
    };
    let grid = match grid_param {
        None => None,
        Some(toml::Value::Integer(v)) if *v >= 1 => Some(*v as u64),
        Some(v) => {
            return Err(format!(
                "stage \"{}\" (design): `grid` must be a seed count >= 1, found {v}",
                st.name
            ));
        }
    };
    go(goal, budget(b)?, out, None, m, grid)
}
