//! A replica's trajectory does not depend on the batch it runs in.
#![allow(clippy::unwrap_used)]

mod common;

use linkbots_sim::standard::standard_scenes;
use linkbots_sim::{Batch, Plan, run_batch, run_one};

#[test]
fn replica_alone_and_in_a_batch_are_bit_identical() {
    let mut scene = common::wall_scene(40.0, 30.0, 1.0);
    scene.linkbots[0].jitter.shape = 0.2;
    scene.linkbots[0].jitter.heading = 0.3;
    let plan = Plan::compile(&scene);
    let batch = run_batch(&plan, 42, &[5, 9, 3, 11, 2, 7, 1, 0], 10).unwrap();
    let alone = run_one(&plan, 42, 3, 10).unwrap();
    let in_batch = batch.iter().find(|t| t.replica == 3).unwrap();
    assert_eq!(in_batch.x, alone.x);
    assert_eq!(in_batch.y, alone.y);
    assert_eq!(in_batch.phi, alone.phi);
    // A different batch order and size gives the same again.
    let other = run_batch(&plan, 42, &[3, 4], 10).unwrap();
    assert_eq!(other[0].x, alone.x);
    // And different replicas really differ.
    assert_ne!(batch[0].x, alone.x);
}

#[test]
fn seed_changes_the_trajectory() {
    let plan = Plan::compile(&common::free_bot_scene(0.5));
    let a = run_one(&plan, 1, 0, 10).unwrap();
    let b = run_one(&plan, 2, 0, 10).unwrap();
    assert_ne!(a.x, b.x);
}

/// Stepping one step per call and many steps per call give the same bits (the ensemble runner
/// and the benchmarks step in chunks between recorded frames).
#[test]
fn chunked_stepping_is_bit_identical_to_single_steps() {
    for (name, scene) in standard_scenes() {
        let plan = Plan::compile(&scene);
        let mut one = Batch::new(&plan, 5, &[0, 1, 2]).unwrap();
        let mut chunked = one.clone();
        for _ in 0..300 {
            one.step(&plan);
        }
        for n in [1, 7, 64, 228] {
            chunked.advance(&plan, n);
        }
        for l in 0..one.lanes() {
            for i in 0..one.bots() {
                assert_eq!(one.pos(i, l), chunked.pos(i, l), "{name}");
                assert_eq!(one.heading(i, l), chunked.heading(i, l), "{name}");
            }
        }
        assert_eq!(one.steps_taken(), chunked.steps_taken());
    }
}
