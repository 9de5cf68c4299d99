//! Hard cases that must stay numerically stable (issue 7, "Hard cases").
//!
//! Each test drives the engine into a configuration where an explicit penalty-spring integrator
//! is most likely to fail: coincident bots, joints exactly at their notch limits, straight and
//! floppy chains, a bot jammed in a gap narrower than itself, wall corners and wedges, re-entrant
//! corners of polygonal objects, a time step just below the computed stability limit, two
//! interlocked link-bots, and a run of 10^8 bot-steps. Every test runs at least 10^6 steps of 8
//! replicas (release mode) and checks, at every step (or every few steps where said), that no
//! failure was recorded, that every coordinate is finite, and that the constraint violations stay
//! below stated bounds: relative link-length error |r - L| / L, bot overlap (d - r) / d, wall
//! penetration (d/2 - distance) / d, object penetration, and the notch excess g (rad). The bounds
//! were set from the values the engine produced (printed with `--nocapture`; the measured value
//! is given next to each bound) with a clear margin, so a regression fails loudly.
//!
//! Run: `cargo test --release -p linkbots --test hard_cases -- --nocapture`.
#![allow(clippy::unwrap_used)]

use linkbots_sim::geometry::{dist2, nearest_on_wall, signed_distance};
use linkbots_sim::scene::{LinkbotSpec, NotchForm, Scene, Scheme, Shape, Wall};
use linkbots_sim::topology::{shape_positions, v_angle, wrap_half_open};
use linkbots_sim::{Batch, Plan, check_initial_overlap};
use std::f64::consts::PI;
use std::path::PathBuf;
use std::time::Instant;

/// Steps every hard case runs at least.
const MIN_STEPS: u64 = 1_000_000;
/// Engine seed of every case.
const SEED: u64 = 7;
/// One full batch of replicas.
const REPLICAS: [u64; 8] = [0, 1, 2, 3, 4, 5, 6, 7];
/// Wall penetration allowed by every case, as a fraction of d: walls are position projections,
/// so a bot should never end a step inside one beyond rounding (issue: d/2 - 1e-9).
const WALL_TOL: f64 = 1e-9;

fn fixture(name: &str) -> Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fixtures/hard")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    linkbots_scene::parse(&text, &path.display().to_string(), name).unwrap()
}

/// Sets the duration so the scene runs exactly `steps` steps.
fn with_steps(mut scene: Scene, steps: u64) -> Scene {
    scene.integrator.duration = steps as f64 * scene.integrator.dt;
    assert_eq!(scene.integrator.steps(), steps);
    scene
}

/// Worst constraint violations seen over a run (all real lanes).
#[derive(Debug, Default, Clone)]
struct Worst {
    /// Max |r - L| / L over links.
    link: f64,
    /// Max |r - L| / L over links after the settling steps.
    link_settled: f64,
    /// First sample with a bot more than `WALL_TOL` d inside a wall: (step, replica, bot, depth / d).
    wall_first: Option<(u64, u64, usize, f64)>,
    /// Max (d - r) / d over all bot pairs.
    overlap: f64,
    /// Max (d/2 - distance to wall) / d over bots and walls (negative: never touched).
    wall: f64,
    /// Max (d/2 - signed distance to object surface) / d.
    object: f64,
    /// Max notch excess g (rad) over joints, counted after the settling steps.
    notch: f64,
    /// Number of (step, lane, pair) samples with two bots exactly coincident (r == 0).
    coincident: u64,
    /// Non-finite coordinates seen.
    non_finite: u64,
    /// Highest bot centre y (cm).
    top: f64,
    /// Mean link length per check (over links and lanes), in check order.
    mean_link: Vec<f64>,
}

/// What a checked run produced.
struct Outcome {
    worst: Worst,
    /// (replica, failure description) for every lane with a recorded failure.
    failures: Vec<(u64, String)>,
    steps: u64,
    secs: f64,
    bot_steps: f64,
}

/// Measures one lane's state into `w`.
fn measure(plan: &Plan, b: &Batch, lane: usize, w: &mut Worst, settled: bool) -> (f64, usize) {
    let d = plan.d;
    let nb = plan.topo.bots;
    let p: Vec<[f64; 2]> = (0..nb).map(|i| b.pos(i, lane)).collect();
    for (i, q) in p.iter().enumerate() {
        w.top = w.top.max(q[1]);
        if !(q[0].is_finite() && q[1].is_finite() && b.heading(i, lane).is_finite()) {
            w.non_finite += 1;
        }
    }
    let (mut sum, mut count) = (0.0, 0);
    for l in &plan.topo.links {
        let r = dist2(p[l.inner], p[l.outer]).sqrt();
        w.link = w.link.max((r - l.rest).abs() / l.rest);
        if settled {
            w.link_settled = w.link_settled.max((r - l.rest).abs() / l.rest);
        }
        sum += r;
        count += 1;
    }
    for i in 0..nb {
        for j in i + 1..nb {
            let r = dist2(p[i], p[j]).sqrt();
            w.overlap = w.overlap.max((d - r) / d);
            if r == 0.0 {
                w.coincident += 1;
            }
        }
        for wall in &plan.walls {
            let q = nearest_on_wall(p[i], wall);
            let r = dist2(p[i], q).sqrt();
            let depth = (plan.radius - r) / d;
            w.wall = w.wall.max(depth);
            if depth >= WALL_TOL && w.wall_first.is_none() {
                w.wall_first = Some((b.steps_taken(), b.replicas()[lane], i, depth));
            }
        }
        for (oi, o) in plan.objects.iter().enumerate() {
            let [ox, oy, oa] = b.object(oi, lane);
            let (sn, cs) = oa.sin_cos();
            let rel = [p[i][0] - ox, p[i][1] - oy];
            let body = [cs * rel[0] + sn * rel[1], -sn * rel[0] + cs * rel[1]];
            let (sd, _) = signed_distance(body, &o.spec.shape);
            w.object = w.object.max((plan.radius - sd) / d);
        }
    }
    if settled {
        w.notch = w.notch.max(max_notch_excess(plan, &p));
    }
    (sum, count)
}

/// Largest notch excess g = |wrap_half_open(c_b - c_a)| - (theta_a + theta_b) / 2 + onset over the
/// joints of a configuration (docs/model.md, step 3).
fn max_notch_excess(plan: &Plan, p: &[[f64; 2]]) -> f64 {
    let links = &plan.topo.links;
    let centre = |k: usize| {
        let l = links[k];
        let (a, b) = (p[l.inner], p[l.outer]);
        (b[1] - a[1]).atan2(b[0] - a[0]) + l.offset
    };
    plan.topo
        .joints
        .iter()
        .map(|j| {
            let (la, lb) = (links[j.a], links[j.b]);
            wrap_half_open(centre(j.b) - centre(j.a)).abs() - 0.5 * (la.width + lb.width)
                + plan.notch_onset
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Runs `plan.steps` steps of a batch, measuring every `every` steps (and at step 0); the notch
/// excess and `link_settled` count only after `settle` steps.
fn run_checked(plan: &Plan, replicas: &[u64], every: u64, settle: u64) -> Outcome {
    let t0 = Instant::now();
    let mut b = Batch::new(plan, SEED, replicas).unwrap();
    let mut w = Worst {
        wall: f64::NEG_INFINITY,
        object: f64::NEG_INFINITY,
        notch: f64::NEG_INFINITY,
        top: f64::NEG_INFINITY,
        ..Worst::default()
    };
    let check = |b: &Batch, w: &mut Worst, step: u64| {
        let (mut sum, mut n) = (0.0, 0);
        for lane in 0..b.lanes() {
            if b.failures()[lane].is_some() {
                continue;
            }
            let (s, c) = measure(plan, b, lane, w, step >= settle);
            sum += s;
            n += c;
        }
        if n > 0 {
            w.mean_link.push(sum / n as f64);
        }
    };
    check(&b, &mut w, 0);
    for step in 1..=plan.steps {
        b.step(plan);
        if step % every == 0 || step == plan.steps {
            check(&b, &mut w, step);
        }
    }
    let failures = b
        .failures()
        .iter()
        .zip(b.replicas())
        .filter_map(|(f, &r)| f.map(|f| (r, format!("{f:?}"))))
        .collect();
    Outcome {
        worst: w,
        failures,
        steps: b.steps_taken(),
        secs: t0.elapsed().as_secs_f64(),
        bot_steps: (b.steps_taken() as f64) * (plan.topo.bots * replicas.len()) as f64,
    }
}

fn report(name: &str, o: &Outcome) {
    let w = &o.worst;
    eprintln!(
        "{name}: {} steps, {:.2e} bot-steps, {:.2} s; link {:.4} (settled {:.4}), overlap {:.4} d, wall {:.3e} d, \
         object {:.4} d, notch {:.4} rad, coincident {}, non-finite {}, failures {:?}, \
         first wall penetration (step, replica, bot, depth/d) {:?}",
        o.steps,
        o.bot_steps,
        o.secs,
        w.link,
        w.link_settled,
        w.overlap,
        w.wall,
        w.object,
        w.notch,
        w.coincident,
        w.non_finite,
        o.failures,
        w.wall_first
    );
}

/// The checks every case shares: it ran at least 10^6 steps, nothing failed, everything stayed
/// finite, and no bot ended a step inside a wall.
fn assert_clean(name: &str, o: &Outcome) {
    assert!(o.steps >= MIN_STEPS, "{name}: only {} steps", o.steps);
    assert!(o.failures.is_empty(), "{name}: failures {:?}", o.failures);
    assert_eq!(o.worst.non_finite, 0, "{name}: non-finite coordinates");
    assert!(
        o.worst.wall < WALL_TOL,
        "{name}: wall penetration {:e} d (bound {WALL_TOL:e} d), first (step, replica, bot, depth/d) {:?}",
        o.worst.wall,
        o.worst.wall_first
    );
}

fn assert_bounds(name: &str, o: &Outcome, link: f64, overlap: f64) {
    assert!(
        o.worst.link < link,
        "{name}: link error {} (bound {link})",
        o.worst.link
    );
    assert!(
        o.worst.overlap < overlap,
        "{name}: overlap {} d (bound {overlap} d)",
        o.worst.overlap
    );
}

fn free_bots(positions: &[[f64; 2]], heading: f64) -> Scene {
    let mut s = Scene::empty("free-bots");
    for p in positions {
        s.linkbots.push(LinkbotSpec::free_bot(p[0], p[1], heading));
    }
    s
}

// 1. Two bots exactly coincident.

/// Coincident (or overlapping) bots cannot be started: `Batch::new`, `check_initial_overlap` and
/// the scene parser all refuse them with a message naming the two bots and their distance. Bot
/// state is private to the engine, so a test cannot place two bots on each other after creation;
/// `coincident_bots_pressed_into_a_corner_stay_finite` makes the dynamics do it instead.
#[test]
fn coincident_bots_are_refused_at_start() {
    for gap in [0.0, 1e-12] {
        let plan = Plan::compile(&free_bots(&[[0.0, 0.0], [gap, 0.0]], 0.0));
        let err = Batch::new(&plan, SEED, &REPLICAS).unwrap_err().message;
        eprintln!("free bots {gap:e} cm apart: {err}");
        assert!(
            err.contains("bot 0 of linkbot 0 and bot 0 of linkbot 1 overlap")
                && err.contains("centres 0.0000 cm apart"),
            "{err}"
        );
        assert!(check_initial_overlap(&plan).is_err());
    }
    // A chain folded back on itself: bots 0 and 2 coincide while both links have length L.
    let mut s = Scene::empty("folded");
    s.linkbots.push(LinkbotSpec {
        n: 3,
        shape: Shape::Explicit(vec![[1.6, 0.0], [0.0, 0.0], [1.6, 0.0]]),
        ..LinkbotSpec::default_chain()
    });
    let err = Batch::new(&Plan::compile(&s), SEED, &REPLICAS)
        .unwrap_err()
        .message;
    assert!(
        err.contains("bot 0 of linkbot 0 and bot 2 of linkbot 0 overlap"),
        "{err}"
    );
    // The same through a scene file: refused with file, line and field.
    let text = "[[linkbot]]\nn = 3\npositions = [[1.6, 0], [0, 0], [1.6, 0]]\n";
    let e = linkbots_scene::parse(text, "folded.toml", "folded").unwrap_err();
    let msg = e.to_string();
    eprintln!("{msg}");
    assert!(
        msg.starts_with("folded.toml:") && msg.contains("initial bots overlap"),
        "{msg}"
    );
}

/// Two free bots in a dead-end channel exactly one bot wide (walls at y = 0 and y = d, end wall at
/// x = 0), both heading into the end, with sterics weaker than propulsion (steric_rate 1 /s, so
/// the largest push apart, k d = 1.5 cm/s, is below v0 = 8 cm/s). The side walls hold every bot
/// centre at y = d/2 and the end wall stops both at x = d/2, so the projections put the two bots
/// on exactly the same point and the steric kernel sees r = 0 exactly, step after step: it must
/// take its coincident-bot branch without producing NaN. Once without noise and once with the
/// default noise.
#[test]
fn coincident_bots_at_the_end_of_a_channel_stay_finite() {
    let d = 1.5;
    let mut counts = Vec::new();
    for noise in [false, true] {
        let mut s = free_bots(&[[0.5 * d, 0.5 * d], [1.5 * d, 0.5 * d]], PI);
        s.physics.steric_rate = 1.0;
        if !noise {
            s.physics.d_t = 0.0;
            s.physics.d_r = 0.0;
        }
        let seg = |a: [f64; 2], b: [f64; 2]| Wall::Segment { a, b };
        s.walls = vec![
            seg([0.0, 0.0], [30.0, 0.0]),
            seg([0.0, d], [30.0, d]),
            seg([0.0, 0.0], [0.0, d]),
        ];
        let plan = Plan::compile(&with_steps(s, MIN_STEPS));
        let o = run_checked(&plan, &REPLICAS, 1, 0);
        let name = format!("coincident in a channel (noise {noise})");
        report(&name, &o);
        assert_clean(&name, &o);
        counts.push(o.worst.coincident);
    }
    // The bots must really have met: measured 3 999 168 coincident (step, lane) samples out of
    // 8e6 without noise (the second bot's heading turns round after ~500 s and it leaves), 1702
    // with noise.
    assert!(
        counts[0] >= 3_000_000 && counts[1] >= 500,
        "coincident samples {counts:?}"
    );
}

// 2. A chain exactly at its notch limits.

/// Link directions of an N = 7 chain turned from neutral so that joints sit exactly at g = 0:
/// `centre_only` opens the V to 2 alpha_c + theta_c (the upper end of the breathing range), else
/// every joint (centre, junction and interior side joints) is at its limit (a zigzag).
fn at_limits(centre_only: bool, form: NotchForm, quiet: bool) -> Scene {
    let mut ch = LinkbotSpec::default_chain();
    let (tc, ts) = (ch.theta_c, ch.theta_s);
    // Window centre of link j = heading + delta_j, so a joint's excess is
    // |delta_b - delta_a| - (theta_a + theta_b) / 2.
    let delta: [f64; 6] = if centre_only {
        [0.0, -tc / 2.0, -tc / 2.0, tc / 2.0, tc / 2.0, 0.0]
    } else {
        let j = (tc + ts) / 2.0;
        let (l, r) = (-tc / 2.0, tc / 2.0);
        [l + j - ts, l + j, l, r, r - j, r - j + ts]
    };
    let d = 1.5;
    let pos = shape_positions(&ch, d, |k| delta[k]);
    if centre_only {
        // Only the centre links turn; the arms follow rigidly.
        let v = v_angle(&pos);
        assert!((v - (2.0 * ch.alpha_c(d) + tc)).abs() < 1e-12, "V {v}");
    }
    ch.shape = Shape::Explicit(pos);
    let mut s = Scene::empty("at-limits");
    s.physics.notch_form = form;
    if quiet {
        s.physics.v0 = 0.0;
        s.physics.d_t = 0.0;
        s.physics.d_r = 0.0;
    }
    s.linkbots.push(ch);
    with_steps(s, MIN_STEPS)
}

#[test]
fn chain_exactly_at_its_notch_limits() {
    for centre_only in [true, false] {
        let scene = at_limits(centre_only, NotchForm::Continuous, false);
        let plan = Plan::compile(&scene);
        let Shape::Explicit(p0) = &scene.linkbots[0].shape else {
            unreachable!()
        };
        let g0 = max_notch_excess(&plan, p0);
        assert!(g0.abs() < 1e-12, "start not at the limit: g = {g0}");
        for form in [NotchForm::Continuous, NotchForm::Literal] {
            let mut sc = at_limits(centre_only, form, false);
            // The literal jump's own limit (kappa dt / L < 0.1 L) is below the default dt.
            let lim = Plan::compile(&sc).stability_limit().dt_max;
            if sc.integrator.dt >= lim {
                sc.integrator.dt = 0.9 * lim;
                sc = with_steps(sc, MIN_STEPS);
            }
            let plan = Plan::compile(&sc);
            let o = run_checked(&plan, &REPLICAS, 1, 0);
            let name = format!("at limits (centre only {centre_only}, {form:?})");
            report(&name, &o);
            assert_clean(&name, &o);
            // Measured (continuous, literal): link 0.043, 0.31; overlap 0.023, 0.13 d;
            // notch excess 0.033, 0.076 rad. The literal form jumps to kappa at g = 0+, so a chain sitting on
            // its limit is kicked every time it touches it.
            let (link, overlap) = match form {
                NotchForm::Continuous => (0.1, 0.05),
                NotchForm::Literal => (0.4, 0.2),
            };
            assert_bounds(&name, &o, link, overlap);
            assert!(o.worst.notch < 0.3, "{name}: notch {}", o.worst.notch);
        }
    }
    // No propulsion and no noise: a chain exactly at its limits has no force to move it (the
    // continuous barrier is 0 at g = 0), so it must stay where it is.
    let scene = at_limits(false, NotchForm::Continuous, true);
    let plan = Plan::compile(&scene);
    let mut b = Batch::new(&plan, SEED, &[0]).unwrap();
    let start: Vec<[f64; 2]> = (0..7).map(|i| b.pos(i, 0)).collect();
    for _ in 0..MIN_STEPS {
        b.step(&plan);
    }
    let moved = (0..7)
        .map(|i| dist2(b.pos(i, 0), start[i]).sqrt())
        .fold(0.0, f64::max);
    eprintln!("at limits, no drive: largest displacement after 1e6 steps {moved:e} cm");
    // Measured: 0 (or rounding level); allow 1e-9 cm.
    assert!(
        moved < 1e-9,
        "a chain at rest at its limits moved {moved} cm"
    );
    assert!(b.failures()[0].is_none());
}

// 3. A straight chain (collinear bots).

#[test]
fn straight_chain() {
    let mut s = Scene::empty("straight");
    s.linkbots.push(LinkbotSpec {
        shape: Shape::Straight,
        ..LinkbotSpec::default_chain()
    });
    let plan = Plan::compile(&with_steps(s, MIN_STEPS));
    // The straight start is ~56 deg past the centre limit; measure the notch excess after 20 s.
    let o = run_checked(&plan, &REPLICAS, 1, 20_000);
    report("straight", &o);
    assert_clean("straight", &o);
    // Measured: link 0.28 in the first steps (the barrier 56 deg past the limit pulls the chain
    // round at hundreds of cm/s), 0.082 after 20 s; overlap 0.02 d; notch excess after 20 s
    // 0.13 rad.
    assert_bounds("straight", &o, 0.4, 0.05);
    assert!(
        o.worst.link_settled < 0.1,
        "settled link error {}",
        o.worst.link_settled
    );
    assert!(o.worst.notch < 0.3, "notch {}", o.worst.notch);
}

// 4. Floppy N = 31 chains, every notch 180 deg.

#[test]
fn floppy_n31_chain() {
    let mut s = Scene::empty("floppy-31");
    s.linkbots.push(LinkbotSpec {
        n: 31,
        theta_c: PI,
        theta_s: PI,
        ..LinkbotSpec::default_chain()
    });
    let plan = Plan::compile(&with_steps(s, MIN_STEPS));
    // Checked every 5th step: the 465 pair distances per lane cost more than the step itself.
    let o = run_checked(&plan, &REPLICAS, 5, 0);
    report("floppy N = 31", &o);
    assert_clean("floppy N = 31", &o);
    // Measured: link 0.156, overlap 0.116 d; 180 deg windows never stop overlapping (g = -pi/2
    // at most).
    assert_bounds("floppy N = 31", &o, 0.25, 0.2);
    assert!(o.worst.notch <= 0.0, "notch {}", o.worst.notch);
}

// 5. A link-bot jammed in a gap narrower than d.

/// The centre bot ends up between the two wall ends, touching both; the engine projects it out of
/// one wall end and then out of the other, which pushes it back into the first.
#[test]
fn linkbot_jammed_in_a_gap_narrower_than_d() {
    let plan = Plan::compile(&fixture("gap-narrow.toml"));
    let o = run_checked(&plan, &REPLICAS, 1, 0);
    report("gap 0.8 d", &o);
    // Nothing passes: a bot centre in the gap is at least d/2 from both wall ends, so it stays
    // below y = -sqrt((d/2)^2 - (gap/2)^2) = -0.45 cm. Measured: -0.415 cm (the
    // wall penetration below).
    let top = o.worst.top;
    eprintln!("gap 0.8 d: highest bot centre y = {top} cm");
    assert!(top < -0.45 + 1e-9, "a bot got into the gap: y = {top}");
    // Measured: link 0.089, overlap 0.044 d; wall penetration 0.027 d (first: step 203, replica 7, centre bot 3,
    // 0.0058 d).
    assert_bounds("gap 0.8 d", &o, 0.15, 0.1);
    assert_clean("gap 0.8 d", &o);
}

// 6. Bots pressed into the corner of two walls.

#[test]
fn linkbot_pressed_into_a_right_angle_corner() {
    let plan = Plan::compile(&fixture("corner.toml"));
    let o = run_checked(&plan, &REPLICAS, 1, 0);
    report("right-angle corner", &o);
    assert_clean("right-angle corner", &o);
    // Measured: link 0.084, overlap 0.063 d, wall 7e-17 d.
    assert_bounds("right-angle corner", &o, 0.15, 0.1);
}

/// An acute wedge: projecting out of one wall pushes a bot into the other, and the engine
/// projects the walls one after another, once each.
#[test]
fn linkbot_pressed_into_an_acute_wedge() {
    let plan = Plan::compile(&fixture("wedge.toml"));
    let o = run_checked(&plan, &REPLICAS, 1, 0);
    report("45 deg wedge", &o);
    assert_clean("45 deg wedge", &o);
    // Measured: link 0.083, overlap 0.139 d (bots squeezed into the apex), wall 4e-16 d.
    assert_bounds("45 deg wedge", &o, 0.15, 0.2);
}

// 7. Contact with the corners of the L and cross objects.

#[test]
fn linkbot_in_the_re_entrant_corner_of_an_l() {
    let plan = Plan::compile(&fixture("object-l.toml"));
    let o = run_checked(&plan, &REPLICAS, 1, 0);
    report("L corner", &o);
    assert_clean("L corner", &o);
    // Measured: link 0.0996, overlap 0.066 d, object penetration 0.245 d. Contacts are penalty
    // springs (200 /s) and the whole chain pushes through its centre bot: the same chain against
    // a flat face of a fixed square reaches 0.193 d, the re-entrant corner adds about a quarter.
    assert_bounds("L corner", &o, 0.15, 0.1);
    assert!(o.worst.object > 0.0, "never touched the L");
    assert!(
        o.worst.object < 0.35,
        "object penetration {} d",
        o.worst.object
    );
}

#[test]
fn linkbot_in_a_re_entrant_corner_of_a_cross() {
    let plan = Plan::compile(&fixture("object-cross.toml"));
    let o = run_checked(&plan, &REPLICAS, 1, 0);
    report("cross corner", &o);
    assert_clean("cross corner", &o);
    // Measured: link 0.057, overlap 0.038 d, object penetration 0.087 d (the cross gives way).
    assert_bounds("cross corner", &o, 0.15, 0.1);
    assert!(o.worst.object > 0.0, "never touched the cross");
    assert!(
        o.worst.object < 0.15,
        "object penetration {} d",
        o.worst.object
    );
}

// 8. dt just below the computed stability limit.

fn near_limit(scheme: Scheme, factor: f64) -> Plan {
    let mut s = fixture("dt-limit.toml");
    s.integrator.scheme = scheme;
    let lim = Plan::compile(&s).stability_limit();
    s.integrator.dt = factor * lim.dt_max;
    let plan = Plan::compile(&with_steps(s, MIN_STEPS));
    eprintln!(
        "{scheme:?}: stability limit {:.4e} s ({}), dt = {:.4e} s",
        lim.dt_max, lim.effect, plan.dt
    );
    plan
}

#[test]
fn dt_just_below_the_stability_limit_consistent() {
    let plan = near_limit(Scheme::Consistent, 0.95);
    let o = run_checked(&plan, &REPLICAS, 1, 0);
    report("dt = 0.95 dt_max (consistent)", &o);
    assert_clean("dt = 0.95 dt_max (consistent)", &o);
    // Measured: link 0.18, overlap 0.049 d, notch excess 0.24 rad, wall 4e-15 d.
    assert_bounds("dt = 0.95 dt_max (consistent)", &o, 0.3, 0.1);
}

/// The literal map at 0.95 of its computed limit. With the springs' limit alone (1.5811e-3 s)
/// replicas 0, 1, 2, 7 broke a link (LinkBroken) at steps 3628, 4191, 3015, 1696, and at 0.9 of it
/// replica 6 at step 852572; the limit now also bounds the literal notch's per-step kick
/// (k dt^2 / L < 0.1 L: 1.1314e-3 s), which this case checks is enough.
#[test]
fn dt_just_below_the_stability_limit_paper() {
    let plan = near_limit(Scheme::Paper, 0.95);
    let o = run_checked(&plan, &REPLICAS, 1, 0);
    report("dt = 0.95 dt_max (paper)", &o);
    assert_clean("dt = 0.95 dt_max (paper)", &o);
    assert_bounds("dt = 0.95 dt_max (paper)", &o, 0.3, 0.2);
}

// 9. Two entangled link-bots.

#[test]
fn two_entangled_linkbots() {
    let plan = Plan::compile(&fixture("entangled.toml"));
    let o = run_checked(&plan, &REPLICAS, 1, 0);
    report("entangled", &o);
    assert_clean("entangled", &o);
    // Measured: link 0.076, overlap 0.091 d.
    assert_bounds("entangled", &o, 0.15, 0.15);
}

// 10. Very long runs: drift of the link lengths.

#[test]
fn long_run_link_lengths_do_not_drift() {
    let steps = 1_800_000;
    let mut s = Scene::empty("long");
    s.linkbots.push(LinkbotSpec::default_chain());
    let plan = Plan::compile(&with_steps(s, steps));
    let o = run_checked(&plan, &REPLICAS, 100, 0);
    report("long run", &o);
    assert!(o.bot_steps >= 1e8, "{} bot-steps", o.bot_steps);
    assert_clean("long run", &o);
    // Measured: link 0.035, overlap 0.011 d.
    assert_bounds("long run", &o, 0.1, 0.05);
    let m = &o.worst.mean_link;
    let k = m.len() / 10;
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (first, last) = (mean(&m[..k]), mean(&m[m.len() - k..]));
    let drift = (last - first).abs() / 1.6;
    eprintln!(
        "long run: mean link length first 10 % {first:.6} cm, last 10 % {last:.6} cm, drift {drift:.2e} L"
    );
    // Measured: first 10 % 1.600936 cm, last 10 % 1.600943 cm, drift 4.3e-6 L; the sampling
    // error of each mean is about 6e-5 L (link fluctuation ~0.01 cm over ~8600 samples).
    assert!(drift < 5e-4, "link length drifted by {drift} L");
}

// 11. A dt above the stability limit is refused with the limit in the message.

#[test]
fn dt_above_the_stability_limit_is_refused_with_the_limit() {
    let scene = |scheme: &str, dt: f64| {
        format!(
            "[integrator]\nscheme = \"{scheme}\"\ndt = {dt:e}\nduration = 1\n\n[[linkbot]]\nn = 7\n"
        )
    };
    // The limits, from the scene itself: consistent 1.6e-3 s (notch), paper 1.1314e-3 s (the
    // literal notch's per-step kick).
    for (scheme, effect, limit) in [
        ("consistent", "notch", "1.6000e-3"),
        ("paper", "notch (literal jump)", "1.1314e-3"),
    ] {
        let ok = linkbots_scene::parse(&scene(scheme, 1e-3), "dt.toml", "dt").unwrap();
        let lim = Plan::compile(&ok).stability_limit();
        assert_eq!(format!("{:.4e}", lim.dt_max), limit);
        assert_eq!(lim.effect, effect);
        for dt in [lim.dt_max, 1.01 * lim.dt_max, 0.01] {
            let e = linkbots_scene::parse(&scene(scheme, dt), "dt.toml", "dt").unwrap_err();
            let msg = e.to_string();
            assert!(
                msg.starts_with("dt.toml:3: integrator.dt:")
                    && msg.contains("stability limit")
                    && msg.contains(effect)
                    && msg.contains(&format!("dt must be below {limit} s")),
                "{msg}"
            );
        }
        eprintln!(
            "{}",
            linkbots_scene::parse(&scene(scheme, 2e-3), "dt.toml", "dt").unwrap_err()
        );
        assert!(linkbots_scene::parse(&scene(scheme, 0.95 * lim.dt_max), "dt.toml", "dt").is_ok());
    }
}

// 12. Solid bodies (issue 12): a link is a solid bar. Each case drives a chain where only bot
// centres used to be kept out, and checks at every step, from the positions alone
// (`linkbots_analysis::solid`, not the engine's contact code), that no link crosses a wall,
// enters an object or crosses another link, that nothing went non-finite, and that no link is
// more than 2 % off its length.

/// Worst relative link-length error the rigid links may show in these deliberately rough cases,
/// as in the shipped scenes (`tests/solid_bodies.rs`).
const SOLID_STRETCH: f64 = 0.02;

fn solid_scene(text: &str, name: &str) -> Scene {
    let s = linkbots_scene::parse(text, &format!("{name}.toml"), name).unwrap();
    with_steps(s, MIN_STEPS)
}

/// Runs a scene for its steps, auditing every step of every lane; returns the summed audit.
fn run_solid(name: &str, scene: &Scene) -> linkbots_analysis::solid::Audit {
    use linkbots_analysis::solid::{Audit, audit_frame, scene_links};
    let t0 = Instant::now();
    let plan = Plan::compile(scene);
    let links = scene_links(scene);
    let mut b = Batch::new(&plan, SEED, &REPLICAS).unwrap();
    let mut total = Audit::default();
    let mut first_bad: Option<(u64, usize)> = None;
    for step in 0..=plan.steps {
        if step > 0 {
            b.step(&plan);
        }
        for lane in 0..b.lanes() {
            let bots: Vec<[f64; 2]> = (0..plan.topo.bots).map(|i| b.pos(i, lane)).collect();
            let objs: Vec<[f64; 3]> = (0..b.objects()).map(|o| b.object(o, lane)).collect();
            let a = audit_frame(scene, &links, &bots, &objs);
            if a.frames == 0 {
                panic!("{name}: non-finite state at step {step}, lane {lane}");
            }
            if (a.violations() > 0 || a.worst_stretch > SOLID_STRETCH) && first_bad.is_none() {
                first_bad = Some((step, lane));
            }
            total.add(&a);
        }
    }
    eprintln!(
        "{name}: {} steps x 8 lanes in {:.1} s: {total:?}, first violation (step, lane) {first_bad:?}",
        plan.steps,
        t0.elapsed().as_secs_f64()
    );
    assert!(
        b.failures().iter().all(|f| f.is_none()),
        "{name}: {:?}",
        b.failures()
    );
    assert_eq!(
        total.violations(),
        0,
        "{name}: {total:?}, first at {first_bad:?}"
    );
    assert!(
        total.worst_stretch < SOLID_STRETCH,
        "{name}: worst link stretch {} (bound {SOLID_STRETCH}), first at {first_bad:?}",
        total.worst_stretch
    );
    total
}

#[test]
fn chain_pushed_sideways_along_a_wall_past_a_gap_edge() {
    // A stiff chain translating along the wall (theta_c = alpha_s = 20: the translation gait)
    // meets a gap 1.2 d wide: its arm must ride round the gap edges, never straddle them.
    let s = solid_scene(
        "[[linkbot]]\nn = 7\ntheta_c = 20\nalpha_s = 20\nposition = [-12, -1.6]\nheading = 60\n\
         jitter = { position = 0.3, heading = 10, shape = 3 }\n\
         [[wall]]\nsegment = [[-40, 0], [40, 0]]\ngap = 1.8\n",
        "gap-edge",
    );
    run_solid("chain along a wall past a gap edge", &s);
}

#[test]
fn chain_driven_into_a_free_wall_end() {
    // Head-on into the free end of a thin wall, the end point aimed between two bots.
    let s = solid_scene(
        "[[linkbot]]\nn = 7\ntheta_c = 40\nalpha_s = 30\nposition = [0.8, -6]\nheading = 90\n\
         jitter = { position = 0.3, heading = 5, shape = 3 }\n\
         [[wall]]\nsegment = [[0, 0], [0, 20]]\n",
        "wall-end",
    );
    run_solid("chain into a free wall end", &s);
}

#[test]
fn chain_pressed_against_an_object_corner() {
    // A heavy (low mobility) triangle with a corner pointing at the chain's arm.
    let s = solid_scene(
        "[[linkbot]]\nn = 9\ntheta_c = 90\nalpha_s = 60\nposition = [0, -5]\nheading = 90\n\
         jitter = { position = 0.5, heading = 5, shape = 3 }\n\
         [[object]]\nshape = \"triangle\"\nsize = 4\nposition = [2.4, 0]\nangle = 30\nmobility = 0.05\n",
        "object-corner",
    );
    run_solid("chain against an object corner", &s);
}

#[test]
fn two_chains_driven_into_each_other_link_first() {
    // Two floppy chains head-on, offset so the vertex of each meets the other's arm.
    let s = solid_scene(
        "[[linkbot]]\nn = 7\ntheta_c = 90\nalpha_s = 75\nposition = [0, -3]\nheading = 90\n\
         jitter = { position = 0.4, heading = 5, shape = 3 }\n\
         [[linkbot]]\nn = 7\ntheta_c = 90\nalpha_s = 75\nposition = [1.6, 3]\nheading = -90\n\
         jitter = { position = 0.4, heading = 5, shape = 3 }\n\
         [[wall]]\narc = { center = [0, 0], radius = 12, start = 0, sweep = 360 }\n",
        "chains",
    );
    run_solid("two chains link-first", &s);
}
