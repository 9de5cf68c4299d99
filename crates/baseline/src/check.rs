//! `linkbots check` and `linkbots baseline update`: run the ensemble, compare with the baseline,
//! print the verdict.

use crate::error::{Error, PerturbProblem, Stale};
use crate::measure::{Measured, SeedSet, SweepRun, identify, measure};
use crate::perturb::Perturbation;
use crate::spec::Spec;
use crate::store::{self, Baseline, History, StatRecord};
use linkbots_stats::{fisher_exact, holm, normal_p, z_means, z_proportions};
use std::path::PathBuf;
use std::time::Instant;

/// Options of `linkbots check`.
#[derive(Debug, Clone)]
pub struct CheckOptions {
    /// The check spec (`pipelines/check/check.toml`).
    pub spec: PathBuf,
    /// The baseline directory or file.
    pub baseline: PathBuf,
    /// K of `--seeds-offset`: the check runs with engine seed `check_base_seed + K`.
    pub seeds_offset: u64,
    /// Seeds per point instead of the sweeps' (a reduced check, for tests).
    pub seeds: Option<u64>,
    /// Physical changes applied to every scene (power experiments).
    pub perturb: Vec<Perturbation>,
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// The running code's version (recorded and compared, for information).
    pub code_version: String,
}

/// Options of `linkbots baseline update`.
#[derive(Debug, Clone)]
pub struct UpdateOptions {
    /// The check spec.
    pub spec: PathBuf,
    /// Where to write.
    pub baseline: PathBuf,
    /// Why the baseline is regenerated (stored in its metadata).
    pub reason: String,
    /// Worker threads.
    pub threads: Option<usize>,
    /// The running code's version.
    pub code_version: String,
}

/// One line of the check table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Statistic.
    pub name: String,
    /// `fisher` or `z`.
    pub test: String,
    /// Baseline value.
    pub base: Measured,
    /// This run's value.
    pub now: Measured,
    /// Difference in standard errors (pooled for probabilities).
    pub z: f64,
    /// Two-sided p-value of the test.
    pub p: f64,
    /// Holm-adjusted p-value.
    pub p_holm: f64,
    /// `p_holm > alpha`.
    pub pass: bool,
}

/// The outcome of a check.
#[derive(Debug, Clone)]
pub struct CheckReport {
    /// One row per statistic, in spec order.
    pub rows: Vec<Row>,
    /// Family-wise false-alarm rate.
    pub alpha: f64,
    /// The check's engine seed.
    pub base_seed: u64,
    /// The baseline's engine seed.
    pub baseline_base_seed: u64,
    /// How each sweep ran.
    pub runs: Vec<SweepRun>,
    /// Things worth saying (code version differs, failed runs).
    pub notes: Vec<String>,
    /// Wall time (s).
    pub seconds: f64,
}

impl CheckReport {
    /// Whether every statistic passed.
    pub fn passed(&self) -> bool {
        self.rows.iter().all(|r| r.pass)
    }

    /// The statistics that failed.
    pub fn failures(&self) -> Vec<&Row> {
        self.rows.iter().filter(|r| !r.pass).collect()
    }

    /// The smallest Holm-adjusted p-value: the check fails at any family-wise level at or above
    /// it (what the false-alarm experiment records).
    pub fn min_p_holm(&self) -> f64 {
        self.rows.iter().map(|r| r.p_holm).fold(1.0, f64::min)
    }

    /// The table printed by `linkbots check`.
    pub fn table(&self) -> String {
        let w = self
            .rows
            .iter()
            .map(|r| r.name.len())
            .max()
            .unwrap_or(9)
            .max(9);
        let mut s = format!(
            "{:<w$}  {:<6}  {:>22}  {:>22}  {:>8}  {:>9}  {:>9}  verdict\n",
            "statistic", "test", "baseline", "now", "diff/SE", "p", "p (Holm)"
        );
        for r in &self.rows {
            s.push_str(&format!(
                "{:<w$}  {:<6}  {:>22}  {:>22}  {:>8.2}  {:>9.3e}  {:>9.3e}  {}\n",
                r.name,
                r.test,
                pm(&r.base),
                pm(&r.now),
                r.z,
                r.p,
                r.p_holm,
                if r.pass { "pass" } else { "FAIL" }
            ));
        }
        s
    }

    /// The table as CSV (for experiments over many seed sets).
    pub fn csv(&self) -> String {
        let mut s = String::from(
            "statistic,test,base_value,base_se,base_n,now_value,now_se,now_n,z,p,p_holm,pass\n",
        );
        for r in &self.rows {
            s.push_str(&format!(
                "\"{}\",{},{},{},{},{},{},{},{},{},{},{}\n",
                r.name,
                r.test,
                r.base.value,
                r.base.se,
                r.base.n,
                r.now.value,
                r.now.se,
                r.now.n,
                r.z,
                r.p,
                r.p_holm,
                r.pass
            ));
        }
        s
    }
}

fn sig(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 {
        "0".into()
    } else if !(1e-3..1e4).contains(&a) {
        format!("{x:.3e}")
    } else {
        let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        format!("{x:.digits$}")
    }
}

fn pm(m: &Measured) -> String {
    format!("{} ± {}", sig(m.value), sig(m.se))
}

/// Compares two samples statistic by statistic and applies Holm at `alpha`.
pub fn compare(base: &[Measured], now: &[Measured], alpha: f64) -> Vec<Row> {
    let mut rows: Vec<Row> = base
        .iter()
        .zip(now)
        .map(|(b, n)| {
            let (test, z, p) = match (b.k, n.k) {
                (Some(kb), Some(kn)) => (
                    "fisher",
                    z_proportions(kb, b.n, kn, n.n),
                    fisher_exact(kb, b.n, kn, n.n),
                ),
                _ => {
                    let z = z_means(b.value, b.se, n.value, n.se);
                    ("z", z, normal_p(z))
                }
            };
            Row {
                name: b.name.clone(),
                test: test.into(),
                base: b.clone(),
                now: n.clone(),
                z,
                p,
                p_holm: 1.0,
                pass: true,
            }
        })
        .collect();
    let p: Vec<f64> = rows.iter().map(|r| r.p).collect();
    for (r, a) in rows.iter_mut().zip(holm(&p)) {
        r.p_holm = a;
        r.pass = a > alpha;
    }
    rows
}

/// Refuses a baseline that was not made by this spec and these sweeps and scenes, with a
/// message saying what changed and what to run.
fn validate(spec: &Spec, b: &Baseline, file: &str) -> Result<(), Error> {
    let stale = |why: Stale| Error::Stale {
        file: file.to_string(),
        why,
    };
    if b.spec_fingerprint != spec.fingerprint() {
        return Err(stale(Stale::Spec {
            spec: spec.path.clone(),
            stored: b.spec_fingerprint.clone(),
            now: spec.fingerprint(),
        }));
    }
    let names: Vec<&str> = spec.stats.iter().map(|s| s.name.as_str()).collect();
    let stored: Vec<&str> = b.stat.iter().map(|s| s.name.as_str()).collect();
    if names != stored {
        return Err(stale(Stale::Stats {
            stored: stored.iter().map(|s| s.to_string()).collect(),
            now: names.iter().map(|s| s.to_string()).collect(),
        }));
    }
    for id in identify(spec)? {
        let Some(rec) = b.sweep.iter().find(|s| s.file == id.file) else {
            return Err(stale(Stale::NoSweep { sweep: id.file }));
        };
        if rec.scene_fingerprint != id.scene_fingerprint {
            return Err(stale(Stale::Scene {
                scene: id.scene_file,
                stored: rec.scene_fingerprint.clone(),
                now: id.scene_fingerprint,
                sweep: id.file,
            }));
        }
        if rec.sweep_fingerprint != id.sweep_fingerprint {
            return Err(stale(Stale::Sweep {
                sweep: id.file,
                stored: rec.sweep_fingerprint.clone(),
                now: id.sweep_fingerprint,
            }));
        }
    }
    Ok(())
}

/// Refuses a `--perturb SCENE:...` whose scene no sweep of the spec uses (a typo would
/// otherwise perturb nothing and pass).
fn check_scene_qualifiers(spec: &Spec, perturb: &[Perturbation]) -> Result<(), Error> {
    let mut known: Vec<String> = Vec::new();
    for id in identify(spec)? {
        let stem = std::path::Path::new(&id.scene_file)
            .file_stem()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        if !known.contains(&stem) {
            known.push(stem);
        }
    }
    for p in perturb {
        if let Some(sc) = &p.scene
            && !known.contains(sc)
        {
            return Err(Error::Perturb {
                text: p.text.clone(),
                problem: PerturbProblem::UnknownScene {
                    scene: sc.clone(),
                    known,
                },
            });
        }
    }
    Ok(())
}

/// `linkbots check`: runs the check ensemble with the check seed set and compares it with the
/// baseline. `note` receives progress lines. The verdict is in the report (`passed`).
pub fn run_check(o: &CheckOptions, note: &dyn Fn(&str)) -> Result<CheckReport, Error> {
    let t0 = Instant::now();
    let spec = Spec::load(&o.spec)?;
    let file = store::file_of(&o.baseline).display().to_string();
    let b = store::read(&o.baseline)?;
    validate(&spec, &b, &file)?;
    check_scene_qualifiers(&spec, &o.perturb)?;
    let base_seed = spec
        .check_base_seed
        .checked_add(o.seeds_offset)
        .ok_or(Error::SeedsOffset {
            offset: o.seeds_offset,
        })?;
    if let Some(s) = b.sweep.iter().find(|s| s.base_seed == base_seed) {
        return Err(Error::SeedsClash {
            offset: o.seeds_offset,
            seed: base_seed,
            sweep: s.file.clone(),
        });
    }
    let mut notes = Vec::new();
    if b.code_version != o.code_version {
        notes.push(format!(
            "note: the baseline was made by {}; this is {}",
            b.code_version, o.code_version
        ));
    }
    if !o.perturb.is_empty() {
        notes.push(format!(
            "note: perturbed physics (--perturb {}): this run is expected to fail",
            o.perturb
                .iter()
                .map(|p| p.text.as_str())
                .collect::<Vec<_>>()
                .join(" ")
        ));
    }
    let seeds = SeedSet {
        base_seed,
        factor: 1,
        seeds: o.seeds,
    };
    let (now, runs) = measure(&spec, &seeds, &o.perturb, o.threads, note)?;
    let failed: usize = runs.iter().map(|r| r.failed_runs).sum();
    if failed > 0 {
        notes.push(format!(
            "note: {failed} run(s) went non-finite and are left out of the statistics"
        ));
    }
    let base: Vec<Measured> = b.stat.iter().map(StatRecord::measured).collect();
    let rows = compare(&base, &now, spec.alpha);
    Ok(CheckReport {
        rows,
        alpha: spec.alpha,
        base_seed,
        baseline_base_seed: spec.baseline_base_seed,
        runs,
        notes,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// `linkbots baseline update`: runs the ensemble with the baseline's seed set and writes the
/// baseline (keeping the history of the previous file when it can be read).
pub fn run_update(o: &UpdateOptions, note: &dyn Fn(&str)) -> Result<(PathBuf, Baseline), Error> {
    let spec = Spec::load(&o.spec)?;
    let seeds = SeedSet {
        base_seed: spec.baseline_base_seed,
        factor: spec.baseline_seeds_factor,
        seeds: None,
    };
    let (values, runs) = measure(&spec, &seeds, &[], o.threads, note)?;
    let mut history = Vec::new();
    if let Ok(old) = store::read(&o.baseline) {
        history = old.history;
        history.push(History {
            created: old.created,
            reason: old.reason,
            code_version: old.code_version,
        });
    }
    let b = Baseline {
        format: store::FORMAT,
        created: linkbots_h5::now_iso8601(),
        reason: o.reason.clone(),
        code_version: o.code_version.clone(),
        spec: o.spec.display().to_string(),
        spec_fingerprint: spec.fingerprint(),
        alpha: spec.alpha,
        history,
        sweep: runs.iter().map(store::sweep_record).collect(),
        stat: values
            .iter()
            .map(|m| StatRecord {
                name: m.name.clone(),
                test: if m.k.is_some() { "fisher" } else { "z" }.into(),
                value: m.value,
                se: m.se,
                n: m.n,
                k: m.k,
            })
            .collect(),
    };
    let path = store::write(&o.baseline, &b)?;
    Ok((path, b))
}
