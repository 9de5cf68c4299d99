//! Per-step cost of the standard scenes (criterion). Shows that a scene pays only for the effects
//! it has: a free bot runs two kernels, a chain at a wall adds links, sterics, notches, walls and
//! crest limits, a disc adds contacts.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use linkbots_sim::standard::standard_scenes;
use linkbots_sim::{Batch, Plan};
use std::hint::black_box;

const LANES: u64 = 8;

fn step_cost(c: &mut Criterion) {
    let mut g = c.benchmark_group("step");
    for (name, scene) in standard_scenes() {
        if !matches!(name, "free-bot" | "n7-free" | "n7-wall" | "n7-disc") {
            continue;
        }
        let plan = Plan::compile(&scene);
        let reps: Vec<u64> = (0..LANES).collect();
        let Ok(mut batch) = Batch::new(&plan, 1, &reps) else {
            panic!("standard scene {name} has overlapping initial bots");
        };
        // Let the chain reach its steady state (at the wall, against the disc) first.
        for _ in 0..2000 {
            batch.step(&plan);
        }
        g.throughput(Throughput::Elements(plan.topo.bots as u64 * LANES));
        g.bench_function(name, |b| b.iter(|| batch.step(black_box(&plan))));
    }
    g.finish();
}

criterion_group!(benches, step_cost);
criterion_main!(benches);
