//! One run in full: every bot and object at every recorded frame, from either kind of file.
//!
//! - An ensemble point ([`load_run`]): read from the point file's full-chain tracks where the run
//!   has them (seed index below `full_tracks`), and otherwise simulated again from the file's own
//!   scene and seed. A run is fully determined by (scene, parameters, seed), and a replica runs
//!   the same alone as in a batch, so the re-simulated run is bit-identical to the one the
//!   ensemble ran (`tests/ensemble.rs` checks this against recorded tracks).
//! - A `linkbots simulate` run file ([`load_run_file`]): read from its `/particles` tracks.
//!
//! Both give the same [`FullRun`], so every command that shows or exports a run (`inspect`,
//! `movie`, `view`, `export`) treats `RUN.h5` and `DIR --point P --seed K` alike.

use crate::error::{DatasetProblem, ReadError as Error, RunFileProblem};
use linkbots_h5::{Attr, H5Reader};
use linkbots_scene::{Overrides, with_overrides};
use linkbots_sim::{Plan, Scene, Scheme, run_one};
use std::path::Path;

/// Where a [`FullRun`]'s frames came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// The point file's `/full` tracks.
    Recorded,
    /// Simulated again from the file's scene and seed.
    Resimulated,
    /// A `linkbots simulate` run file, which records the engine seed and replica it ran.
    RunFile {
        /// The engine seed (`--seed`).
        seed: u64,
        /// The replica within the seed (`--replica`).
        replica: u64,
    },
}

/// Every bot and object of one run at every recorded frame.
#[derive(Debug, Clone, PartialEq)]
pub struct FullRun {
    /// The run's resolved scene: the file's `scene_text`, and for a run file also the command
    /// line's overrides (dt, duration, record interval, scheme) read back from `/parameters`.
    pub scene: Scene,
    /// Seed index of the run within the point. For a run file, its replica: run (point, k) of an
    /// ensemble is replica k of the point's base seed, so the two numbers mean the same thing
    /// (the engine seed is in [`Source::RunFile`]).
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

/// Reads a `linkbots simulate` run file (`docs/data-format.md`, "One run") into a [`FullRun`].
///
/// The scene is the file's `scene_text` with the overrides the command line applied (`--dt`,
/// `--duration`, `--record-every`, `--scheme`), read back from the recorded `/parameters`, so
/// `scene` is the scene that actually ran. A run file of a failed run stops at its last finite
/// frame; like [`load_run`], the frames after it are filled with NaN up to the run's full
/// length, so a caller sees the same frame count either way.
pub fn load_run_file(path: &Path) -> Result<FullRun, Error> {
    let shown = path.display().to_string();
    let r = H5Reader::open(path).map_err(|source| Error::Hdf5 {
        path: path.to_path_buf(),
        source: Box::new(source),
    })?;
    let problem = |field: &str, problem: RunFileProblem| Error::RunFile {
        path: path.to_path_buf(),
        field: field.to_string(),
        problem,
    };
    let attr = |object: &str, name: &str| {
        let field = if object.is_empty() {
            name.to_string()
        } else {
            format!("/{object}@{name}")
        };
        r.attr(object, name)
            .map_err(|_| problem(&field, RunFileProblem::Missing))
    };
    let int = |object: &str, name: &str| match attr(object, name)? {
        Attr::I64(v) if v >= 0 => Ok(v as u64),
        other => Err(problem(
            name,
            RunFileProblem::Value(format!("{other:?}, expected an integer >= 0")),
        )),
    };
    let num = |name: &str| match attr("parameters", name)? {
        Attr::F64(v) => Ok(v),
        other => Err(problem(
            &format!("/parameters@{name}"),
            RunFileProblem::Value(format!("{other:?}, expected a number")),
        )),
    };
    let Attr::Str(text) = attr("", "scene_text")? else {
        return Err(problem(
            "scene_text",
            RunFileProblem::Value("not a string".into()),
        ));
    };
    let (seed, replica, steps) = (int("", "seed")?, int("", "replica")?, int("", "steps")?);
    let scene = linkbots_scene::parse(&text, &shown, "run").map_err(|source| Error::Scene {
        path: path.to_path_buf(),
        source,
    })?;
    let scheme = match attr("parameters", "integrator.scheme")? {
        Attr::Str(s) => Scheme::ALL
            .iter()
            .find(|(name, _)| *name == s)
            .map(|&(_, k)| k)
            .ok_or_else(|| {
                problem(
                    "/parameters@integrator.scheme",
                    RunFileProblem::Value(format!("{s:?}, expected consistent, paper or substep")),
                )
            })?,
        other => {
            return Err(problem(
                "/parameters@integrator.scheme",
                RunFileProblem::Value(format!("{other:?}, expected a string")),
            ));
        }
    };
    let every = num("integrator.record_every")?;
    let overrides = Overrides {
        dt: Some(num("integrator.dt")?),
        duration: Some(num("integrator.duration")?),
        record_every: Some(every as u64),
        scheme: Some(scheme),
    };
    let scene = with_overrides(scene, &overrides).map_err(|source| Error::Scene {
        path: path.to_path_buf(),
        source,
    })?;
    let plan = Plan::compile(&scene);
    if plan.steps != steps {
        return Err(problem(
            "steps",
            RunFileProblem::Value(format!(
                "{steps}, but scene_text with the recorded /parameters runs {} steps",
                plan.steps
            )),
        ));
    }
    let every = scene.integrator.record_every.max(1);
    let total = (steps / every + 1) as usize;
    let bad = |p: &str, problem: DatasetProblem| Error::Dataset {
        path: path.to_path_buf(),
        dataset: p.to_string(),
        problem,
    };
    let read = |p: &str| {
        r.f64s(p)
            .map_err(|e| bad(p, DatasetProblem::Read(Box::new(e))))
    };
    // Every element has its own time; the first chain's is the run's clock.
    let (_, time) = read("particles/linkbot0/position/time")?;
    let frames = time.len();
    if frames == 0 || frames > total {
        return Err(bad(
            "particles/linkbot0/position/time",
            DatasetProblem::Shape {
                shape: vec![frames],
                expected: None,
            },
        ));
    }
    let (nb, no) = (scene.bot_count(), scene.objects.len());
    let mut bots = vec![Vec::with_capacity(nb); frames];
    let mut heading = vec![Vec::with_capacity(nb); frames];
    for (i, ch) in scene.linkbots.iter().enumerate() {
        let (pp, hp) = (
            format!("particles/linkbot{i}/position/value"),
            format!("particles/linkbot{i}/heading/value"),
        );
        let (shape, pos) = read(&pp)?;
        if shape != [frames, ch.n, 2] {
            return Err(bad(
                &pp,
                DatasetProblem::Shape {
                    shape,
                    expected: None,
                },
            ));
        }
        let (shape, head) = read(&hp)?;
        if shape != [frames, ch.n] {
            return Err(bad(
                &hp,
                DatasetProblem::Shape {
                    shape,
                    expected: None,
                },
            ));
        }
        for f in 0..frames {
            for k in 0..ch.n {
                let j = f * ch.n + k;
                bots[f].push([pos[2 * j], pos[2 * j + 1]]);
                heading[f].push(head[j]);
            }
        }
    }
    let mut objects = vec![Vec::with_capacity(no); frames];
    if no > 0 {
        let (pp, ap) = (
            "particles/objects/position/value",
            "particles/objects/angle/value",
        );
        let (shape, pos) = read(pp)?;
        if shape != [frames, no, 2] {
            return Err(bad(
                pp,
                DatasetProblem::Shape {
                    shape,
                    expected: None,
                },
            ));
        }
        let (shape, ang) = read(ap)?;
        if shape != [frames, no] {
            return Err(bad(
                ap,
                DatasetProblem::Shape {
                    shape,
                    expected: None,
                },
            ));
        }
        for (f, objs) in objects.iter_mut().enumerate() {
            for o in 0..no {
                let j = f * no + o;
                objs.push([pos[2 * j], pos[2 * j + 1], ang[j]]);
            }
        }
    }
    // Same clock and NaN tail as `load_run` for a run that stopped early.
    let mut time = time;
    for f in frames..total {
        time.push((f as u64 * every) as f64 * plan.dt);
        bots.push(vec![[f64::NAN; 2]; nb]);
        heading.push(vec![f64::NAN; nb]);
        objects.push(vec![[f64::NAN; 3]; no]);
    }
    Ok(FullRun {
        scene,
        seed: replica,
        time,
        bots,
        heading,
        objects,
        source: Source::RunFile { seed, replica },
    })
}
