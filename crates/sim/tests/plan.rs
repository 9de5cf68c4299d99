//! A scene runs only the kernels it needs.

mod common;

use linkbots_sim::Kernel::*;
use linkbots_sim::Plan;
use linkbots_sim::scene::{ObjectSpec, Scene};

#[test]
fn free_bot_runs_propulsion_and_noise_only() {
    let plan = Plan::compile(&common::free_bot_scene(1.0));
    assert_eq!(
        plan.kernels,
        vec![Propulsion, TranslationalNoise, RotationalNoise]
    );
}

#[test]
fn free_chain_runs_no_wall_object_or_inter_chain_code() {
    let mut s = Scene::empty("chain");
    s.linkbots
        .push(common::chain(7, 20.0, 15.0, [0.0, 0.0], 90.0));
    let plan = Plan::compile(&s);
    assert_eq!(
        plan.kernels,
        vec![
            Notch,
            Sterics,
            Propulsion,
            TranslationalNoise,
            RotationalNoise,
            RigidLinks,
            LinkCrossing,
            Crest
        ]
    );
    assert!(plan.inter_pairs.is_empty());
    // Penalty-spring links instead of the rigid projection when asked for (and in the paper map).
    s.physics.link_iterations = 0;
    let springs = Plan::compile(&s);
    assert!(springs.runs(Links) && !springs.runs(RigidLinks));
    s.physics.link_iterations = 1;
    s.integrator.scheme = linkbots_sim::Scheme::Paper;
    let paper = Plan::compile(&s);
    assert!(paper.runs(Links) && !paper.runs(RigidLinks) && paper.runs(LinkCrossing));
}

#[test]
fn wall_and_object_and_second_chain_add_their_kernels() {
    let mut s = common::wall_scene(20.0, 15.0, 1.0);
    assert!(Plan::compile(&s).runs(Walls));
    assert!(!Plan::compile(&s).runs(Objects));
    s.objects.push(ObjectSpec::disc(0.0, 5.0, 2.0, 0.5));
    s.linkbots
        .push(common::chain(7, 20.0, 15.0, [10.0, -3.0], 90.0));
    let plan = Plan::compile(&s);
    assert!(plan.runs(Objects) && plan.runs(InterChainSterics));
    assert_eq!(plan.inter_pairs.len(), 49);
    // Solid bodies: bars against the wall's end points, the object and the other chain; one
    // object collides with nothing.
    assert!(plan.runs(LinkWalls) && plan.runs(LinkObjects) && plan.runs(InterChainLinks));
    assert!(!plan.runs(ObjectObjects));
    assert_eq!(plan.wall_points.len(), 2);
    let mut two = s.clone();
    two.objects.push(two.objects[0].clone());
    two.objects[1].x = 6.0;
    assert!(Plan::compile(&two).runs(ObjectObjects));
    // A closed circle has no end points: no bar-wall kernel.
    let mut arena = Scene::empty("arena");
    arena
        .linkbots
        .push(common::chain(7, 20.0, 15.0, [0.0, 0.0], 90.0));
    arena.walls.push(linkbots_sim::scene::Wall::Arc {
        center: [0.0, 0.0],
        radius: 20.0,
        start: 0.0,
        sweep: 2.0 * std::f64::consts::PI,
    });
    let p = Plan::compile(&arena);
    assert!(p.runs(Walls) && !p.runs(LinkWalls) && !p.runs(InterChainLinks));
}

/// The plan lists its kernels in the order the step runs them: force kernels, the update's
/// terms, projections, the crest clamp, each kind in the order of the `Kernel` enum.
#[test]
fn kernels_are_listed_in_run_order() {
    let mut s = common::wall_scene(20.0, 15.0, 1.0);
    s.linkbots
        .push(common::chain(7, 20.0, 15.0, [10.0, -3.0], 90.0));
    for o in [2.0, 6.0] {
        s.objects.push(ObjectSpec::disc(o, 5.0, 1.0, 0.5));
    }
    for scheme in [
        linkbots_sim::Scheme::Consistent,
        linkbots_sim::Scheme::Paper,
    ] {
        s.integrator.scheme = scheme;
        let plan = Plan::compile(&s);
        let kinds: Vec<_> = plan.kernels.iter().map(|k| k.kind()).collect();
        assert!(kinds.is_sorted(), "{:?}", plan.kernels);
        let order: Vec<u32> = plan.kernels.iter().map(|&k| k as u32).collect();
        assert!(order.is_sorted(), "{:?}", plan.kernels);
    }
}

#[test]
fn paper_map_limits_are_its_springs_and_its_notch_jump() {
    let mut s = common::wall_scene(20.0, 15.0, 1.0);
    s.integrator.scheme = linkbots_sim::Scheme::Paper;
    let lim = Plan::compile(&s).stability_limit();
    // Springs alone: 4 k dt^2 < 2, i.e. 1.58e-3 s. The literal notch kick k dt^2 / L must stay
    // below 0.1 L, i.e. dt < L sqrt(0.1 / k) = 1.13e-3 s, which admits the paper's dt = 1e-3 s.
    assert!(
        (lim.dt_max - 1.6 * (0.1f64 / 2e5).sqrt()).abs() < 1e-12,
        "{lim:?}"
    );
    assert!(lim.dt_max < (0.5f64 / 2e5).sqrt() && lim.dt_max > 1e-3);
    assert_eq!(lim.effect, "notch (literal jump)");
}
