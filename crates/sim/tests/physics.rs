//! Physical checks that would fail if the model were wrong: known limits, symmetries, geometry.
#![allow(clippy::unwrap_used)]

mod common;

use linkbots_sim::geometry::dist2;
use linkbots_sim::scene::{ClosingWalls, Increments, ObjectSpec, Scene, Wall};
use linkbots_sim::topology::{Topology, v_angle, wrap_half_open};
use linkbots_sim::{Plan, Track, run_batch};
use std::f64::consts::PI;

fn replicas(n: u64) -> Vec<u64> {
    (0..n).collect()
}

/// Active Brownian MSD: 4 D_t t + 2 v0^2 / D_r^2 (D_r t + exp(-D_r t) - 1).
fn abp_msd(v0: f64, dt_: f64, dr: f64, t: f64) -> f64 {
    4.0 * dt_ * t + 2.0 * v0 * v0 / (dr * dr) * (dr * t + (-dr * t).exp() - 1.0)
}

/// Time-origin-averaged MSD of bot 0 of one track at lag `k` frames.
fn msd_at(t: &Track, bots: usize, k: usize) -> f64 {
    let f = t.frames();
    let mut s = 0.0;
    for i in 0..f - k {
        let (a, b) = (i * bots, (i + k) * bots);
        s += (t.x[b] - t.x[a]).powi(2) + (t.y[b] - t.y[a]).powi(2);
    }
    s / (f - k) as f64
}

fn mean_se(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

#[test]
fn single_bot_msd_matches_active_brownian_theory() {
    single_bot_msd_check(Increments::Normal);
}

/// With uniform increments of variance 1 the free bot is the same active Brownian particle to
/// first order in dt: its MSD keeps the theory at every lag (its heading correlation per step
/// is sin(a)/a with a = sqrt(6 D_r dt) instead of exp(-D_r dt), a relative difference of
/// D_r dt / 5 = 4e-4 in the decay rate, far below these error bars). A wrong variance (a
/// missing factor sqrt 3) would move the MSD by a factor 3 at every lag.
#[test]
fn single_bot_msd_with_uniform_increments_matches_active_brownian_theory() {
    single_bot_msd_check(Increments::Uniform);
}

fn single_bot_msd_check(increments: Increments) {
    let mut scene = common::free_bot_scene(20.0);
    scene.integrator.increments = increments;
    let ph = scene.physics.clone();
    let plan = Plan::compile(&scene);
    let tracks = run_batch(&plan, 11, &replicas(256), 10).unwrap();
    let frame = 10.0 * plan.dt;
    // Log-spaced lags from 0.01 s to 10 s.
    for &lag in &[0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0] {
        let k = (lag / frame).round() as usize;
        let per_run: Vec<f64> = tracks.iter().map(|t| msd_at(t, 1, k)).collect();
        let (m, se) = mean_se(&per_run);
        let theory = abp_msd(ph.v0, ph.d_t, ph.d_r, k as f64 * frame);
        let z = (m - theory) / se;
        assert!(
            z.abs() < 4.0,
            "lag {lag}: msd {m:.5} +- {se:.5}, theory {theory:.5}, z {z:.2}"
        );
    }
}

#[test]
fn single_bot_moves_at_v0_along_its_heading() {
    // E[u(t) . (r(t + tau) - r(t))] = v0 (1 - exp(-D_r tau)) / D_r, exactly, for any D_t.
    let scene = common::free_bot_scene(5.0);
    let ph = scene.physics.clone();
    let plan = Plan::compile(&scene);
    let tracks = run_batch(&plan, 5, &replicas(64), 10).unwrap();
    let tau = 10.0 * plan.dt;
    let mut per_run = Vec::new();
    for t in &tracks {
        let mut s = 0.0;
        for i in 0..t.frames() - 1 {
            let (c, sn) = (t.phi[i].cos(), t.phi[i].sin());
            s += c * (t.x[i + 1] - t.x[i]) + sn * (t.y[i + 1] - t.y[i]);
        }
        per_run.push(s / (t.frames() - 1) as f64 / tau);
    }
    let (m, se) = mean_se(&per_run);
    let expect = ph.v0 * (1.0 - (-ph.d_r * tau).exp()) / (ph.d_r * tau);
    assert!(
        (m - expect).abs() < 4.0 * se,
        "speed {m} +- {se}, expect {expect}"
    );
    assert!((m - ph.v0).abs() < 0.1, "mean speed {m} not about v0");
}

fn chain_positions(t: &Track, start: usize, n: usize, bots: usize, frame: usize) -> Vec<[f64; 2]> {
    (start..start + n)
        .map(|b| [t.x[frame * bots + b], t.y[frame * bots + b]])
        .collect()
}

/// Largest notch excess over the joints of a chain, from recorded positions.
fn max_excess(topo: &Topology, t: &Track, frame: usize) -> f64 {
    let bots = topo.bots;
    let psi = |k: usize| {
        let l = topo.links[k];
        let (a, b) = (frame * bots + l.inner, frame * bots + l.outer);
        (t.y[b] - t.y[a]).atan2(t.x[b] - t.x[a]) + l.offset
    };
    topo.joints
        .iter()
        .map(|j| {
            let (la, lb) = (topo.links[j.a], topo.links[j.b]);
            wrap_half_open(psi(j.b) - psi(j.a)).abs() - 0.5 * (la.width + lb.width)
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn free_linkbot_relaxes_into_its_limits_and_moves_toward_its_vertex() {
    let mut s = Scene::empty("free-linkbot");
    let mut ch = common::chain(7, 20.0, 15.0, [0.0, 0.0], 90.0);
    ch.jitter.shape = 25f64.to_radians();
    ch.jitter.heading = PI;
    s.linkbots.push(ch.clone());
    s.integrator.duration = 6.0;
    let plan = Plan::compile(&s);
    let tracks = run_batch(&plan, 3, &replicas(32), 100).unwrap();
    let d = s.physics.d;
    let (lo, hi) = (
        2.0 * ch.alpha_c(d) - ch.theta_c,
        2.0 * ch.alpha_c(d) + ch.theta_c,
    );
    let mut started_outside = 0;
    for t in &tracks {
        assert!(t.failure.is_none());
        if max_excess(&plan.topo, t, 0) > 0.05 {
            started_outside += 1;
        }
        let last = t.frames() - 1;
        // Relaxed: every joint within its notch limits (small barrier penetration allowed).
        let g = max_excess(&plan.topo, t, last);
        assert!(g < 0.06, "excess {g} rad after relaxation");
        let p = chain_positions(t, 0, 7, 7, last);
        let v = v_angle(&p);
        assert!(
            v > lo - 0.06 && v < hi + 0.06,
            "V angle {} outside breathing range",
            v.to_degrees()
        );
        // Moves toward its vertex: centroid velocity over the last 2 s along centroid->centre bot.
        let first = last - 20;
        let cen = |f: usize| {
            let p = chain_positions(t, 0, 7, 7, f);
            let n = p.len() as f64;
            [
                p.iter().map(|q| q[0]).sum::<f64>() / n,
                p.iter().map(|q| q[1]).sum::<f64>() / n,
            ]
        };
        let (c0, c1) = (cen(first), cen(last));
        let vel = [(c1[0] - c0[0]) / 2.0, (c1[1] - c0[1]) / 2.0];
        let vertex = [p[3][0] - c1[0], p[3][1] - c1[1]];
        let speed = (vel[0].powi(2) + vel[1].powi(2)).sqrt();
        let cosang = (vel[0] * vertex[0] + vel[1] * vertex[1])
            / (speed * (vertex[0].powi(2) + vertex[1].powi(2)).sqrt());
        assert!(cosang > 0.9, "moves at {cosang} cosine to its vertex");
        assert!(speed > 0.7 * s.physics.v0, "speed {speed}");
    }
    assert!(
        started_outside > 10,
        "jitter should start chains beyond their limits"
    );
}

#[test]
fn floppy_links_give_no_directed_motion() {
    // All link angles 180 deg: after the initial alignment has decorrelated (first 4 s), the
    // ensemble-mean displacement along the initial vertex direction stops growing, while a
    // constrained link-bot keeps travelling at about v0.
    let run = |theta: f64, alpha: f64| {
        let mut s = Scene::empty("floppy");
        let mut ch = common::chain(7, theta, alpha, [0.0, 0.0], 90.0);
        ch.theta_s = theta.to_radians();
        s.linkbots.push(ch);
        s.integrator.duration = 8.0;
        let plan = Plan::compile(&s);
        let tracks = run_batch(&plan, 8, &replicas(64), 1000).unwrap();
        let disp: Vec<f64> = tracks
            .iter()
            .map(|t| t.y[8 * 7 + 3] - t.y[4 * 7 + 3])
            .collect();
        mean_se(&disp)
    };
    let (rigid, _) = run(20.0, 15.0);
    let (floppy, se) = run(180.0, 90.0);
    assert!(
        rigid > 0.8 * 8.0 * 4.0,
        "constrained link-bot travels {rigid} cm in 4 s"
    );
    assert!(
        floppy.abs() < 4.0 * se && floppy.abs() < 0.1 * rigid,
        "floppy {floppy} +- {se}"
    );
}

fn rotate(p: [f64; 2], a: f64) -> [f64; 2] {
    let (s, c) = a.sin_cos();
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}

fn symmetric_scene() -> Scene {
    let mut s = common::wall_scene(40.0, 30.0, 1.5);
    s.linkbots[0].y = -6.0;
    s.linkbots[0].jitter.shape = 0.15;
    s.objects.push(ObjectSpec {
        kind: "square".into(),
        shape: linkbots_sim::geometry::named_shape("square", 2.0, 1.0).unwrap(),
        x: 8.0,
        y: -12.0,
        angle: 0.3,
        mobility: 0.5,
        rot_mobility: 1.0,
        jitter: Default::default(),
    });
    s.objects.push(ObjectSpec::disc(0.8, -3.0, 1.0, 0.5));
    s.walls.push(Wall::Arc {
        center: [0.0, 0.0],
        radius: 22.5,
        start: 0.0,
        sweep: 2.0 * PI,
    });
    s.linkbots[0].heading = 80f64.to_radians();
    s
}

fn assert_tracks_match(a: &Track, b: &Track, map: impl Fn([f64; 2]) -> [f64; 2], bots: usize) {
    assert_eq!(a.frames(), b.frames());
    let mut worst: f64 = 0.0;
    for f in 0..a.frames() {
        for k in 0..bots {
            let i = f * bots + k;
            let m = map([a.x[i], a.y[i]]);
            worst = worst.max(dist2(m, [b.x[i], b.y[i]]).sqrt());
        }
    }
    assert!(worst < 1e-7, "images differ by up to {worst} cm");
}

#[test]
fn rotated_scene_with_rotated_noise_gives_the_rotated_trajectory() {
    let s = symmetric_scene();
    let a = 0.7;
    let plan = Plan::compile(&s);
    let mut rplan = Plan::compile(&s.rotated(a));
    let (sn, cs) = a.sin_cos();
    rplan.noise_frame = Some(linkbots_sim::plan::NoiseFrame {
        m: [cs, -sn, sn, cs],
        rot_sign: 1.0,
    });
    let t0 = linkbots_sim::run_one(&plan, 9, 0, 50).unwrap();
    let t1 = linkbots_sim::run_one(&rplan, 9, 0, 50).unwrap();
    assert_tracks_match(&t0, &t1, |p| rotate(p, a), 7);
}

#[test]
fn mirrored_scene_with_mirrored_noise_gives_the_mirrored_trajectory() {
    // Jitter is drawn in the world frame, so the mirror test starts from the exact neutral shape.
    let mut s = symmetric_scene();
    s.linkbots[0].jitter.shape = 0.0;
    let plan = Plan::compile(&s);
    let mut mplan = Plan::compile(&s.mirrored());
    mplan.noise_frame = Some(linkbots_sim::plan::NoiseFrame {
        m: [-1.0, 0.0, 0.0, 1.0],
        rot_sign: -1.0,
    });
    let t0 = linkbots_sim::run_one(&plan, 4, 0, 50).unwrap();
    let t1 = linkbots_sim::run_one(&mplan, 4, 0, 50).unwrap();
    assert_tracks_match(&t0, &t1, |p| [-p[0], p[1]], 7);
    // And the mirror is not trivially the same trajectory.
    assert!((t0.x[7 * 30] + t1.x[7 * 30]).abs() < 1e-6 && t0.x[7 * 30].abs() > 1e-3);
}

/// Without the closing wall projection (`closing_walls = "off"`) a chain driven into a wall
/// still never crosses it: the projection before the rigid-link solve puts every bot back at
/// d/2, and what the solve moves it after that is about one step's motion (a bot the solve
/// pulls toward the wall was not touching it, so it is not held to the wall's tangent).
/// Measured at every step's end over 4 s of 64 replicas pushing into the wall (2026-12-25):
/// with the closing pass on, no bot is inside and the worst link is 0.9997 % off (the settle
/// rounds' 1 % tolerance); with it off, 7.8 % of the bot-frames at the wall are inside, by
/// 0.0048 cm on average and 0.022 cm at most (0.3 % and 1.4 % of d; one step of
/// self-propulsion is v0 dt = 0.008 cm), and the worst link is 0.08 % off. The bounds are 4
/// steps of propulsion for the deepest and one for the mean. If the option dropped the wall
/// pass before the solve as well, bots would walk through the wall.
#[test]
fn without_the_closing_wall_pass_bots_stay_at_the_wall() {
    for closing in [ClosingWalls::On, ClosingWalls::Off] {
        let mut scene = common::wall_scene(40.0, 30.0, 4.0);
        scene.integrator.closing_walls = closing;
        let plan = Plan::compile(&scene);
        assert_eq!(plan.closing_walls, closing == ClosingWalls::On);
        let r = plan.radius;
        let tracks = run_batch(&plan, 5, &replicas(64), 1).unwrap();
        let bots = plan.topo.bots;
        let (mut deepest, mut worst_link, mut touching) = (0.0_f64, 0.0_f64, 0usize);
        let (mut inside, mut sum_depth) = (0usize, 0.0_f64);
        for t in &tracks {
            assert!(t.failure.is_none());
            for f in 0..t.frames() {
                for i in 0..bots {
                    // The wall is y = 0, approached from below.
                    let depth = t.y[f * bots + i] + r;
                    deepest = deepest.max(depth);
                    touching += usize::from(depth > -1e-6);
                    if depth > 1e-9 {
                        inside += 1;
                        sum_depth += depth;
                    }
                }
                for link in &plan.topo.links {
                    let (a, b) = (f * bots + link.inner, f * bots + link.outer);
                    let len = dist2([t.x[a], t.y[a]], [t.x[b], t.y[b]]).sqrt();
                    worst_link = worst_link.max((len / link.rest - 1.0).abs());
                }
            }
        }
        eprintln!(
            "{closing:?}: touching {touching}, inside {inside}, mean depth {:e}, deepest {deepest:e}, worst link {worst_link:e}",
            sum_depth / inside.max(1) as f64
        );
        assert!(
            touching > 1000,
            "{closing:?}: the chains must reach the wall ({touching})"
        );
        let step = plan.v0 * plan.dt;
        if closing == ClosingWalls::On {
            assert!(
                deepest <= 1e-9,
                "closing pass on: a bot {deepest:e} cm inside"
            );
        } else {
            let mean = sum_depth / inside.max(1) as f64;
            assert!(
                deepest < 4.0 * step,
                "closing pass off: {deepest:e} cm inside"
            );
            assert!(
                mean < step,
                "closing pass off: {mean:e} cm inside on average"
            );
        }
        assert!(worst_link < 0.01, "{closing:?}: link off by {worst_link:e}");
    }
}
