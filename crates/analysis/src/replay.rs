//! One run of an ensemble point in full: every bot and object at every recorded frame, read from
//! the point file's full-chain tracks where the run has them (seed index below `full_tracks`),
//! and otherwise simulated again from the file's own scene and seed. A run is fully determined
//! by (scene, parameters, seed), and a replica runs the same alone as in a batch, so the
//! re-simulated run is bit-identical to the one the ensemble ran (`tests/ensemble.rs` checks
//! this against recorded tracks). `linkbots inspect` draws from it; a movie or viewer command
//! should too.

use crate::error::{DatasetProblem, Error};
use linkbots_h5::{Attr, H5Reader};
use linkbots_sim::{Plan, Scene, run_one};
use std::path::Path;

/// Where a [`FullRun`]'s frames came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// The point file's `/full` tracks.
    Recorded,
    /// Simulated again from the file's scene and seed.
    Resimulated,
}

/// Every bot and object of one run at every recorded frame.
#[derive(Debug, Clone, PartialEq)]
pub struct FullRun {
    /// The point's resolved scene (from the file's `scene_text`).
    pub scene: Scene,
    /// Seed index of the run within the point.
    pub seed: u64,
    /// Time of every frame (s).
    pub time: Vec<f64>,
    /// Bot positions per frame, in scene order (chain after chain), `[frame][bot]`; NaN after
    /// a run that went non-finite.
    pub bots: Vec<Vec<[f64; 2]>>,
    /// Bot headings per frame (rad).
    pub heading: Vec<Vec<f64>>,
    /// Object poses per frame, `[frame][object]` = x, y (cm), angle (rad).
    pub objects: Vec<Vec<[f64; 3]>>,
    /// Recorded or re-simulated.
    pub source: Source,
}

impl FullRun {
    /// Number of frames.
    pub fn frames(&self) -> usize {
        self.time.len()
    }
}

fn int_attr(r: &H5Reader, name: &str, path: &Path) -> Result<i64, Error> {
    match r.attr("", name) {
        Ok(Attr::I64(v)) => Ok(v),
        _ => Err(Error::NotAPointFile {
            path: path.to_path_buf(),
            attribute: name.to_string(),
            integer: true,
        }),
    }
}

/// Loads seed index `seed` of the point file `path`: its recorded full tracks when the file has
/// them and `resimulate` is false, otherwise a new simulation of the run.
pub fn load_run(path: &Path, seed: u64, resimulate: bool) -> Result<FullRun, Error> {
    let shown = path.display().to_string();
    let r = H5Reader::open(path).map_err(|source| Error::Hdf5 {
        path: path.to_path_buf(),
        source: Box::new(source),
    })?;
    let Ok(Attr::Str(text)) = r.attr("", "scene_text") else {
        return Err(Error::NotAPointFile {
            path: path.to_path_buf(),
            attribute: "scene_text".into(),
            integer: false,
        });
    };
    let scene = linkbots_scene::parse(&text, &shown, "inspect").map_err(|source| Error::Scene {
        path: path.to_path_buf(),
        source,
    })?;
    let seeds = int_attr(&r, "seed_count", path)?;
    if seed as i64 >= seeds {
        return Err(Error::SeedRange {
            path: path.to_path_buf(),
            seed,
            seeds,
        });
    }
    let full = int_attr(&r, "full_tracks", path)?.min(seeds);
    if (seed as i64) < full && !resimulate {
        return recorded(&r, path, scene, seed);
    }
    let base = int_attr(&r, "base_seed", path)? as u64;
    let every = int_attr(&r, "record_every", path)? as u64;
    let plan = Plan::compile(&scene);
    let t = run_one(&plan, base, seed, every).map_err(|source| Error::Resimulate {
        path: path.to_path_buf(),
        seed,
        source,
    })?;
    let (nb, no) = (scene.bot_count(), scene.objects.len());
    let frames = t.frames();
    // The ensemble writes every frame of the run, NaN after a failure; so does this.
    let total = (plan.steps / every.max(1) + 1) as usize;
    let mut run = FullRun {
        time: (0..total)
            .map(|f| (f as u64 * every) as f64 * plan.dt)
            .collect(),
        bots: Vec::with_capacity(total),
        heading: Vec::with_capacity(total),
        objects: Vec::with_capacity(total),
        scene,
        seed,
        source: Source::Resimulated,
    };
    for f in 0..total {
        if f < frames {
            run.bots.push(
                (0..nb)
                    .map(|b| [t.x[f * nb + b], t.y[f * nb + b]])
                    .collect(),
            );
            run.heading
                .push((0..nb).map(|b| t.phi[f * nb + b]).collect());
            run.objects.push(
                (0..no)
                    .map(|o| {
                        let k = (f * no + o) * 3;
                        [t.objects[k], t.objects[k + 1], t.objects[k + 2]]
                    })
                    .collect(),
            );
        } else {
            run.bots.push(vec![[f64::NAN; 2]; nb]);
            run.heading.push(vec![f64::NAN; nb]);
            run.objects.push(vec![[f64::NAN; 3]; no]);
        }
    }
    Ok(run)
}

fn recorded(r: &H5Reader, path: &Path, scene: Scene, seed: u64) -> Result<FullRun, Error> {
    let bad = |p: &str, problem: DatasetProblem| Error::Dataset {
        path: path.to_path_buf(),
        dataset: p.to_string(),
        problem,
    };
    let (_, time) = r
        .f64s("time")
        .map_err(|e| bad("time", DatasetProblem::Read(Box::new(e))))?;
    let frames = time.len();
    let s = seed as usize;
    let (nb, no) = (scene.bot_count(), scene.objects.len());
    let mut bots = vec![Vec::with_capacity(nb); frames];
    let mut heading = vec![Vec::with_capacity(nb); frames];
    for (i, ch) in scene.linkbots.iter().enumerate() {
        let (pp, hp) = (
            format!("full/linkbot{i}/position"),
            format!("full/linkbot{i}/heading"),
        );
        let (shape, pos) = r
            .f64s(&pp)
            .map_err(|e| bad(&pp, DatasetProblem::Read(Box::new(e))))?;
        if shape.len() != 4 || shape[0] <= s || shape[1] != frames || shape[2] != ch.n {
            return Err(bad(
                &pp,
                DatasetProblem::Shape {
                    shape,
                    expected: Some([s, frames, ch.n]),
                },
            ));
        }
        let (_, head) = r
            .f64s(&hp)
            .map_err(|e| bad(&hp, DatasetProblem::Read(Box::new(e))))?;
        for f in 0..frames {
            for k in 0..ch.n {
                let j = (s * frames + f) * ch.n + k;
                bots[f].push([pos[2 * j], pos[2 * j + 1]]);
                heading[f].push(head.get(j).copied().unwrap_or(f64::NAN));
            }
        }
    }
    let mut objects = vec![Vec::with_capacity(no); frames];
    if no > 0 {
        let (shape, v) = r
            .f64s("objects/value")
            .map_err(|e| bad("objects/value", DatasetProblem::Read(Box::new(e))))?;
        if shape.len() != 4 || shape[0] <= s || shape[1] != frames || shape[2] != no {
            return Err(bad(
                "objects/value",
                DatasetProblem::Shape {
                    shape,
                    expected: None,
                },
            ));
        }
        for (f, objs) in objects.iter_mut().enumerate() {
            for o in 0..no {
                let k = ((s * frames + f) * no + o) * 3;
                objs.push([v[k], v[k + 1], v[k + 2]]);
            }
        }
    }
    Ok(FullRun {
        scene,
        seed,
        time,
        bots,
        heading,
        objects,
        source: Source::Recorded,
    })
}
