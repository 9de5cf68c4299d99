//! Per-step cost of the standard scenes (criterion). Shows that a scene pays only for the effects
//! it has: a free bot runs two kernels, a chain at a wall adds links, sterics, notches, walls and
//! crest limits, a disc adds contacts. `step` is one call per step (what a caller that looks at
//! every step pays); `advance-100` is 100 steps per call, the way the ensemble runner steps
//! between recorded frames.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use linkbots_sim::standard::standard_scenes;
use linkbots_sim::{Batch, Plan};
use std::hint::black_box;

const LANES: u64 = 8;

/// The standard scenes the bench covers, each with a batch of 8 replicas settled for 2000 steps
/// (the chain reaches its steady state at the wall, against the disc).
fn settled() -> Vec<(&'static str, Plan, Batch)> {
    standard_scenes()
        .into_iter()
        .filter(|(name, _)| matches!(*name, "free-bot" | "n7-free" | "n7-wall" | "n7-disc"))
        .map(|(name, scene)| {
            let plan = Plan::compile(&scene);
            let reps: Vec<u64> = (0..LANES).collect();
            let Ok(mut batch) = Batch::new(&plan, 1, &reps) else {
                panic!("standard scene {name} has overlapping initial bots");
            };
            batch.advance(&plan, 2000);
            (name, plan, batch)
        })
        .collect()
}

fn step_cost(c: &mut Criterion) {
    let mut scenes = settled();
    let mut g = c.benchmark_group("step");
    for (name, plan, batch) in &mut scenes {
        g.throughput(Throughput::Elements(plan.topo.bots as u64 * LANES));
        g.bench_function(*name, |b| b.iter(|| batch.step(black_box(plan))));
    }
    g.finish();
    let mut g = c.benchmark_group("advance-100");
    for (name, plan, batch) in &mut scenes {
        g.throughput(Throughput::Elements(plan.topo.bots as u64 * LANES * 100));
        g.bench_function(*name, |b| b.iter(|| batch.advance(black_box(plan), 100)));
    }
    g.finish();
}

criterion_group!(benches, step_cost);
criterion_main!(benches);
