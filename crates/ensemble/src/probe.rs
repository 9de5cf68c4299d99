//! The engine probe: the code version of ensemble results, taken from what the engine and the
//! recorder produce rather than from the bytes of their sources.
//!
//! A pipeline stage must rerun when its results could change, and only then. Hashing the
//! sources of the engine crates made every edit (a comment, a progress counter, an attribute
//! reader) invalidate every ensemble of the study, about 50 minutes of recomputation for
//! nothing. Instead, [`code_version`] runs a fixed set of small probe sweeps (the scenes in
//! `crates/ensemble/probe/`, compiled into the binary) through the same path as `linkbots
//! ensemble run` ([`exec::run`], into a scratch directory): the scene parser, sweep
//! resolution, the engine, the block recorder, block files, their merge and the point-file
//! schema, written by the HDF5 writer. The version is the hash of
//! the bytes of every probe point file. Two builds share a version exactly when they write the
//! same bytes for every probe.
//!
//! The probe set runs every kernel of the engine (tested: [`kernels`] covers
//! [`linkbots_sim::Kernel::ALL`]), every integrator scheme, single and several walls, segments,
//! arcs and a closed arena, every object shape, two chains, free bots, jams and a gap narrower
//! than a bot, with the full-chain tracks of a block of 8 seeds at every frame (every 50
//! steps) and every seed's final state recorded, so a change of one bit of any kernel's result
//! on these runs reaches the hash (tested by one-ulp changes of the
//! parameters each kernel reads). What it cannot see: a change whose effect only shows in a
//! state none of the probes reaches (a path taken after 4 s, a scene shape none of them has).
//! `docs/performance.md`, "Code versions", lists the cases and the cost.

use crate::record::plan_point;
use crate::store::point_path;
use crate::{Error, exec, sweep};
use linkbots_sim::Kernel;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

/// One probe: a scene and the sweep lines that run it (seeds, events, grid).
#[derive(Debug, Clone)]
pub struct Probe {
    /// Name (the scene's file stem in `crates/ensemble/probe/`).
    pub name: &'static str,
    /// Scene file text.
    pub scene: String,
    /// Sweep file text, naming the scene as `NAME.toml`.
    pub sweep: String,
}

/// The sweep settings every probe shares: two blocks of 8 seeds (so the merge appends), the
/// first block's full tracks kept.
const COMMON: &str = "seeds = 16\nbase_seed = 7\nfull_tracks = 8\n";

/// Scene file texts and the sweep lines each adds to [`COMMON`].
const PROBES: &[(&str, &str, &str)] = &[
    (
        "wall",
        include_str!("../probe/wall.toml"),
        "[grid]\nlinkbot.0.theta_c = [40, 90]\n",
    ),
    ("paper-wall", include_str!("../probe/paper-wall.toml"), ""),
    (
        "substep-disc",
        include_str!("../probe/substep-disc.toml"),
        "",
    ),
    (
        "springs-two",
        include_str!("../probe/springs-two.toml"),
        "[events]\ntouch_distance = 0.2\nleave_distance = 0.5\n",
    ),
    (
        "gap-objects",
        include_str!("../probe/gap-objects.toml"),
        "[events]\nboundary_box = [[-6, -8], [8, 6]]\n",
    ),
    (
        "narrow-corner",
        include_str!("../probe/narrow-corner.toml"),
        "",
    ),
    (
        "arena-shapes",
        include_str!("../probe/arena-shapes.toml"),
        "",
    ),
    ("maze", include_str!("../probe/maze.toml"), ""),
    (
        "free-bots",
        include_str!("../probe/free-bots.toml"),
        "[events]\nboundary_radius = 2\n",
    ),
    ("inverted", include_str!("../probe/inverted.toml"), ""),
];

/// The probe set, as shipped.
pub fn probes() -> Vec<Probe> {
    PROBES
        .iter()
        .map(|&(name, scene, extra)| {
            // A probe without a grid runs its scene as it is: one empty point.
            let point = if extra.contains("[grid]") {
                ""
            } else {
                "[[point]]\n"
            };
            Probe {
                name,
                scene: scene.to_string(),
                sweep: format!("scene = \"{name}.toml\"\n{COMMON}{extra}{point}"),
            }
        })
        .collect()
}

/// The value of the `created` attribute in probe files: fixed, so the bytes depend on the code
/// alone.
const CREATED: &str = "probe";

/// Runs every probe and returns the hash of all their point files' bytes.
pub fn fingerprint(probes: &[Probe]) -> Result<String, Error> {
    let mut h = linkbots_fingerprint::Hasher::new();
    for pr in probes {
        for bytes in point_files(pr)? {
            h.write(&(bytes.len() as u64).to_le_bytes());
            h.write(&bytes);
        }
    }
    Ok(h.hex())
}

/// The probe sweep, resolved; its scene comes from `pr`, never from the file system.
fn resolve(pr: &Probe) -> Result<sweep::Sweep, Error> {
    let dir = Path::new("probe");
    let scene_path = dir.join(format!("{}.toml", pr.name));
    let read = |p: &Path| {
        if p == scene_path {
            Ok(pr.scene.clone())
        } else {
            Err(std::io::Error::new(
                std::io::ErrorKind::NotFound,
                "a probe sweep names only its own scene",
            ))
        }
    };
    sweep::parse_with(
        &pr.sweep,
        &dir.join(format!("{}.sweep.toml", pr.name)),
        None,
        &read,
    )
}

/// A scratch directory of this process, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new() -> Scratch {
        static NEXT: AtomicUsize = AtomicUsize::new(0);
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        Scratch(std::env::temp_dir().join(format!("linkbots-probe-{}-{n}", std::process::id())))
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The bytes of every point file of probe `pr`, written by [`exec::run`] exactly as `linkbots
/// ensemble run` writes them (blocks, merge), in a scratch directory, with the creation time
/// fixed. The sweep and scene paths recorded in the files are the probe's fixed names, not the
/// scratch directory's.
fn point_files(pr: &Probe) -> Result<Vec<Vec<u8>>, Error> {
    let sw = resolve(pr)?;
    let dir = Scratch::new();
    let opts = exec::Options {
        threads: Some(1),
        shard: None,
        created: Some(CREATED.into()),
        cancel: None,
    };
    exec::run(&sw, &dir.0, &opts, &|_| {})?;
    (0..sw.points.len())
        .map(|p| {
            let path = point_path(&dir.0, p);
            std::fs::read(&path).map_err(|source| Error::Io {
                path,
                action: "cannot read the probe's point file",
                source,
            })
        })
        .collect()
}

/// Every kernel some probe's plan runs.
pub fn kernels(probes: &[Probe]) -> Result<Vec<Kernel>, Error> {
    let mut out: Vec<Kernel> = Vec::new();
    for pr in probes {
        for point in &resolve(pr)?.points {
            for &k in &plan_point(point).0.kernels {
                if !out.contains(&k) {
                    out.push(k);
                }
            }
        }
    }
    Ok(out)
}

/// The code version of ensemble results made by this build: `engine-` and the
/// [`fingerprint`] of the shipped probes, computed once per process (about 0.1 s). An error
/// means a shipped probe no longer runs, which is a bug of this build.
pub fn code_version() -> Result<&'static str, &'static str> {
    static VERSION: OnceLock<Result<String, String>> = OnceLock::new();
    VERSION
        .get_or_init(|| {
            fingerprint(&probes())
                .map(|h| format!("engine-{h}"))
                .map_err(|e| {
                    format!("the engine probe behind the ensemble code version failed: {e}")
                })
        })
        .as_deref()
        .map_err(String::as_str)
}

#[cfg(test)]
mod tests;
