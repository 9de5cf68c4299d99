//! The study's stage kinds: what each kind of stage of a pipeline manifest runs, the code
//! version each records in the lock, and `linkbots reproduce` with the local executor.

use linkbots_pipeline::{Action, Options, Report, Stage};
use std::path::{Path, PathBuf};
use toml::Value;

/// The version of the code each stage kind runs: what a stage's lock entry records, so the
/// stage reruns when it changes. Ensemble results are versioned by what the engine produces on
/// a fixed probe set ([`linkbots_ensemble::probe`]): an edit of the engine crates that leaves
/// every probe's output the same (a comment, a progress counter, a reader) leaves every
/// ensemble fresh. The other kinds hash the sources of the crates they run (see build.rs):
/// they are cheap to rerun.
pub fn code_version(kind: &str) -> String {
    let engine = engine_version();
    let parts: &[&str] = match kind {
        "ensemble" => &[engine],
        "accuracy" => &[engine, env!("LINKBOTS_CODE_ACCURACY")],
        "analyze" => &[
            env!("LINKBOTS_CODE_ANALYSIS"),
            env!("LINKBOTS_CODE_H5"),
            env!("LINKBOTS_CODE_ENSEMBLE"),
            env!("LINKBOTS_CODE_STATS"),
        ],
        // The figure registry is in the figures crate (`registry.rs`): editing a caption or a
        // figure reruns the figures, not the ensembles.
        "figure" => &[
            env!("LINKBOTS_CODE_REPORT"),
            env!("LINKBOTS_CODE_ANALYSIS"),
            env!("LINKBOTS_CODE_FIGURES"),
            env!("LINKBOTS_CODE_TABLES"),
            env!("LINKBOTS_CODE_FORMATS"),
        ],
        "index" => &[env!("LINKBOTS_CODE_FIGURES")],
        // The movie stage lives in this crate's movie.rs, which reads runs through the formats
        // crate's replay and draws scenes with the figures' helpers.
        "movie" => &[
            env!("LINKBOTS_CODE_MOVIE"),
            env!("LINKBOTS_CODE_FIGURES"),
            env!("LINKBOTS_CODE_FORMATS"),
            MOVIE_CODE,
        ],
        "claims" => &[
            env!("LINKBOTS_CODE_CLAIMS"),
            env!("LINKBOTS_CODE_STATS"),
            env!("LINKBOTS_CODE_ANALYSIS"),
            env!("LINKBOTS_CODE_TABLES"),
        ],
        "design" => &[
            engine,
            env!("LINKBOTS_CODE_DESIGN"),
            env!("LINKBOTS_CODE_CLAIMS"),
            env!("LINKBOTS_CODE_ANALYSIS"),
            env!("LINKBOTS_CODE_STATS"),
            env!("LINKBOTS_CODE_TABLES"),
        ],
        _ => &["unknown"],
    };
    parts.join("-")
}

/// The code version `linkbots check` and `baseline update` record: the package version, the
/// engine's behavioural version (`linkbots_ensemble::probe`) and the source hash of the
/// analysis crate.
pub fn baseline_code_version() -> String {
    format!(
        "linkbots {} ({}, analysis {})",
        env!("CARGO_PKG_VERSION"),
        linkbots_ensemble::probe::code_version().unwrap_or("engine probe failed"),
        env!("LINKBOTS_CODE_ANALYSIS"),
    )
}

/// The engine probe's version, or the probe's error as text (which no lock entry of a working
/// build can hold, so nothing it versions is taken as fresh); [`check_engine_version`] turns the
/// error into a refusal before any stage runs.
fn engine_version() -> &'static str {
    match linkbots_ensemble::probe::code_version() {
        Ok(v) => v,
        Err(e) => e,
    }
}

/// Runs the engine probe once, up front: a build whose probe fails must not run stages.
pub fn check_engine_version() -> Result<&'static str, String> {
    linkbots_ensemble::probe::code_version().map_err(|e| format!("{e} (a bug of this build)"))
}

/// Hash of the movie stage and run-to-clip conversion (`movie.rs`).
const MOVIE_CODE: &str = {
    const SRC: &[u8] = include_bytes!("movie.rs");
    const HEX: [u8; 16] = linkbots_fingerprint::hex_digits(linkbots_fingerprint::fnv1a(SRC));
    match std::str::from_utf8(&HEX) {
        Ok(s) => s,
        Err(_) => "movie",
    }
};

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

/// The sweep an ensemble stage runs: its sweep file (`path`, inputs[0]) with the profile's
/// seeds, duration and scheme.
pub fn stage_sweep(
    profile_name: &str,
    st: &Stage,
    profile: &toml::Table,
    path: &Path,
) -> Result<linkbots_ensemble::Sweep, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read sweep: {e}", path.display()))?;
    let mut doc: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        let line = linkbots_message::line_at(&text, e.span().map_or(0, |s| s.start));
        format!("{}:{line}: not valid TOML: {}", path.display(), e.message())
    })?;
    if let Some(d) = number(param(st, profile_name, profile, "duration"), st, "duration")? {
        doc.insert("duration".into(), Value::Float(d));
    }
    let seeds = number(param(st, profile_name, profile, "seeds"), st, "seeds")?.map(|s| s as u64);
    if let Some(scheme) = param(st, profile_name, profile, "scheme") {
        set_scheme(&mut doc, scheme);
    }
    linkbots_ensemble::sweep::parse_document(doc, path, seeds).map_err(|e| e.to_string())
}

/// The pipeline owns an ensemble stage's directory. Its finished blocks are reused (an
/// interrupted reproduce resumes, a cluster array fills it in pieces) only when both the sweep
/// and the engine code that made them are unchanged; otherwise the old results go (the ensemble
/// refuses to mix sweeps, and results of old code must not be passed off as new). The code
/// version is kept in a file next to the point files.
pub fn prepare_ensemble_dir(sweep: &linkbots_ensemble::Sweep, out: &Path) -> Result<(), String> {
    let code = code_version("ensemble");
    let marker = out.join("code-version");
    let same_code = std::fs::read_to_string(&marker).is_ok_and(|c| c.trim() == code);
    let same_sweep = linkbots_ensemble::store::lock_fingerprint(out)
        .ok()
        .flatten()
        .is_some_and(|fp| fp == sweep.fingerprint());
    if out.exists() && !(same_code && same_sweep) {
        // Under the directory's writer lock, so results another process is still writing are
        // never deleted (it is refused instead), and the lock file itself stays: a new one
        // would be a new lock that the other process does not hold.
        let _writer = linkbots_ensemble::store::hold(out, false).map_err(|e| e.to_string())?;
        let clear = || -> std::io::Result<()> {
            for e in std::fs::read_dir(out)? {
                let p = e?.path();
                if p.file_name()
                    .is_some_and(|n| n == linkbots_ensemble::store::WRITER)
                {
                    continue;
                }
                if p.is_dir() {
                    std::fs::remove_dir_all(&p)?;
                } else {
                    std::fs::remove_file(&p)?;
                }
            }
            Ok(())
        };
        clear().map_err(|e| {
            format!(
                "{}: cannot clear the results of the previous sweep or code: {e}",
                out.display()
            )
        })?;
    }
    std::fs::create_dir_all(out).map_err(|e| format!("{}: cannot create: {e}", out.display()))?;
    // Written only when it changes, and whole (temporary name, then rename): a kill while it is
    // written must not leave an empty marker, which the next run would read as other code and
    // answer by deleting every finished block.
    if same_code && same_sweep {
        return Ok(());
    }
    linkbots_formats::write_atomic(&marker, code.as_bytes())
}

/// Runs one stage with the paths the pipeline resolved for this profile (`ins` in the stage's
/// order, sources under the root and what stages make under the work directory).
pub fn run_stage(
    profile_name: &str,
    st: &Stage,
    profile: &toml::Table,
    ins: &[PathBuf],
    outs: &[PathBuf],
) -> Result<(), String> {
    let input = |k: usize| -> Result<PathBuf, String> {
        ins.get(k)
            .cloned()
            .ok_or_else(|| format!("stage \"{}\" ({}) needs input {}", st.name, st.kind, k + 1))
    };
    match st.kind.as_str() {
        "ensemble" => {
            let sweep = stage_sweep(profile_name, st, profile, &input(0)?)?;
            prepare_ensemble_dir(&sweep, &outs[0])?;
            crate::ensemble::run_loaded(&sweep, &outs[0], None, None)
        }
        "accuracy" => {
            let scene = input(0)?;
            let replicas = number(param(st, profile_name, profile, "replicas"), st, "replicas")?
                .unwrap_or(64.0);
            let duration = number(param(st, profile_name, profile, "duration"), st, "duration")?
                .unwrap_or(12.0);
            crate::accuracy::run(&scene, replicas as u64, duration, &outs[0])
        }
        "analyze" => {
            // inputs[0] is an ensemble directory, outputs[0] its tables directory; the defaults
            // of `linkbots analyze` (docs/analysis.md), so the tables match the command's.
            let dir = input(0)?;
            let out = outs
                .first()
                .ok_or_else(|| format!("stage \"{}\" (analyze) needs an output", st.name))?;
            let rep =
                linkbots_analysis::analyze_dir(&dir, out, &linkbots_analysis::Options::default())
                    .map_err(|e| e.to_string())?;
            // One line per distinct note: the same "does not apply" note comes once per point
            // file, which would bury the pipeline's progress lines.
            let mut seen: Vec<&str> = Vec::new();
            for n in &rep.notes {
                let msg = n.split_once(".h5: ").map_or(n.as_str(), |(_, m)| m);
                if !seen.contains(&msg) {
                    seen.push(msg);
                    eprintln!("note: {}: {msg}", st.name);
                }
            }
            Ok(())
        }
        "figure" => {
            // `figure = "NAME"` picks the generator (`linkbots_figures::registry`); inputs are the tables and
            // ensemble directories it reads, outputs its PNG, SVG and caption.
            let name = match st.params.get("figure") {
                Some(Value::String(s)) => s.clone(),
                _ => {
                    return Err(format!(
                        "stage \"{}\": figure stages need `figure = \"NAME\"` (one of {})",
                        st.name,
                        linkbots_figures::registry::names().join(", ")
                    ));
                }
            };
            linkbots_figures::registry::make(&name, ins, outs, profile_name)
                .map(|_| ())
                .map_err(|e| format!("figure {name}: {e}"))
        }
        "index" => {
            // inputs: the figures' caption files (`.md`), in page order; output: the index page.
            let out = outs
                .first()
                .ok_or_else(|| format!("stage \"{}\" (index) needs an output", st.name))?;
            linkbots_figures::registry::index(ins, out, profile_name)
        }
        "claims" => {
            // inputs: the claims file, then every tables directory it reads (one parent: the
            // tables root); `compare` inputs after `tables = N` entries are another reading's
            // tables (e.g. the literal scheme). outputs: the page and the CSV.
            crate::claims::stage(st, ins, outs, profile_name)
        }
        "movie" => crate::movie::stage(st, ins, outs),
        // inputs: the goal file, then optionally the error model; output: the report directory.
        "design" => crate::design::stage(
            st,
            ins,
            outs,
            param(st, profile_name, profile, "budget").as_ref(),
            param(st, profile_name, profile, "grid").as_ref(),
        ),
        other => Err(format!(
            "stage \"{}\": unknown kind \"{other}\"; known: ensemble, accuracy, analyze, figure, index, claims, movie, design",
            st.name
        )),
    }
}

/// What `linkbots reproduce` was asked to do, besides the manifest.
pub struct Run<'a> {
    /// Profile name.
    pub profile: &'a str,
    /// Stages run at once.
    pub jobs: usize,
    /// List the graph and what would run; run nothing.
    pub dry_run: bool,
    /// `--workdir`: replaces the profile's work directory.
    pub workdir: Option<&'a Path>,
    /// `--only`: these stages and what they depend on.
    pub only: &'a [String],
}

/// An ensemble stage's `scheme = "paper"`: every point of the sweep runs that integrator
/// scheme (the literal reading of the paper, docs/model.md), as a one-value grid axis or a key
/// of each listed point. The sweep file stays the one source of the scene and its parameters.
fn set_scheme(doc: &mut toml::Table, scheme: Value) {
    let set = |t: &mut toml::Table, v: Value| {
        let it = t
            .entry("integrator")
            .or_insert_with(|| Value::Table(toml::Table::new()));
        if let Value::Table(it) = it {
            it.insert("scheme".into(), v);
        }
    };
    if let Some(Value::Table(grid)) = doc.get_mut("grid") {
        set(grid, Value::Array(vec![scheme]));
    } else if let Some(Value::Array(points)) = doc.get_mut("point") {
        for p in points.iter_mut() {
            if let Value::Table(t) = p {
                set(t, scheme.clone());
            }
        }
    }
}

/// Runs (or, with `dry_run`, lists) the stale stages of a manifest. First says where the profile
/// reads sources, writes outputs and keeps its lock, so a log shows which copy of the study a run
/// touched.
pub fn run(manifest: &Path, args: &Run) -> Result<(), String> {
    reproduce(manifest, args).map(|_| ())
}

/// [`run`], returning what happened to each stage.
pub fn reproduce(manifest: &Path, args: &Run) -> Result<Vec<Report>, String> {
    let m = linkbots_pipeline::load(manifest).map_err(|e| e.to_string())?;
    let &Run {
        profile,
        jobs,
        dry_run,
        workdir: asked,
        only,
    } = args;
    let workdir = m.workdir(profile, asked);
    let workdir = workdir.as_deref();
    println!(
        "profile {profile}: sources from {}, outputs to {}, lock {}",
        m.root.display(),
        workdir.unwrap_or(&m.root).display(),
        m.lock_path(profile, workdir).display()
    );
    println!("ensemble code version {}", check_engine_version()?);
    if dry_run {
        println!("stage graph of {} (profile {profile}):", manifest.display());
        for i in m.order().map_err(|e| e.to_string())? {
            let st = &m.stages[i];
            let up: Vec<&str> = m
                .upstream(i)
                .iter()
                .map(|&u| m.stages[u].name.as_str())
                .collect();
            let (ins, outs) = m.paths(st, workdir);
            let list = |v: &[PathBuf]| {
                v.iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            println!(
                "  {} [{}]: {} -> {}{}",
                st.name,
                st.kind,
                list(&ins),
                list(&outs),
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
        workdir: asked,
        only,
        code_version: &code_version,
    };
    let exec = |st: &Stage, prof: &toml::Table, ins: &[PathBuf], outs: &[PathBuf]| {
        run_stage(profile, st, prof, ins, outs)
    };
    let reports = linkbots_pipeline::reproduce(&m, &opts, &exec).map_err(|e| e.to_string())?;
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
    Ok(reports)
}
