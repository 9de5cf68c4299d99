//! `linkbots check` and `linkbots baseline update`: the statistical regression check
//! (`crates/baseline`, `docs/baseline.md`).

use clap::{Args, Subcommand};
use linkbots_baseline::perturb::Perturbation;
use linkbots_baseline::{CheckOptions, UpdateOptions, run_check, run_update};
use std::path::PathBuf;

/// `linkbots check`.
#[derive(Args)]
pub struct CheckArgs {
    /// Baseline directory (holding baseline.toml) or file.
    #[arg(long, default_value = "data/baseline")]
    baseline: PathBuf,
    /// Check spec: the statistics and the sweeps that measure them.
    #[arg(long, default_value = "pipelines/check/check.toml")]
    spec: PathBuf,
    /// Another independent check seed set: engine seed check_base_seed + K.
    #[arg(long, default_value_t = 0)]
    seeds_offset: u64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Also write the table as CSV to this file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Seeds per point instead of the sweeps' (a reduced, less powerful check for tests).
    #[arg(long, hide = true)]
    seeds: Option<u64>,
    /// Perturb the physics of every scene (PATH+X, PATH-X, PATH*X, PATH=VALUE; a `*` segment is
    /// every entry there, e.g. linkbot.*.alpha_s+3), to measure the check's power; repeatable.
    #[arg(long, hide = true)]
    perturb: Vec<String>,
}

/// `linkbots baseline ...`.
#[derive(Args)]
pub struct BaselineArgs {
    #[command(subcommand)]
    cmd: BaselineCmd,
}

#[derive(Subcommand)]
enum BaselineCmd {
    /// Regenerate the baseline with the baseline seed set and record why.
    Update {
        /// Why the baseline changes (stored in its metadata).
        #[arg(long, default_value = "(no reason given)")]
        reason: String,
        /// Baseline directory (holding baseline.toml) or file.
        #[arg(long, default_value = "data/baseline")]
        baseline: PathBuf,
        /// Check spec.
        #[arg(long, default_value = "pipelines/check/check.toml")]
        spec: PathBuf,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
    },
}

fn note(line: &str) {
    eprintln!("check: {line}");
}

/// Runs `linkbots check`; a failed statistic is an error (non-zero exit).
pub fn check(a: CheckArgs) -> Result<(), String> {
    let perturb = a
        .perturb
        .iter()
        .map(|s| Perturbation::parse(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    let o = CheckOptions {
        spec: a.spec,
        baseline: a.baseline,
        seeds_offset: a.seeds_offset,
        seeds: a.seeds,
        perturb,
        threads: a.threads,
        code_version: linkbots_study::kinds::baseline_code_version(),
    };
    let r = run_check(&o, &note).map_err(|e| e.to_string())?;
    for n in &r.notes {
        eprintln!("{n}");
    }
    print!("{}", r.table());
    if let Some(p) = &a.csv {
        std::fs::write(p, r.csv()).map_err(|e| format!("{}: cannot write: {e}", p.display()))?;
    }
    let m = r.rows.len();
    println!(
        "check: {m} statistics, engine seed {} (baseline {}), family-wise false-alarm rate {} (Holm over {m}); smallest Holm p = {:.3e}; {:.0} s",
        r.base_seed,
        r.baseline_base_seed,
        r.alpha,
        r.min_p_holm(),
        r.seconds
    );
    if r.passed() {
        println!("check: PASS");
        Ok(())
    } else {
        let names: Vec<&str> = r.failures().iter().map(|f| f.name.as_str()).collect();
        Err(format!(
            "check FAILED: {} of {m} statistics differ from the baseline: {}. If the physics change is intended, run `linkbots baseline update --reason \"...\"` and commit data/baseline",
            names.len(),
            names.join("; ")
        ))
    }
}

/// Runs `linkbots baseline update`.
pub fn baseline(a: BaselineArgs) -> Result<(), String> {
    match a.cmd {
        BaselineCmd::Update {
            reason,
            baseline,
            spec,
            threads,
        } => {
            let o = UpdateOptions {
                spec,
                baseline,
                reason,
                threads,
                code_version: linkbots_study::kinds::baseline_code_version(),
            };
            let (path, b) = run_update(&o, &note).map_err(|e| e.to_string())?;
            println!(
                "wrote {} ({} statistics, reason: {})",
                path.display(),
                b.stat.len(),
                b.reason
            );
            Ok(())
        }
    }
}
