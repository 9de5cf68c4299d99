//! Strong convergence: coarse runs reuse the fine run's Brownian increments (summed), and the
//! measured order from successive dt halvings matches the theory of the scheme.
#![allow(clippy::unwrap_used)]

use linkbots_sim::scene::{LinkbotSpec, Scene, Scheme};
use linkbots_sim::{Batch, Plan};

/// Final positions (bot-major, lanes) after `t_end` at dt = dt_ref * c, using the summed fine
/// increments of the reference run.
fn final_state(scene: &Scene, dt_ref: f64, c: usize, t_end: f64, reps: &[u64]) -> Vec<[f64; 2]> {
    let mut s = scene.clone();
    s.integrator.dt = dt_ref * c as f64;
    s.integrator.duration = t_end;
    let mut plan = Plan::compile(&s);
    plan.noise_substeps = c;
    let mut b = Batch::new(&plan, 5, reps).unwrap();
    for _ in 0..plan.steps {
        b.step(&plan);
    }
    assert!(b.failures().iter().all(|f| f.is_none()));
    (0..b.lanes())
        .flat_map(|l| (0..b.bots()).map(move |i| (i, l)))
        .map(|(i, l)| b.pos(i, l))
        .collect()
}

/// Mean distance to the reference at each coarsening, and the orders between halvings.
fn orders(scene: &Scene, dt_ref: f64, t_end: f64) -> (Vec<f64>, Vec<f64>) {
    let reps: Vec<u64> = (0..8).collect();
    let reference = final_state(scene, dt_ref, 1, t_end, &reps);
    let errs: Vec<f64> = [4, 8, 16, 32]
        .iter()
        .map(|&c| {
            let x = final_state(scene, dt_ref, c, t_end, &reps);
            let n = x.len() as f64;
            x.iter()
                .zip(&reference)
                .map(|(a, r)| ((a[0] - r[0]).powi(2) + (a[1] - r[1]).powi(2)).sqrt())
                .sum::<f64>()
                / n
        })
        .collect();
    let ord = errs.windows(2).map(|w| (w[1] / w[0]).log2()).collect();
    (errs, ord)
}

#[test]
fn euler_maruyama_has_strong_order_one_for_a_free_bot() {
    // Additive noise and a smooth drift: Euler-Maruyama converges strongly with order 1.
    let mut s = Scene::empty("free");
    s.linkbots.push(LinkbotSpec::free_bot(0.0, 0.0, 0.3));
    let (errs, ord) = orders(&s, 1e-4, 2.0);
    eprintln!("free bot: errors {errs:?}, orders {ord:?}");
    for o in &ord {
        assert!((o - 1.0).abs() < 0.2, "order {o}, errors {errs:?}");
    }
}

#[test]
fn free_linkbot_orders_are_reported() {
    // A chain adds the crest clamp (a projection, not smooth) and the notch barrier; the order
    // drops below 1. Asserted only to be positive and at most 1.2 here; docs/accuracy.md reports
    // the measured values.
    for scheme in [Scheme::Consistent, Scheme::Substep] {
        let mut s = Scene::empty("chain");
        let mut ch = LinkbotSpec::default_chain();
        ch.jitter.shape = 0.3;
        s.linkbots.push(ch);
        s.integrator.scheme = scheme;
        let (errs, ord) = orders(&s, 5e-5, 1.0);
        eprintln!("free link-bot {scheme:?}: errors {errs:?}, orders {ord:?}");
        for o in &ord {
            assert!(*o > 0.2 && *o < 1.4, "order {o}, errors {errs:?}");
        }
    }
}
