//! The step gives bit-identical results on every SIMD instruction set this CPU has, and for
//! every way of filling a batch's lanes.
#![allow(clippy::unwrap_used)]

use linkbots_sim::dispatch::Isa;
use linkbots_sim::standard::standard_scenes;
use linkbots_sim::{Batch, Plan};

fn run(plan: &Plan, replicas: &[u64], isa: Isa, steps: usize) -> Vec<Vec<f64>> {
    let mut b = Batch::new(plan, 77, replicas).unwrap();
    b.advance_with(plan, steps as u64, isa);
    (0..b.lanes())
        .map(|l| {
            (0..b.bots())
                .flat_map(|i| {
                    let [x, y] = b.pos(i, l);
                    [x, y, b.heading(i, l)]
                })
                .chain((0..b.objects()).flat_map(|o| b.object(o, l)))
                .collect()
        })
        .collect()
}

#[test]
fn every_instruction_set_gives_the_same_bits() {
    let isas: Vec<Isa> = [Isa::Baseline, Isa::Avx2, Isa::Avx512]
        .into_iter()
        .filter(|i| i.available())
        .collect();
    eprintln!("instruction sets on this CPU: {:?}", isas);
    for (name, mut scene) in standard_scenes() {
        scene.linkbots[0].jitter.shape = 0.2;
        let plan = Plan::compile(&scene);
        let reps: Vec<u64> = (0..8).collect();
        let reference = run(&plan, &reps, Isa::Baseline, 3000);
        for &isa in &isas[1..] {
            assert_eq!(run(&plan, &reps, isa, 3000), reference, "{name} on {isa:?}");
        }
        // A lane alone (padded batch) equals the same lane in a full batch.
        let alone = run(&plan, &[5], Isa::best(), 3000);
        assert_eq!(alone[0], reference[5], "{name}: replica 5 alone");
    }
}
