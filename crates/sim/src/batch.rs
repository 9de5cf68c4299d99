//! Structure-of-arrays state of a batch of replicas of one scene, and the step.
//!
//! Every per-bot quantity is one contiguous `Vec<f64>` indexed `bot * lanes + lane`: the kernels
//! loop over bots (and links, pairs, joints) outside and over lanes inside, so the inner loops
//! run the same arithmetic on adjacent memory and the compiler can put lanes into SIMD registers.
//! Lanes never interact: a lane's trajectory depends only on its own (seed, replica) stream.
//!
//! The step (see [`Batch::step`]) is, in order: forces from positions at the start of the step
//! (links, sterics, notches, objects), then the position and heading update (propulsion, noise,
//! alignment), then walls, then the crest clamp at the new positions.

use crate::geometry::{dist2, nearest_on_wall, signed_distance};
use crate::kernels;
use crate::plan::{Kernel, Plan};
use crate::rng::Stream;
use crate::scene::Shape;
use crate::topology::{neutral_positions, shape_positions, straight_positions};

/// Where and when a lane went non-finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failure {
    /// Step at which the first non-finite value appeared (1-based: after that many steps).
    pub step: u64,
    /// First offending bot (global index).
    pub bot: usize,
}

/// A batch of replicas stepping together.
#[derive(Debug, Clone)]
pub struct Batch {
    /// Number of replicas (SIMD lanes).
    pub lanes: usize,
    /// Replica id of each lane.
    pub replicas: Vec<u64>,
    /// Run seed shared by the lanes.
    pub seed: u64,
    /// Steps taken.
    pub step: u64,
    /// Bot x (cm), `bot * lanes + lane`.
    pub x: Vec<f64>,
    /// Bot y (cm).
    pub y: Vec<f64>,
    /// Bot heading (rad, not wrapped).
    pub phi: Vec<f64>,
    /// Object centroid x (cm), `object * lanes + lane`.
    pub ox: Vec<f64>,
    /// Object centroid y (cm).
    pub oy: Vec<f64>,
    /// Object orientation (rad).
    pub oa: Vec<f64>,
    /// First failure of each lane.
    pub failed: Vec<Option<Failure>>,
    pub(crate) streams: Vec<Stream>,
    pub(crate) fx: Vec<f64>,
    pub(crate) fy: Vec<f64>,
    pub(crate) nx: Vec<f64>,
    pub(crate) ny: Vec<f64>,
    pub(crate) nr: Vec<f64>,
    pub(crate) ofx: Vec<f64>,
    pub(crate) ofy: Vec<f64>,
    pub(crate) otq: Vec<f64>,
}

/// Initial conditions could not be drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct InitError {
    /// What overlapped.
    pub message: String,
}

impl std::fmt::Display for InitError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for InitError {}

/// Attempts at redrawing a jittered initial condition that overlaps before giving up.
const MAX_REDRAWS: usize = 1000;

/// One replica's initial configuration: bot positions and headings, object poses.
struct Initial {
    pos: Vec<[f64; 2]>,
    phi: Vec<f64>,
    obj: Vec<[f64; 3]>,
}

fn draw_initial(plan: &Plan, s: &mut Stream) -> Initial {
    let d = plan.d;
    let mut pos = Vec::with_capacity(plan.topo.bots);
    let mut phi = Vec::with_capacity(plan.topo.bots);
    for ch in &plan.scene.linkbots {
        let j = &ch.jitter;
        let mut c = ch.clone();
        // Fixed draw order: x, y, heading, then one shape draw per link.
        c.x += j.position * s.symmetric();
        c.y += j.position * s.symmetric();
        c.heading += j.heading * s.symmetric();
        let deltas: Vec<f64> = (0..c.n.saturating_sub(1))
            .map(|_| j.shape * s.symmetric())
            .collect();
        let p = match c.shape {
            Shape::Neutral if j.shape == 0.0 => neutral_positions(&c, d),
            Shape::Neutral => shape_positions(&c, d, |k| deltas[k]),
            Shape::Straight => straight_positions(&c),
        };
        pos.extend(p);
        phi.extend(std::iter::repeat_n(c.heading, c.n));
    }
    let obj = plan
        .objects
        .iter()
        .map(|o| {
            let j = &o.spec.jitter;
            [
                o.spec.x + j.position * s.symmetric(),
                o.spec.y + j.position * s.symmetric(),
                o.spec.angle + j.heading * s.symmetric(),
            ]
        })
        .collect();
    Initial { pos, phi, obj }
}

/// The first overlap in an initial configuration, as a message; `None` if it is clean.
///
/// Bots may touch but not overlap by more than 1e-9 cm; bots must not sit inside walls or objects.
fn overlap(plan: &Plan, init: &Initial) -> Option<String> {
    let d = plan.d;
    let tol = 1e-9;
    let n = init.pos.len();
    let chain_bot = |b: usize| {
        let c = plan.topo.chain_of[b];
        (c, b - plan.topo.chain_start[c])
    };
    for i in 0..n {
        for j in i + 1..n {
            let r = dist2(init.pos[i], init.pos[j]).sqrt();
            if r < d - tol {
                let (ci, bi) = chain_bot(i);
                let (cj, bj) = chain_bot(j);
                return Some(format!(
                    "bot {bi} of linkbot {ci} and bot {bj} of linkbot {cj} overlap: centres {r:.4} cm apart, less than d = {d} cm"
                ));
            }
        }
        for (wi, w) in plan.walls.iter().enumerate() {
            let q = nearest_on_wall(init.pos[i], w);
            let r = dist2(init.pos[i], q).sqrt();
            if r < plan.radius - tol {
                let (ci, bi) = chain_bot(i);
                return Some(format!(
                    "bot {bi} of linkbot {ci} overlaps wall {wi}: centre {r:.4} cm from it, less than d/2"
                ));
            }
        }
        for (oi, o) in plan.objects.iter().enumerate() {
            let [ox, oy, oa] = init.obj[oi];
            let (sn, cs) = oa.sin_cos();
            let rel = [init.pos[i][0] - ox, init.pos[i][1] - oy];
            let body = [cs * rel[0] + sn * rel[1], -sn * rel[0] + cs * rel[1]];
            let (sd, _) = signed_distance(body, &o.spec.shape);
            if sd < plan.radius - tol {
                let (ci, bi) = chain_bot(i);
                return Some(format!(
                    "bot {bi} of linkbot {ci} overlaps object {oi} ({}): {sd:.4} cm from its surface",
                    o.spec.kind
                ));
            }
        }
    }
    None
}

/// Checks the scene's initial configuration without jitter (what the scene file literally says).
pub fn check_initial_overlap(plan: &Plan) -> Result<(), InitError> {
    let mut unjittered = plan.clone();
    for ch in &mut unjittered.scene.linkbots {
        ch.jitter = Default::default();
    }
    for o in &mut unjittered.objects {
        o.spec.jitter = Default::default();
    }
    let mut s = Stream::new(0, 0);
    let init = draw_initial(&unjittered, &mut s);
    match overlap(&unjittered, &init) {
        Some(message) => Err(InitError { message }),
        None => Ok(()),
    }
}

impl Batch {
    /// Draws the initial state of each replica from its own stream.
    pub fn new(plan: &Plan, seed: u64, replicas: &[u64]) -> Result<Batch, InitError> {
        let lanes = replicas.len();
        let nb = plan.topo.bots;
        let no = plan.objects.len();
        let mut b = Batch {
            lanes,
            replicas: replicas.to_vec(),
            seed,
            step: 0,
            x: vec![0.0; nb * lanes],
            y: vec![0.0; nb * lanes],
            phi: vec![0.0; nb * lanes],
            ox: vec![0.0; no * lanes],
            oy: vec![0.0; no * lanes],
            oa: vec![0.0; no * lanes],
            failed: vec![None; lanes],
            streams: replicas.iter().map(|&r| Stream::new(seed, r)).collect(),
            fx: vec![0.0; nb * lanes],
            fy: vec![0.0; nb * lanes],
            nx: vec![0.0; nb * lanes],
            ny: vec![0.0; nb * lanes],
            nr: vec![0.0; nb * lanes],
            ofx: vec![0.0; no * lanes],
            ofy: vec![0.0; no * lanes],
            otq: vec![0.0; no * lanes],
        };
        for l in 0..lanes {
            let mut tries = 0;
            let init = loop {
                let init = draw_initial(plan, &mut b.streams[l]);
                match overlap(plan, &init) {
                    None => break init,
                    Some(msg) if tries + 1 >= MAX_REDRAWS => {
                        return Err(InitError {
                            message: format!(
                                "no non-overlapping initial condition in {MAX_REDRAWS} draws of the jitter (replica {}): {msg}",
                                replicas[l]
                            ),
                        });
                    }
                    Some(_) => tries += 1,
                }
            };
            for (i, (p, h)) in init.pos.iter().zip(&init.phi).enumerate() {
                b.x[i * lanes + l] = p[0];
                b.y[i * lanes + l] = p[1];
                b.phi[i * lanes + l] = *h;
            }
            for (k, o) in init.obj.iter().enumerate() {
                b.ox[k * lanes + l] = o[0];
                b.oy[k * lanes + l] = o[1];
                b.oa[k * lanes + l] = o[2];
            }
        }
        // Headings start inside their windows, like every later step.
        if plan.runs(Kernel::Crest) {
            kernels::crest(plan, &mut b);
        }
        Ok(b)
    }

    /// Advances every lane by one step.
    pub fn step(&mut self, plan: &Plan) {
        self.fx.fill(0.0);
        self.fy.fill(0.0);
        for &k in &plan.kernels {
            match k {
                Kernel::Links => kernels::links(plan, self),
                Kernel::Sterics => kernels::sterics(plan, self, &plan.pairs),
                Kernel::InterChainSterics => kernels::sterics(plan, self, &plan.inter_pairs),
                Kernel::Notch => kernels::notch(plan, self),
                Kernel::Objects => kernels::object_forces(plan, self),
                // Propulsion and the noises are applied by the update below.
                Kernel::Propulsion | Kernel::TranslationalNoise | Kernel::RotationalNoise => {}
                Kernel::Walls | Kernel::Crest => {}
            }
        }
        kernels::draw_noise(plan, self);
        kernels::update(plan, self);
        if plan.runs(Kernel::Objects) {
            kernels::move_objects(plan, self);
        }
        if plan.runs(Kernel::Walls) {
            kernels::walls(plan, self);
        }
        if plan.runs(Kernel::Crest) {
            kernels::crest(plan, self);
        }
        self.step += 1;
        kernels::check_finite(self);
    }

    /// Position of bot `bot` in lane `lane`.
    pub fn pos(&self, bot: usize, lane: usize) -> [f64; 2] {
        let i = bot * self.lanes + lane;
        [self.x[i], self.y[i]]
    }

    /// Heading of bot `bot` in lane `lane`.
    pub fn heading(&self, bot: usize, lane: usize) -> f64 {
        self.phi[bot * self.lanes + lane]
    }
}
