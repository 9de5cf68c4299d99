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
    /// Fraction of the non-failed runs of a two-chain barrier scene with this end state
    /// (`two_chain_outcome`: `both`, `neither`, `chain_0_only`, `chain_1_only`).
    TwoChain(String),
    /// Fraction of the runs that touched an arc obstacle and left its surface within the run.
    LeaveSurface,
    /// Mean arc length travelled along an arc obstacle before leaving it (runs that left).
    ArcLength,
    /// Mean per-run RMS amplitude of chain 0's strongest shape mode of this kind (`breathing`,
    /// `flapping`), from its full-chain tracks.
    ShapeAmplitude(String),
}

/// The `two_chain_outcome` label of a [`Measure::TwoChain`] key.
pub fn two_chain_label(key: &str) -> String {
    key.replace('_', " ")
}

impl Measure {
    /// Whether the statistic is a probability (a count out of runs) rather than a mean.
    pub fn is_proportion(&self) -> bool {
        matches!(
            self,
            Measure::Gait(_)
                | Measure::Passage
                | Measure::Transport(_)
                | Measure::TwoChain(_)
                | Measure::LeaveSurface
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
            Measure::TwoChain(o) => format!("p_{o}"),
            Measure::LeaveSurface => "p_leave_surface".into(),
            Measure::ArcLength => "arc_length_before_leaving".into(),
            Measure::ShapeAmplitude(k) => format!("{k}_amplitude"),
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
pub(crate) const MEASURES: &str = "p_translation, p_oscillation, p_stationary, mean_speed, translation_speed, passage, channel_speed, p_push, p_pull, p_pass, p_wrap, p_enclosure, p_none, msd (with lag_s), p_both, p_neither, p_chain_0_only, p_chain_1_only, p_leave_surface, arc_length_before_leaving, breathing_amplitude, flapping_amplitude";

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
                ("p_both" | "p_neither" | "p_chain_0_only" | "p_chain_1_only", None) => {
                    Measure::TwoChain(s.measure[2..].to_string())
                }
                ("p_leave_surface", None) => Measure::LeaveSurface,
                ("arc_length_before_leaving", None) => Measure::ArcLength,
                ("breathing_amplitude" | "flapping_amplitude", None) => {
                    Measure::ShapeAmplitude(s.measure.trim_end_matches("_amplitude").to_string())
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

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn load(stats: &str) -> Result<Spec, Error> {
        let dir = std::env::temp_dir().join(format!("linkbots-spec-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(format!("{}.toml", stats.len()));
        std::fs::write(
            &path,
            format!(
                "alpha = 0.01\nbaseline_base_seed = 1\ncheck_base_seed = 2\nbaseline_seeds_factor = 4\n{stats}"
            ),
        )
        .unwrap();
        let s = Spec::load(&path);
        let _ = std::fs::remove_file(&path);
        s
    }

    fn stat(name: &str, measure: &str) -> String {
        format!(
            "[[stat]]\nname = \"{name}\"\nsweep = \"s.toml\"\npoint = 0\nmeasure = \"{measure}\"\n"
        )
    }

    #[test]
    fn the_new_measures_parse_and_keep_their_names() {
        let cases = [
            ("p_both", Measure::TwoChain("both".into()), true),
            ("p_neither", Measure::TwoChain("neither".into()), true),
            (
                "p_chain_1_only",
                Measure::TwoChain("chain_1_only".into()),
                true,
            ),
            ("p_leave_surface", Measure::LeaveSurface, true),
            ("arc_length_before_leaving", Measure::ArcLength, false),
            (
                "breathing_amplitude",
                Measure::ShapeAmplitude("breathing".into()),
                false,
            ),
            (
                "flapping_amplitude",
                Measure::ShapeAmplitude("flapping".into()),
                false,
            ),
        ];
        let text: String = cases.iter().map(|(m, _, _)| stat(m, m)).collect();
        let spec = load(&text).unwrap();
        for ((m, want, prop), got) in cases.iter().zip(&spec.stats) {
            assert_eq!(&got.measure, want, "{m}");
            assert_eq!(got.measure.text(), *m);
            assert_eq!(got.measure.is_proportion(), *prop, "{m}");
        }
        assert_eq!(two_chain_label("chain_0_only"), "chain 0 only");
        assert_eq!(two_chain_label("both"), "both");
    }

    #[test]
    fn an_unknown_measure_names_the_stat_and_the_allowed_ones() {
        let e = load(&stat("x", "p_chain_2_only")).unwrap_err().to_string();
        for want in [
            "stat[0] (x)",
            "\"p_chain_2_only\"",
            "p_neither",
            "p_leave_surface",
            "arc_length_before_leaving",
            "flapping_amplitude",
        ] {
            assert!(e.contains(want), "{want}: {e}");
        }
        let e = load(&format!(
            "{}lag_s = 1.0\n",
            stat("y", "breathing_amplitude")
        ))
        .unwrap_err()
        .to_string();
        assert!(e.contains("lag_s is only for measure = \"msd\""), "{e}");
    }
}
