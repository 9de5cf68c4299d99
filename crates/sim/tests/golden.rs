//! Golden trajectories: every standard scene, and variants that between them switch on every
//! kernel, scheme and step path (paper map, sub-steps, spring links in the consistent model,
//! several walls, arcs, polygon and disc objects, two chains, noise sums and frames, padded
//! batches), run for a few hundred steps from fixed seeds; the bits of every recorded value are
//! hashed and compared with hashes recorded from the engine before its modules were reorganised.
//! Any change of a single bit of any trajectory fails here: a refactor of the step must keep
//! these hashes, a deliberate change of the model records new ones (and says why).
#![allow(clippy::unwrap_used)]

use linkbots_sim::geometry::named_shape;
use linkbots_sim::plan::NoiseFrame;
use linkbots_sim::scene::{ClosingWalls, Increments, LinkbotSpec, ObjectSpec, Scene, Scheme, Wall};
use linkbots_sim::standard::standard_scenes;
use linkbots_sim::{Batch, Kernel, Plan, Track, run_batch};

/// FNV-1a over 64-bit words.
struct Fnv(u64);

impl Fnv {
    fn new() -> Fnv {
        Fnv(0xcbf2_9ce4_8422_2325)
    }

    fn word(&mut self, w: u64) {
        for byte in w.to_le_bytes() {
            self.0 ^= u64::from(byte);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    fn f64s(&mut self, v: &[f64]) {
        self.word(v.len() as u64);
        for x in v {
            self.word(x.to_bits());
        }
    }
}

fn hash_tracks(tracks: &[Track]) -> u64 {
    let mut h = Fnv::new();
    for t in tracks {
        h.word(t.replica);
        h.word(t.steps.len() as u64);
        for &s in &t.steps {
            h.word(s);
        }
        h.f64s(&t.x);
        h.f64s(&t.y);
        h.f64s(&t.phi);
        h.f64s(&t.objects);
        match t.failure {
            None => h.word(u64::MAX),
            Some(f) => {
                h.word(f.step);
                h.word(f.bot as u64);
                h.word(f.kind.name().len() as u64);
            }
        }
    }
    h.0
}

/// The final state of every lane of a batch (spare lanes excluded, as the public API does).
fn hash_batch(b: &Batch) -> u64 {
    let mut h = Fnv::new();
    h.word(b.steps_taken());
    for l in 0..b.lanes() {
        for i in 0..b.bots() {
            let [x, y] = b.pos(i, l);
            h.f64s(&[x, y, b.heading(i, l)]);
        }
        for o in 0..b.objects() {
            h.f64s(&b.object(o, l));
        }
        h.word(b.failures()[l].map_or(u64::MAX, |f| f.step));
    }
    h.0
}

fn chain(n: usize, x: f64, y: f64, heading_deg: f64) -> LinkbotSpec {
    LinkbotSpec {
        n,
        x,
        y,
        heading: heading_deg.to_radians(),
        ..LinkbotSpec::default_chain()
    }
}

fn jittered(mut c: LinkbotSpec) -> LinkbotSpec {
    c.jitter.position = 0.2;
    c.jitter.heading = 0.3;
    c.jitter.shape = 0.15;
    c
}

fn disc(x: f64, y: f64, radius: f64, mobility: f64) -> ObjectSpec {
    ObjectSpec::disc(x, y, radius, mobility)
}

fn square(x: f64, y: f64, angle: f64) -> ObjectSpec {
    ObjectSpec {
        kind: "square".into(),
        shape: named_shape("square", 2.0, 1.0).unwrap(),
        x,
        y,
        angle,
        mobility: 0.5,
        rot_mobility: 1.0,
        jitter: Default::default(),
    }
}

fn floor() -> Wall {
    Wall::Segment {
        a: [-1.0e3, 0.0],
        b: [1.0e3, 0.0],
    }
}

/// Scenes beyond the standard set, chosen so every kernel and step path runs somewhere.
fn variants() -> Vec<(&'static str, Scene)> {
    let mut out = Vec::new();
    // The paper's map: spring links, velocity-following headings, the literal notch.
    let mut s = Scene::empty("paper-n7-wall");
    s.integrator.scheme = Scheme::Paper;
    s.linkbots.push(jittered(chain(7, 0.0, -1.5, 90.0)));
    s.walls.push(floor());
    out.push(("paper-n7-wall", s));
    // Sub-steps with a disc and a wall.
    let mut s = Scene::empty("substep-n7-disc-wall");
    s.integrator.scheme = Scheme::Substep;
    s.integrator.substeps = 3;
    s.linkbots.push(jittered(chain(7, 0.0, -3.5, 90.0)));
    s.objects.push(disc(0.0, 0.0, 2.0, 0.5));
    s.walls.push(Wall::Segment {
        a: [-30.0, 3.0],
        b: [30.0, 3.0],
    });
    out.push(("substep-n7-disc-wall", s));
    // Spring links in the consistent model (no rigid-link solve), two chains.
    let mut s = Scene::empty("springs-two-chains");
    s.physics.link_iterations = 0;
    s.linkbots.push(jittered(chain(5, 0.0, -1.5, 90.0)));
    s.linkbots.push(jittered(chain(5, 6.0, -1.5, 100.0)));
    s.walls.push(floor());
    out.push(("springs-two-chains", s));
    // A gap between two wall segments (end points, several walls) with two chains heading
    // through it, a square and a disc in the way (object-object, link-object, object-wall).
    let mut s = Scene::empty("gap-two-chains-objects");
    s.linkbots.push(jittered(chain(7, 1.0, -2.5, 90.0)));
    s.linkbots.push(jittered(chain(5, 6.0, -3.0, 120.0)));
    s.walls.push(Wall::Segment {
        a: [-40.0, 0.0],
        b: [-0.6, 0.0],
    });
    s.walls.push(Wall::Segment {
        a: [2.6, 0.0],
        b: [40.0, 0.0],
    });
    s.objects.push(square(1.0, 2.0, 0.0));
    // Overlapping the square at the start: the first object-object projection separates them.
    s.objects.push(disc(2.6, 3.6, 1.0, 0.7));
    out.push(("gap-two-chains-objects", s));
    // A gap narrower than d (bots that no position satisfies every wall for stay where they
    // were) next to a corner of two walls.
    let mut s = Scene::empty("narrow-gap-corner");
    s.linkbots.push(jittered(chain(5, 0.0, -2.5, 90.0)));
    s.walls.push(Wall::Segment {
        a: [-40.0, 0.0],
        b: [-0.5, 0.0],
    });
    s.walls.push(Wall::Segment {
        a: [0.5, 0.0],
        b: [40.0, 0.0],
    });
    s.walls.push(Wall::Segment {
        a: [-5.0, 0.0],
        b: [-5.0, -20.0],
    });
    out.push(("narrow-gap-corner", s));
    // A chain driven into an acute (45 deg) wedge: the alternating wall projections do not
    // converge within their sweeps for bots near the apex, which then keep their position.
    let mut s = Scene::empty("acute-wedge");
    s.linkbots.push(jittered(chain(5, 0.0, -6.0, 90.0)));
    let half = 22.5_f64.to_radians().tan();
    s.walls.push(Wall::Segment {
        a: [0.0, 0.0],
        b: [-20.0 * half, -20.0],
    });
    s.walls.push(Wall::Segment {
        a: [0.0, 0.0],
        b: [20.0 * half, -20.0],
    });
    out.push(("acute-wedge", s));
    // An arena (full circle) and a partial arc, a chain with a square against the arc.
    let mut s = Scene::empty("arena-arc-square");
    s.linkbots.push(jittered(chain(7, 0.0, -3.0, 60.0)));
    s.walls.push(Wall::Arc {
        center: [0.0, 0.0],
        radius: 15.0,
        start: 0.0,
        sweep: 2.0 * std::f64::consts::PI,
    });
    s.walls.push(Wall::Arc {
        center: [0.0, 0.0],
        radius: 8.0,
        start: 0.3,
        sweep: 2.0,
    });
    s.objects.push(square(4.0, 2.0, 0.0));
    out.push(("arena-arc-square", s));
    // Free bots only, paper scheme (no chains: propulsion and noise kernels alone, velocity
    // headings), with sterics between them.
    let mut s = Scene::empty("paper-free-bots");
    s.integrator.scheme = Scheme::Paper;
    for k in 0..3 {
        s.linkbots
            .push(LinkbotSpec::free_bot(1.6 * k as f64, 0.0, 0.5 * k as f64));
    }
    out.push(("paper-free-bots", s));
    out
}

/// Runs `steps` steps of a scene for `lanes` replicas, recording every 50th step.
fn hash_scene(scene: &Scene, steps: u64, seed: u64, replicas: &[u64]) -> (u64, Vec<Kernel>) {
    let mut s = scene.clone();
    s.integrator.duration = steps as f64 * s.integrator.dt;
    let plan = Plan::compile(&s);
    assert_eq!(plan.steps, steps, "{}", s.name);
    let tracks = run_batch(&plan, seed, replicas, 50).unwrap();
    (hash_tracks(&tracks), plan.kernels.clone())
}

const EIGHT: [u64; 8] = [0, 1, 2, 3, 4, 5, 6, 7];

/// Every case: (name, hash, kernels its plan runs).
fn cases() -> Vec<(String, u64, Vec<Kernel>)> {
    let mut out = Vec::new();
    for (name, scene) in standard_scenes() {
        let steps = if name == "ten-linkbots" { 200 } else { 400 };
        let (h, k) = hash_scene(&scene, steps, 11, &EIGHT);
        out.push((name.to_string(), h, k));
    }
    for (name, scene) in variants() {
        let (h, k) = hash_scene(&scene, 1500, 23, &EIGHT);
        out.push((name.to_string(), h, k));
        // A padded batch of three replicas.
        let (h, k) = hash_scene(&scene, 600, 5, &[9, 2, 4]);
        out.push((format!("{name}/3"), h, k));
    }
    // Plan options the scene cannot set: summed noise increments and a noise frame.
    let scenes = standard_scenes();
    let n7_wall = &scenes.iter().find(|(n, _)| *n == "n7-wall").unwrap().1;
    let mut plan = Plan::compile(n7_wall);
    plan.noise_substeps = 3;
    let mut b = Batch::new(&plan, 3, &EIGHT).unwrap();
    b.advance(&plan, 300);
    out.push((
        "n7-wall/noise-substeps".into(),
        hash_batch(&b),
        plan.kernels.clone(),
    ));
    let mut plan = Plan::compile(n7_wall);
    let (s, c) = 0.7_f64.sin_cos();
    plan.noise_frame = Some(NoiseFrame {
        m: [c, -s, s, c],
        rot_sign: -1.0,
    });
    let mut b = Batch::new(&plan, 3, &EIGHT).unwrap();
    for _ in 0..150 {
        b.step(&plan);
    }
    b.advance(&plan, 150);
    out.push((
        "n7-wall/noise-frame".into(),
        hash_batch(&b),
        plan.kernels.clone(),
    ));
    // The opt-in engine options (`[integrator] increments`, `closing_walls`): not in the
    // engine probe's set (that would change the version of every result made with the
    // defaults), so these hashes are what pins them.
    let mut s = n7_wall.clone();
    s.integrator.increments = Increments::Uniform;
    let (h, k) = hash_scene(&s, 400, 11, &EIGHT);
    out.push(("n7-wall/uniform-increments".into(), h, k));
    let mut s = n7_wall.clone();
    s.integrator.scheme = Scheme::Substep;
    s.integrator.increments = Increments::Uniform;
    let (h, k) = hash_scene(&s, 400, 11, &EIGHT);
    out.push(("n7-wall/substep-uniform-increments".into(), h, k));
    for (name, scene) in variants() {
        if matches!(
            name,
            "gap-two-chains-objects" | "arena-arc-square" | "narrow-gap-corner"
        ) {
            let mut s = scene;
            s.integrator.closing_walls = ClosingWalls::Off;
            let (h, k) = hash_scene(&s, 1500, 23, &EIGHT);
            out.push((format!("{name}/closing-walls-off"), h, k));
        }
    }
    out
}

/// Hashes recorded from the engine before the module reorganisation.
const GOLDEN: &[(&str, u64)] = &[
    ("free-bot", 0xa8c067610540f394),
    ("n7-free", 0x1f7a831bb4fa3e7f),
    ("n7-wall", 0x8e1501ddd6120a53),
    ("n7-disc", 0xc71f437fbe58b80a),
    ("n3-wall", 0xabc3ced21b92f4fe),
    ("n31-wall", 0x60ab9a2c2326552b),
    ("two-linkbots", 0x257e9c3b978dba2d),
    ("ten-linkbots", 0x80944583a9125d68),
    ("paper-n7-wall", 0x50c55950ea2180cb),
    ("paper-n7-wall/3", 0xef8e3bdd68e6b155),
    ("substep-n7-disc-wall", 0x083e6a4afbb5f84c),
    ("substep-n7-disc-wall/3", 0x61b792106d7ad646),
    ("springs-two-chains", 0xb07e43476905bc1a),
    ("springs-two-chains/3", 0xfff2987b646ddd4c),
    ("gap-two-chains-objects", 0x3ab2e9dac846aadf),
    ("gap-two-chains-objects/3", 0x5e2482a9c513386b),
    ("narrow-gap-corner", 0x22b9caeb9549ea5a),
    ("narrow-gap-corner/3", 0x3850b0a0f351947e),
    ("acute-wedge", 0xe72c90e9275bc6c9),
    ("acute-wedge/3", 0xb1fb4ac23c0cefee),
    ("arena-arc-square", 0x5a73f0008b45b7c6),
    ("arena-arc-square/3", 0x21708ad878a3eedd),
    ("paper-free-bots", 0xba9ebcdd97485934),
    ("paper-free-bots/3", 0xcb38470165318b2e),
    ("n7-wall/noise-substeps", 0xa87587673ff37d68),
    ("n7-wall/noise-frame", 0xfe5683900370d289),
    // Recorded 2026-12-25 when the opt-in options were added (the defaults above unchanged).
    ("n7-wall/uniform-increments", 0x78fc06f61ec1ea89),
    ("n7-wall/substep-uniform-increments", 0x6241df0c14efca95),
    (
        "gap-two-chains-objects/closing-walls-off",
        0xeac07dd7dae0861c,
    ),
    ("narrow-gap-corner/closing-walls-off", 0xbfe72444dc475b16),
    ("arena-arc-square/closing-walls-off", 0xa5ffaac07ac39a2c),
];

#[test]
fn trajectories_match_the_recorded_bits() {
    let got = cases();
    // Every kernel runs in at least one case.
    let all = Kernel::ALL;
    for k in all {
        assert!(
            got.iter().any(|(_, _, ks)| ks.contains(&k)),
            "no golden case runs {}",
            k.name()
        );
    }
    let table: String = got
        .iter()
        .map(|(n, h, _)| format!("    (\"{n}\", 0x{h:016x}),\n"))
        .collect();
    let same = got.len() == GOLDEN.len()
        && got
            .iter()
            .zip(GOLDEN)
            .all(|((n, h, _), (gn, gh))| n == gn && h == gh);
    if !same {
        eprintln!("now:\nconst GOLDEN: &[(&str, u64)] = &[\n{table}];");
    }
    assert_eq!(got.len(), GOLDEN.len(), "cases and recorded hashes differ");
    for ((name, h, _), (gname, gh)) in got.iter().zip(GOLDEN) {
        assert_eq!(name, gname);
        assert_eq!(*h, *gh, "{name}: trajectory bits changed");
    }
}
