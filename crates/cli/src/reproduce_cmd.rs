//! `linkbots reproduce`: the pipeline manifest's stale stages, run with this binary's code.

use linkbots_pipeline::{Action, Manifest, Options, Stage};
use std::path::{Path, PathBuf};
use toml::Value;

/// Source hashes of the crates each stage kind runs (see build.rs).
fn code_version(kind: &str) -> String {
    let parts: &[&str] = match kind {
        "ensemble" => &[
            env!("LINKBOTS_CODE_SIM"),
            env!("LINKBOTS_CODE_SCENE"),
            env!("LINKBOTS_CODE_H5"),
            env!("LINKBOTS_CODE_ENSEMBLE"),
        ],
        "accuracy" => &[
            env!("LINKBOTS_CODE_SIM"),
            env!("LINKBOTS_CODE_SCENE"),
            env!("LINKBOTS_CODE_ACCURACY"),
        ],
        "analyze" => &[env!("LINKBOTS_CODE_ANALYSIS"), env!("LINKBOTS_CODE_H5")],
        "figure" => &[env!("LINKBOTS_CODE_REPORT"), env!("LINKBOTS_CODE_ANALYSIS")],
        _ => &["unknown"],
    };
    parts.join("-")
}

/// A stage parameter for the active profile: `key = {quick = 16, paper = 1000}` picks by
/// profile, a plain value applies to every profile, and the profile table is the fallback.
fn param(st: &Stage, profile_name: &str, profile: &toml::Table, key: &str) -> Option<Value> {
    match st.params.get(key) {
        Some(Value::Table(t)) => t.get(profile_name).cloned(),
        Some(v) => Some(v.clone()),
        None => profile.get(key).cloned(),
    }
}

fn number(v: Option<Value>, st: &Stage, key: &str) -> Result<Option<f64>, String> {
    match v {
        None => Ok(None),
        Some(Value::Integer(i)) => Ok(Some(i as f64)),
        Some(Value::Float(f)) => Ok(Some(f)),
        Some(other) => Err(format!(
            "stage \"{}\": {key} must be a number, found {}",
            st.name,
            other.type_str()
        )),
    }
}

fn run_stage(
    m: &Manifest,
    profile_name: &str,
    st: &Stage,
    profile: &toml::Table,
    outs: &[PathBuf],
) -> Result<(), String> {
    let input = |k: usize| -> Result<PathBuf, String> {
        st.inputs
            .get(k)
            .map(|p| m.resolve(p))
            .ok_or_else(|| format!("stage \"{}\" ({}) needs input {}", st.name, st.kind, k + 1))
    };
    match st.kind.as_str() {
        "ensemble" => {
            // inputs[0] is the sweep file; seeds and duration may be set per profile.
            let path = input(0)?;
            let text = std::fs::read_to_string(&path)
                .map_err(|e| format!("{}: cannot read sweep: {e}", path.display()))?;
            let mut doc: toml::Table = text
                .parse()
                .map_err(|e| format!("{}: not valid TOML: {e}", path.display()))?;
            if let Some(d) = number(param(st, profile_name, profile, "duration"), st, "duration")? {
                doc.insert("duration".into(), Value::Float(d));
            }
            let seeds =
                number(param(st, profile_name, profile, "seeds"), st, "seeds")?.map(|s| s as u64);
            let edited = doc.to_string();
            let sweep = linkbots_ensemble::sweep::parse(&edited, &path, seeds)
                .map_err(|e| e.to_string())?;
            crate::ensemble_cmd::run_loaded(&sweep, &outs[0], None, None)
        }
        "accuracy" => {
            let scene = input(0)?;
            let replicas = number(param(st, profile_name, profile, "replicas"), st, "replicas")?
                .unwrap_or(64.0);
            let duration = number(param(st, profile_name, profile, "duration"), st, "duration")?
                .unwrap_or(12.0);
            crate::accuracy(&scene, replicas as u64, duration, &outs[0])
        }
        other => Err(format!(
            "stage \"{}\": unknown kind \"{other}\"; known: ensemble, accuracy",
            st.name
        )),
    }
}

/// Runs (or, with `dry_run`, lists) the stale stages of a manifest.
pub fn run(manifest: &Path, profile: &str, jobs: usize, dry_run: bool) -> Result<(), String> {
    let m = linkbots_pipeline::load(manifest)?;
    if dry_run {
        println!("stage graph of {} (profile {profile}):", manifest.display());
        for i in m.order()? {
            let st = &m.stages[i];
            let up: Vec<&str> = m
                .upstream(i)
                .iter()
                .map(|&u| m.stages[u].name.as_str())
                .collect();
            println!(
                "  {} [{}]: {} -> {}{}",
                st.name,
                st.kind,
                st.inputs.join(", "),
                st.outputs.join(", "),
                if up.is_empty() {
                    String::new()
                } else {
                    format!("  (after {})", up.join(", "))
                }
            );
        }
    }
    let opts = Options {
        profile,
        jobs,
        dry_run,
        code_version: &code_version,
    };
    let exec =
        |st: &Stage, prof: &toml::Table, outs: &[PathBuf]| run_stage(&m, profile, st, prof, outs);
    let reports = linkbots_pipeline::reproduce(&m, &opts, &exec)?;
    let mut ran = 0;
    for r in &reports {
        match &r.action {
            Action::Fresh => println!("  {}: up to date", r.stage),
            Action::Run(why) => {
                ran += 1;
                println!(
                    "  {}: {} ({why})",
                    r.stage,
                    if dry_run { "would run" } else { "ran" }
                );
            }
        }
    }
    println!(
        "{}: {ran} of {} stage(s) {}",
        manifest.display(),
        reports.len(),
        if dry_run { "would run" } else { "ran" }
    );
    Ok(())
}
