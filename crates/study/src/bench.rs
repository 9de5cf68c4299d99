//! `linkbots bench`: bot-steps per second on the standard scenes, for a fixed amount of work.
//! The figure of merit of every speed claim (`docs/performance.md`).

use linkbots_sim::dispatch::Isa;
use linkbots_sim::scene::Integrator;
use linkbots_sim::standard::standard_scenes;
use linkbots_sim::{Batch, ClosingWalls, Increments, Plan};
use rayon::prelude::*;
use std::time::Instant;

/// Replicas per batch (SIMD lanes).
pub const LANES: usize = 8;

/// One scene's measurement.
#[derive(Clone, Debug, PartialEq)]
pub struct Rate {
    /// Standard scene name.
    pub scene: &'static str,
    /// Bot-steps per second.
    pub rate: f64,
    /// Threads of the pool.
    pub threads: usize,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Replicas that failed (non-finite).
    pub failed: usize,
}

/// The opt-in engine options a bench runs the standard scenes with (`--increments`,
/// `--closing-walls`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EngineOptions {
    /// `[integrator] increments`.
    pub increments: Increments,
    /// `[integrator] closing_walls`.
    pub closing_walls: ClosingWalls,
}

impl EngineOptions {
    /// The options from their scene-file names (`None`: the scene default, from
    /// [`Integrator::default`]), or what is allowed.
    pub fn from_names(
        increments: Option<&str>,
        closing_walls: Option<&str>,
    ) -> Result<EngineOptions, String> {
        fn pick<T: Copy>(
            flag: &str,
            name: Option<&str>,
            all: &[(&str, T)],
            d: T,
        ) -> Result<T, String> {
            let Some(name) = name else { return Ok(d) };
            all.iter()
                .find(|(n, _)| *n == name)
                .map(|&(_, v)| v)
                .ok_or_else(|| {
                    let names: Vec<&str> = all.iter().map(|(n, _)| *n).collect();
                    format!(
                        "{flag} {}: unknown value; allowed: {}",
                        linkbots_message::one_line(name),
                        names.join(", ")
                    )
                })
        }
        let d = Integrator::default();
        Ok(EngineOptions {
            increments: pick("--increments", increments, &Increments::ALL, d.increments)?,
            closing_walls: pick(
                "--closing-walls",
                closing_walls,
                &ClosingWalls::ALL,
                d.closing_walls,
            )?,
        })
    }
}

/// Runs every (or one) standard scene with about `work` bot-steps each, on `threads` threads
/// (default: all cores) and instruction set `isa` (default: the best this CPU runs), with the
/// engine options `engine`, calling `on_rate` as each scene finishes.
pub fn run(
    only: Option<&str>,
    threads: Option<usize>,
    work: u64,
    isa: Option<Isa>,
    engine: EngineOptions,
    on_rate: &mut dyn FnMut(&Rate),
) -> Result<(), String> {
    let isa = isa.unwrap_or_else(Isa::best);
    if !isa.available() {
        return Err(format!("this CPU cannot run {} code", isa.name()));
    }
    let scenes = standard_scenes();
    if let Some(name) = only
        && !scenes.iter().any(|(n, _)| *n == name)
    {
        let names: Vec<&str> = scenes.iter().map(|(n, _)| *n).collect();
        return Err(format!(
            "unknown bench scene {name}; known: {}",
            names.join(", ")
        ));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| format!("cannot start {threads:?} threads: {e}"))?;
    let nthreads = pool.current_num_threads();
    for (name, mut scene) in scenes {
        if only.is_some_and(|o| o != name) {
            continue;
        }
        scene.integrator.increments = engine.increments;
        scene.integrator.closing_walls = engine.closing_walls;
        let plan = Plan::compile(&scene);
        let bots = plan.topo.bots as u64;
        // Batches of LANES replicas, 10 000 steps each, enough batches to cover the work and
        // keep every thread busy.
        let steps = 10_000u64;
        let per_batch = bots * LANES as u64 * steps;
        let batches = work.div_ceil(per_batch).max(nthreads as u64);
        let t0 = Instant::now();
        let failures: usize = pool.install(|| {
            (0..batches)
                .into_par_iter()
                .map(|k| {
                    let reps: Vec<u64> = (0..LANES as u64).map(|l| k * LANES as u64 + l).collect();
                    let Ok(mut b) = Batch::new(&plan, 1, &reps) else {
                        return LANES;
                    };
                    b.advance_with(&plan, steps, isa);
                    b.failures().iter().filter(|f| f.is_some()).count()
                })
                .sum()
        });
        let secs = t0.elapsed().as_secs_f64();
        let rate = (batches * per_batch) as f64 / secs;
        on_rate(&Rate {
            scene: name,
            rate,
            threads: nthreads,
            seconds: secs,
            failed: failures,
        });
    }
    Ok(())
}
