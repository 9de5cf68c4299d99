//! Running the check ensemble with one seed set and measuring every statistic of the spec with
//! the analysis crate (`linkbots_analysis::analyze::analyze_point`, `msd::ensemble_msd`): from
//! the point row (gaits, passage, channel speed, transport, leaving a curved surface, shape
//! modes), the run rows (the two-chain end states) or the tracks (MSD).

use crate::error::Error;
use crate::perturb::{Perturbation, apply};
use crate::spec::{Measure, Spec, Stat, two_chain_label};
use linkbots_analysis::analyze::{
    Analysis, Options as AnalysisOptions, PointOut, V, analyze_point,
};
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
        let written = sweep.seeds;
        sweep.seeds = seeds.seeds.unwrap_or(sweep.seeds * seeds.factor);
        sweep.base_seed = seeds.base_seed;
        sweep.full_tracks = scaled_full_tracks(sweep.full_tracks, written, sweep.seeds);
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
            created: None,
            cancel: None,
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
                    Measure::Passage
                    | Measure::ChannelSpeed
                    | Measure::TwoChain(_)
                    | Measure::LeaveSurface
                    | Measure::ArcLength => Some(Analysis::Escape),
                    Measure::Transport(_) => Some(Analysis::Transport),
                    Measure::ShapeAmplitude(_) => Some(Analysis::Shape),
                    Measure::Msd(_) => None,
                };
                if let Some(a) = a
                    && !only.contains(&a)
                {
                    only.push(a);
                }
            }
            let out = if only.is_empty() {
                PointOut::default()
            } else {
                let o = AnalysisOptions {
                    only,
                    ..AnalysisOptions::default()
                };
                analyze_point(&data, &o).map_err(|source| Error::PointAnalysis {
                    file: file.clone(),
                    point: p,
                    stats: here.iter().map(|&i| spec.stats[i].name.clone()).collect(),
                    source: Box::new(source),
                })?
            };
            for i in here {
                values[i] = Some(one(&spec.stats[i], &data, &out, &file)?);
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

/// The full-chain tracks of a sweep run with `now` seeds instead of the `written` ones: the same
/// fraction of the runs (rounded up), so a sweep that keeps every run's tracks (`full_tracks =
/// seeds`, what the shape-mode statistics need) keeps them for every run of the baseline's 4x
/// larger and the tests' reduced seed sets too.
pub fn scaled_full_tracks(full_tracks: u64, written: u64, now: u64) -> u64 {
    if written == 0 {
        return full_tracks;
    }
    let scaled =
        (u128::from(full_tracks.min(written)) * u128::from(now)).div_ceil(u128::from(written));
    u64::try_from(scaled).unwrap_or(u64::MAX)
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

/// k of n runs, with the binomial SE.
fn proportion(name: &str, k: u64, n: u64) -> Measured {
    let p = if n > 0 { k as f64 / n as f64 } else { f64::NAN };
    Measured {
        name: name.to_string(),
        value: p,
        se: (p * (1.0 - p) / n as f64).sqrt(),
        n,
        k: Some(k),
    }
}

/// One statistic from the point's analysis row, its run rows (the two-chain end states) or, for
/// the MSD, its tracks.
fn one(s: &Stat, data: &PointData, out: &PointOut, file: &str) -> Result<Measured, Error> {
    let row = &out.point;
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
        Ok(proportion(&s.name, k, n))
    };
    let mean_se = |c: &str, se: &str, n: f64| -> Result<Measured, Error> {
        Ok(Measured {
            name: s.name.clone(),
            value: get(c)?,
            se: get(se)?,
            n: n.max(0.0) as u64,
            k: None,
        })
    };
    let mean = |c: &str, n: f64| mean_se(c, &format!("{c}_se"), n);
    match &s.measure {
        Measure::Gait(g) => count(&format!("n_{g}"), "gait_classified"),
        Measure::GaitMean(c) => mean(c, get("gait_classified")?),
        Measure::Passage => count("passage_events", "passage_runs"),
        Measure::ChannelSpeed => mean("channel_speed", get("ok_runs")?),
        Measure::Transport(c) => count(&format!("n_{c}"), "transport_runs"),
        Measure::TwoChain(key) => {
            let label = two_chain_label(key);
            let outcomes: Vec<&str> = out
                .runs
                .iter()
                .filter_map(|r| {
                    r.iter().find_map(|(k, v)| match v {
                        V::S(t) if k == "two_chain_outcome" => Some(t.as_str()),
                        _ => None,
                    })
                })
                .collect();
            if outcomes.is_empty() {
                return Err(missing("two_chain_outcome"));
            }
            let n = outcomes.iter().filter(|&&o| o != "failed").count() as u64;
            let k = outcomes.iter().filter(|&&o| o == label).count() as u64;
            Ok(proportion(&s.name, k, n))
        }
        Measure::LeaveSurface => count("leave_surface_events", "leave_surface_runs"),
        Measure::ArcLength => mean("arc_length_before_leaving_cm", get("leave_surface_events")?),
        Measure::ShapeAmplitude(kind) => mean_se(
            &format!("{kind}_amplitude_cm"),
            &format!("{kind}_amplitude_se"),
            get("shape_runs")?,
        ),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_tracks_keep_their_fraction_of_the_runs() {
        assert_eq!(scaled_full_tracks(512, 512, 2048), 2048);
        assert_eq!(scaled_full_tracks(512, 512, 256), 256);
        assert_eq!(scaled_full_tracks(0, 1024, 4096), 0);
        assert_eq!(scaled_full_tracks(2, 1000, 4000), 8);
        assert_eq!(scaled_full_tracks(1, 1000, 10), 1);
        assert_eq!(scaled_full_tracks(5000, 1024, 4096), 4096);
    }
}
