//! The baseline file (`data/baseline/baseline.toml`): reference statistics with what made them.
//!
//! One TOML file, so a review of a baseline update is a readable diff: every value with its SE,
//! its ensemble size (and count for a probability), the seed set, the sweep and scene
//! fingerprints, the code version, and why it was made (with the history of earlier updates).

use crate::error::Error;
use crate::measure::{Measured, SweepRun};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Version of the file layout; a different one is refused with a message to regenerate.
pub const FORMAT: u32 = 1;

/// The file name inside the baseline directory.
pub const FILE: &str = "baseline.toml";

/// One earlier update.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct History {
    /// When (ISO 8601 UTC).
    pub created: String,
    /// Why.
    pub reason: String,
    /// With which code.
    pub code_version: String,
}

/// How one sweep of the baseline was run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepRecord {
    /// Sweep file, relative to the spec file.
    pub file: String,
    /// Fingerprint of the sweep as written (text, seeds, base seed, every resolved scene).
    pub sweep_fingerprint: String,
    /// Scene file.
    pub scene_file: String,
    /// FNV-1a of the scene file text.
    pub scene_fingerprint: String,
    /// Engine seed of every run: streams (base_seed, k).
    pub base_seed: u64,
    /// First seed index.
    pub seed_first: u64,
    /// Last seed index (inclusive).
    pub seed_last: u64,
    /// Sweep points.
    pub points: u64,
    /// Bot-steps simulated.
    pub bot_steps: u64,
    /// Runs that failed (left out of the statistics).
    pub failed_runs: u64,
}

/// One reference statistic.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StatRecord {
    /// Name (as in the spec).
    pub name: String,
    /// The test it is compared with: `fisher` (probability) or `z` (mean).
    pub test: String,
    /// Estimate.
    pub value: f64,
    /// Standard error.
    pub se: f64,
    /// Runs.
    pub n: u64,
    /// Runs with the outcome (probabilities only).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub k: Option<u64>,
}

impl StatRecord {
    /// The stored value as a measurement.
    pub fn measured(&self) -> Measured {
        Measured {
            name: self.name.clone(),
            value: self.value,
            se: self.se,
            n: self.n,
            k: self.k,
        }
    }
}

/// The whole file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Baseline {
    /// [`FORMAT`].
    pub format: u32,
    /// When it was made (ISO 8601 UTC).
    pub created: String,
    /// Why it was last updated.
    pub reason: String,
    /// The code that made it (`linkbots` version and source hashes of the crates).
    pub code_version: String,
    /// The check spec it was made from.
    pub spec: String,
    /// The spec's fingerprint (statistics, alpha, seed design).
    pub spec_fingerprint: String,
    /// Family-wise false-alarm rate of the check.
    pub alpha: f64,
    /// Earlier updates, oldest first.
    #[serde(default)]
    pub history: Vec<History>,
    /// The sweeps.
    pub sweep: Vec<SweepRecord>,
    /// The statistics, in spec order.
    pub stat: Vec<StatRecord>,
}

/// `--baseline` may name the directory or the file in it.
pub fn file_of(path: &Path) -> PathBuf {
    if path.extension().is_some_and(|e| e == "toml") {
        path.to_path_buf()
    } else {
        path.join(FILE)
    }
}

/// What to run to make a (new) baseline.
pub const UPDATE_HINT: &str = "run `linkbots baseline update --reason \"...\"` to make one";

/// Reads a baseline; a missing, malformed or other-format file is an error saying what to run.
pub fn read(path: &Path) -> Result<Baseline, Error> {
    let f = file_of(path);
    let text = std::fs::read_to_string(&f).map_err(|source| Error::NoBaseline {
        path: f.clone(),
        source,
    })?;
    let b: Baseline = toml::from_str(&text).map_err(|source| Error::MalformedBaseline {
        path: f.clone(),
        source,
    })?;
    if b.format != FORMAT {
        return Err(Error::BaselineFormat {
            path: f,
            format: b.format,
        });
    }
    Ok(b)
}

/// Writes a baseline atomically (`.partial`, then rename), creating the directory.
pub fn write(path: &Path, b: &Baseline) -> Result<PathBuf, Error> {
    let f = file_of(path);
    if let Some(d) = f.parent()
        && !d.as_os_str().is_empty()
    {
        std::fs::create_dir_all(d).map_err(|source| Error::CreateDir {
            path: d.to_path_buf(),
            source,
        })?;
    }
    let body = toml::to_string(b).map_err(Error::Serialise)?;
    let text = format!(
        "# Reference statistics of the CI check, written by `linkbots baseline update`; do not edit\n# by hand (docs/baseline.md). Regenerate with: linkbots baseline update --reason \"...\"\n\n{body}"
    );
    let tmp = f.with_extension("toml.partial");
    std::fs::write(&tmp, text).map_err(|source| Error::Write {
        path: tmp.clone(),
        source,
    })?;
    std::fs::rename(&tmp, &f).map_err(|source| Error::Write {
        path: f.clone(),
        source,
    })?;
    Ok(f)
}

/// The record of one run sweep.
pub fn sweep_record(r: &SweepRun) -> SweepRecord {
    SweepRecord {
        file: r.id.file.clone(),
        sweep_fingerprint: r.id.sweep_fingerprint.clone(),
        scene_file: r.id.scene_file.clone(),
        scene_fingerprint: r.id.scene_fingerprint.clone(),
        base_seed: r.base_seed,
        seed_first: 0,
        seed_last: r.seeds.saturating_sub(1),
        points: r.points as u64,
        bot_steps: r.bot_steps,
        failed_runs: r.failed_runs as u64,
    }
}
