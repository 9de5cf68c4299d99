//! The check specification (`pipelines/check/check.toml`): the family-wise rate, the seed sets
//! and the list of statistics, each tied to a sweep file, a point and a measure.

use crate::error::{Error, SpecProblem, StatProblem};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// What a statistic measures on one point of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub enum Measure {
    /// Fraction of the classified runs with this gait (`translation`, `oscillation`,
    /// `stationary`).
    Gait(String),
    /// A mean over runs from the gait analysis (`mean_speed`, `translation_speed`).
    GaitMean(String),
    /// Fraction of runs that passed every straight wall within the run.
    Passage,
    /// Mean |speed| along the channel.
    ChannelSpeed,
    /// Fraction of runs with this transport class of object 0.
    Transport(String),
    /// MSD of chain 0's centre bot at this lag (s).
    Msd(f64),
}

impl Measure {
    /// Whether the statistic is a probability (a count out of runs) rather than a mean.
    pub fn is_proportion(&self) -> bool {
        matches!(
            self,
            Measure::Gait(_) | Measure::Passage | Measure::Transport(_)
        )
    }

    /// A short stable text for fingerprints and tables.
    pub fn text(&self) -> String {
        match self {
            Measure::Gait(g) => format!("p_{g}"),
            Measure::GaitMean(c) => c.clone(),
            Measure::Passage => "passage".into(),
            Measure::ChannelSpeed => "channel_speed".into(),
            Measure::Transport(c) => format!("p_{c}"),
            Measure::Msd(l) => format!("msd@{l}s"),
        }
    }
}

/// One statistic of the check.
#[derive(Debug, Clone, PartialEq)]
pub struct Stat {
    /// Name shown in the table and stored in the baseline.
    pub name: String,
    /// Sweep file, relative to the spec file.
    pub sweep: String,
    /// Point index in that sweep.
    pub point: usize,
    /// What is measured.
    pub measure: Measure,
}

/// The parsed spec.
#[derive(Debug, Clone)]
pub struct Spec {
    /// The spec file.
    pub path: PathBuf,
    /// Family-wise false-alarm rate (Holm).
    pub alpha: f64,
    /// Engine seed of the baseline's runs.
    pub baseline_base_seed: u64,
    /// Engine seed of the check's runs at `--seeds-offset 0`.
    pub check_base_seed: u64,
    /// The baseline runs this many times the sweep's seeds.
    pub baseline_seeds_factor: u64,
    /// The statistics, in table order.
    pub stats: Vec<Stat>,
    /// Sweep files used, in first-use order (relative to the spec file).
    pub sweeps: Vec<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpec {
    alpha: f64,
    baseline_base_seed: u64,
    check_base_seed: u64,
    baseline_seeds_factor: u64,
    stat: Vec<RawStat>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStat {
    name: String,
    sweep: String,
    point: usize,
    measure: String,
    lag_s: Option<f64>,
}

/// The measures a `[[stat]]` may name, as listed in the message for an unknown one.
pub(crate) const MEASURES: &str = "p_translation, p_oscillation, p_stationary, mean_speed, translation_speed, passage, channel_speed, p_push, p_pull, p_pass, p_wrap, p_enclosure, p_none, msd (with lag_s)";

impl Spec {
    /// Reads and validates a spec file.
    pub fn load(path: &Path) -> Result<Spec, Error> {
        let bad = |problem: SpecProblem| Error::Spec {
            path: path.to_path_buf(),
            problem,
        };
        let text = std::fs::read_to_string(path).map_err(|e| bad(SpecProblem::Read(e)))?;
        let raw: RawSpec = toml::from_str(&text).map_err(|e| bad(SpecProblem::Toml(e)))?;
        if !(raw.alpha > 0.0 && raw.alpha < 0.5) {
            return Err(bad(SpecProblem::Alpha(raw.alpha)));
        }
        if raw.baseline_seeds_factor == 0 {
            return Err(bad(SpecProblem::SeedsFactor));
        }
        if raw.check_base_seed == raw.baseline_base_seed {
            return Err(bad(SpecProblem::SameSeeds(raw.check_base_seed)));
        }
        let mut stats = Vec::new();
        let mut sweeps: Vec<String> = Vec::new();
        for (i, s) in raw.stat.into_iter().enumerate() {
            let bad_stat = |problem: StatProblem| {
                bad(SpecProblem::Stat {
                    index: i,
                    name: s.name.clone(),
                    problem,
                })
            };
            let measure = match (s.measure.as_str(), s.lag_s) {
                ("msd", Some(l)) if l.is_finite() && l > 0.0 => Measure::Msd(l),
                ("msd", _) => return Err(bad_stat(StatProblem::MsdLag)),
                (_, Some(_)) => return Err(bad_stat(StatProblem::LagNotMsd)),
                ("p_translation" | "p_oscillation" | "p_stationary", None) => {
                    Measure::Gait(s.measure[2..].to_string())
                }
                ("mean_speed" | "translation_speed", None) => Measure::GaitMean(s.measure.clone()),
                ("passage", None) => Measure::Passage,
                ("channel_speed", None) => Measure::ChannelSpeed,
                ("p_push" | "p_pull" | "p_pass" | "p_wrap" | "p_enclosure" | "p_none", None) => {
                    Measure::Transport(s.measure[2..].to_string())
                }
                (m, None) => {
                    return Err(bad_stat(StatProblem::UnknownMeasure(m.to_string())));
                }
            };
            if stats.iter().any(|t: &Stat| t.name == s.name) {
                return Err(bad_stat(StatProblem::DuplicateName));
            }
            if !sweeps.contains(&s.sweep) {
                sweeps.push(s.sweep.clone());
            }
            stats.push(Stat {
                name: s.name,
                sweep: s.sweep,
                point: s.point,
                measure,
            });
        }
        if stats.is_empty() {
            return Err(bad(SpecProblem::NoStats));
        }
        Ok(Spec {
            path: path.to_path_buf(),
            alpha: raw.alpha,
            baseline_base_seed: raw.baseline_base_seed,
            check_base_seed: raw.check_base_seed,
            baseline_seeds_factor: raw.baseline_seeds_factor,
            stats,
            sweeps,
        })
    }

    /// A sweep file's path on disk.
    pub fn sweep_path(&self, rel: &str) -> PathBuf {
        self.path
            .parent()
            .unwrap_or_else(|| Path::new(""))
            .join(rel)
    }

    /// Fingerprint of what the statistics are (names, sweeps, points, measures, alpha, seed
    /// design): a baseline made for another list cannot be compared.
    pub fn fingerprint(&self) -> String {
        let mut parts = vec![format!(
            "alpha={} base={} check={} factor={}",
            self.alpha, self.baseline_base_seed, self.check_base_seed, self.baseline_seeds_factor
        )];
        for s in &self.stats {
            parts.push(format!(
                "{}|{}|{}|{}",
                s.name,
                s.sweep,
                s.point,
                s.measure.text()
            ));
        }
        let bytes: Vec<&[u8]> = parts.iter().map(|p| p.as_bytes()).collect();
        crate::fnv_hex(&bytes)
    }
}

/// A multi-line parser message on one line.
pub(crate) fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}
