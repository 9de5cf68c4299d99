//! Running the check ensemble with one seed set and measuring every statistic of the spec with
//! the analysis crate (`linkbots_analysis::analyze::analyze_point`, `msd::ensemble_msd`).

use crate::error::Error;
use crate::perturb::{Perturbation, apply};
use crate::spec::{Measure, Spec, Stat};
use linkbots_analysis::analyze::{Analysis, Options as AnalysisOptions, V, analyze_point};
use linkbots_analysis::msd::ensemble_msd;
use linkbots_analysis::point::{PointData, load};
use linkbots_ensemble::store::point_path;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One statistic measured on one sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    /// The statistic's name (from the spec).
    pub name: String,
    /// Estimate: a probability or a mean.
    pub value: f64,
    /// Its standard error (binomial sqrt(p(1-p)/n) for a probability, across runs for a mean).
    pub se: f64,
    /// Runs it is computed from.
    pub n: u64,
    /// For a probability, the number of runs with the outcome.
    pub k: Option<u64>,
}

/// The identity of a sweep of the check: what made the numbers, to refuse comparing numbers
/// made by different sweeps or scenes.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepId {
    /// Sweep file, relative to the spec file.
    pub file: String,
    /// `Sweep::fingerprint()` of the sweep as written (its text, seeds, base seed and every
    /// resolved scene), before the check replaces seeds.
    pub sweep_fingerprint: String,
    /// The scene file, as the sweep resolves it.
    pub scene_file: String,
    /// FNV-1a of the scene file's text.
    pub scene_fingerprint: String,
}

/// How one sweep was run.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRun {
    /// Which sweep.
    pub id: SweepId,
    /// Engine seed of every run.
    pub base_seed: u64,
    /// Seed indices 0..seeds at every point.
    pub seeds: u64,
    /// Points.
    pub points: usize,
    /// Bot-steps simulated.
    pub bot_steps: u64,
    /// Wall time of the ensemble and its analysis (s).
    pub seconds: f64,
    /// Runs that went non-finite (they are left out of the statistics, as in `analyze`).
    pub failed_runs: usize,
}

/// Which seeds to run.
#[derive(Debug, Clone, PartialEq)]
pub struct SeedSet {
    /// Engine seed of every run.
    pub base_seed: u64,
    /// Seeds per point: the sweep's `seeds` times this...
    pub factor: u64,
    /// ...or exactly this many (a reduced check for tests).
    pub seeds: Option<u64>,
}

/// Loads every sweep of the spec as written and returns their identities.
pub fn identify(spec: &Spec) -> Result<Vec<SweepId>, Error> {
    spec.sweeps
        .iter()
        .map(|rel| load_sweep(spec, rel).map(|(_, id)| id))
        .collect()
}

fn load_sweep(spec: &Spec, rel: &str) -> Result<(linkbots_ensemble::Sweep, SweepId), Error> {
    let path = spec.sweep_path(rel);
    let sweep = linkbots_ensemble::sweep::load(&path, None)?;
    let id = SweepId {
        file: rel.to_string(),
        sweep_fingerprint: sweep.fingerprint(),
        scene_file: sweep.scene_file.display().to_string(),
        scene_fingerprint: crate::fnv_hex(&[sweep.scene_file_text.as_bytes()]),
    };
    Ok((sweep, id))
}

/// A fresh scratch directory for one ensemble (removed by [`Scratch`]'s drop).
struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: &str) -> Scratch {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.subsec_nanos());
        let safe: String = tag
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
            .collect();
        Scratch(std::env::temp_dir().join(format!(
            "linkbots-check-{}-{nanos}-{safe}",
            std::process::id()
        )))
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Runs every sweep of the spec with `seeds` (and `perturb` applied to every scene) and
/// measures every statistic, in spec order. `note` receives one line per sweep.
pub fn measure(
    spec: &Spec,
    seeds: &SeedSet,
    perturb: &[Perturbation],
    threads: Option<usize>,
    note: &dyn Fn(&str),
) -> Result<(Vec<Measured>, Vec<SweepRun>), Error> {
    let mut values: Vec<Option<Measured>> = vec![None; spec.stats.len()];
    let mut runs = Vec::new();
    for rel in &spec.sweeps {
        let t0 = Instant::now();
        let (mut sweep, id) = load_sweep(spec, rel)?;
        let file = spec.sweep_path(rel).display().to_string();
        let mine: Vec<usize> = (0..spec.stats.len())
            .filter(|&i| spec.stats[i].sweep == *rel)
            .collect();
        for &i in &mine {
            let s = &spec.stats[i];
            if s.point >= sweep.points.len() {
                return Err(Error::NoPoint {
                    spec: spec.path.clone(),
                    stat: s.name.clone(),
                    point: s.point,
                    file: file.clone(),
                    points: sweep.points.len(),
                });
            }
        }
        sweep.seeds = seeds.seeds.unwrap_or(sweep.seeds * seeds.factor);
        sweep.base_seed = seeds.base_seed;
        let scene_file = sweep.scene_file.display().to_string();
        let scene_name = sweep
            .scene_file
            .file_stem()
            .map_or_else(|| "scene".into(), |s| s.to_string_lossy().into_owned());
        for p in &mut sweep.points {
            apply(p, perturb, &scene_file, &scene_name)?;
        }
        let dir = Scratch::new(rel);
        let opts = linkbots_ensemble::Options {
            threads,
            shard: None,
        };
        let summary = linkbots_ensemble::run(&sweep, &dir.0, &opts, &|_| {})?;
        let mut points: Vec<usize> = mine.iter().map(|&i| spec.stats[i].point).collect();
        points.sort_unstable();
        points.dedup();
        for p in points {
            let data = load(&point_path(&dir.0, p))?;
            let here: Vec<usize> = mine
                .iter()
                .copied()
                .filter(|&i| spec.stats[i].point == p)
                .collect();
            let mut only: Vec<Analysis> = Vec::new();
            for &i in &here {
                let a = match spec.stats[i].measure {
                    Measure::Gait(_) | Measure::GaitMean(_) => Some(Analysis::Gait),
                    Measure::Passage | Measure::ChannelSpeed => Some(Analysis::Escape),
                    Measure::Transport(_) => Some(Analysis::Transport),
                    Measure::Msd(_) => None,
                };
                if let Some(a) = a
                    && !only.contains(&a)
                {
                    only.push(a);
                }
            }
            let row = if only.is_empty() {
                Vec::new()
            } else {
                let o = AnalysisOptions {
                    only,
                    ..AnalysisOptions::default()
                };
                analyze_point(&data, &o)?.point
            };
            for i in here {
                values[i] = Some(one(&spec.stats[i], &data, &row, &file)?);
            }
        }
        let r = SweepRun {
            id,
            base_seed: sweep.base_seed,
            seeds: sweep.seeds,
            points: sweep.points.len(),
            bot_steps: summary.bot_steps,
            seconds: t0.elapsed().as_secs_f64(),
            failed_runs: summary.failed.len(),
        };
        note(&format!(
            "{rel}: {} point(s) x {} seeds, base seed {}: {:.2e} bot-steps, {} failed run(s), {:.1} s",
            r.points, r.seeds, r.base_seed, r.bot_steps as f64, r.failed_runs, r.seconds
        ));
        runs.push(r);
    }
    let mut out = Vec::with_capacity(values.len());
    for (i, v) in values.into_iter().enumerate() {
        out.push(v.ok_or_else(|| Error::NotMeasured {
            stat: spec.stats[i].name.clone(),
        })?);
    }
    Ok((out, runs))
}

fn col(row: &[(String, V)], name: &str) -> Option<f64> {
    row.iter()
        .find(|(k, _)| k == name)
        .and_then(|(_, v)| match v {
            V::F(f) => Some(*f),
            V::I(i) => Some(*i as f64),
            V::S(_) => None,
        })
}

/// One statistic from the point's analysis row (or, for the MSD, its tracks).
fn one(s: &Stat, data: &PointData, row: &[(String, V)], file: &str) -> Result<Measured, Error> {
    let missing = |c: &str| Error::NoColumn {
        file: file.to_string(),
        stat: s.name.clone(),
        point: s.point,
        column: c.to_string(),
        measure: s.measure.text(),
    };
    let get = |c: &str| col(row, c).ok_or_else(|| missing(c));
    let count = |k: &str, n: &str| -> Result<Measured, Error> {
        let (k, n) = (get(k)?.max(0.0) as u64, get(n)?.max(0.0) as u64);
        let p = if n > 0 { k as f64 / n as f64 } else { f64::NAN };
        Ok(Measured {
            name: s.name.clone(),
            value: p,
            se: (p * (1.0 - p) / n as f64).sqrt(),
            n,
            k: Some(k),
        })
    };
    let mean = |c: &str, n: f64| -> Result<Measured, Error> {
        Ok(Measured {
            name: s.name.clone(),
            value: get(c)?,
            se: get(&format!("{c}_se"))?,
            n: n.max(0.0) as u64,
            k: None,
        })
    };
    match &s.measure {
        Measure::Gait(g) => count(&format!("n_{g}"), "gait_classified"),
        Measure::GaitMean(c) => mean(c, get("gait_classified")?),
        Measure::Passage => count("passage_events", "passage_runs"),
        Measure::ChannelSpeed => mean("channel_speed", get("ok_runs")?),
        Measure::Transport(c) => count(&format!("n_{c}"), "transport_runs"),
        Measure::Msd(lag_s) => {
            let dtf = data.frame_dt();
            let lag = (lag_s / dtf).round() as usize;
            if !(lag >= 1 && lag < data.frames) {
                return Err(Error::MsdLag {
                    file: file.to_string(),
                    stat: s.name.clone(),
                    lag_s: *lag_s,
                    dt: dtf,
                    duration: data.duration(),
                });
            }
            let tracks: Vec<Vec<f64>> = (0..data.runs)
                .filter(|&r| data.status.get(r) == Some(&0))
                .map(|r| {
                    (0..data.frames)
                        .flat_map(|k| {
                            let c = data.centre_at(r, k, 0);
                            [c[0], c[1]]
                        })
                        .collect()
                })
                .collect();
            let (m, se) = ensemble_msd(&tracks, &[lag]);
            Ok(Measured {
                name: s.name.clone(),
                value: m.first().copied().unwrap_or(f64::NAN),
                se: se.first().copied().unwrap_or(f64::NAN),
                n: tracks.len() as u64,
                k: None,
            })
        }
    }
}

/// The default spec location relative to the repository root.
pub fn default_spec() -> &'static Path {
    Path::new("pipelines/check/check.toml")
}
