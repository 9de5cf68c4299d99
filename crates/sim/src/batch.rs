//! Structure-of-arrays state of a batch of up to [`LANES`] replicas of one scene, and the step.
//!
//! Every per-bot quantity is a `Vec<[f64; LANES]>` indexed by bot: the kernels loop over bots
//! (links, pairs, joints) outside and over the eight lanes inside, so the inner loops run the same
//! arithmetic on adjacent memory and compile to SIMD code. Lanes never interact: a lane's
//! trajectory depends only on its own (seed, replica) stream. A batch of fewer than eight
//! replicas fills the spare lanes with copies of its first replica, whose results are discarded.
//!
//! The step (see [`Batch::step`]) is, in order: forces from positions at the start of the step
//! (links, sterics, notches, objects), then the position and heading update (propulsion, noise,
//! alignment), objects move, walls, then the crest clamp at the new positions.

use crate::contacts;
use crate::dispatch;
use crate::geometry::{dist2, distance_to_object, nearest_on_wall};
use crate::kernels;
use crate::plan::{Kernel, Plan};
use crate::rng::{LANES, LaneRng};
use crate::scene::Shape;
use crate::topology::{neutral_positions, shape_positions, straight_positions};

/// One value per lane.
pub type Lane = [f64; LANES];

/// Why a lane was stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FailureKind {
    /// A position or heading became NaN or infinite.
    NonFinite,
    /// A link stretched or shrank by more than its rest length: the chain has come apart, which
    /// only an unstable step produces.
    LinkBroken,
}

impl FailureKind {
    /// Name used in outputs and messages.
    pub fn name(self) -> &'static str {
        match self {
            FailureKind::NonFinite => "non-finite",
            FailureKind::LinkBroken => "link-broken",
        }
    }
}

/// Where and when a lane went unstable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failure {
    /// Steps taken when the problem was detected.
    pub step: u64,
    /// First offending bot (global index; the inner bot of a broken link).
    pub bot: usize,
    /// What went wrong.
    pub kind: FailureKind,
}

/// Initial conditions could not be drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct InitError {
    /// What overlapped.
    pub message: String,
    /// The chain (linkbot index in the plan's chain order) of the first overlapping bot or link,
    /// so a caller can point at the scene table it came from without parsing `message`.
    pub chain: usize,
}

impl std::fmt::Display for InitError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for InitError {}

/// A batch of replicas stepping together.
#[derive(Debug, Clone)]
pub struct Batch {
    pub(crate) replicas: Vec<u64>,
    pub(crate) seed: u64,
    pub(crate) step: u64,
    pub(crate) x: Vec<Lane>,
    pub(crate) y: Vec<Lane>,
    pub(crate) phi: Vec<Lane>,
    pub(crate) ox: Vec<Lane>,
    pub(crate) oy: Vec<Lane>,
    pub(crate) oa: Vec<Lane>,
    pub(crate) failed: Vec<Option<Failure>>,
    pub(crate) rng: LaneRng,
    pub(crate) fx: Vec<Lane>,
    pub(crate) fy: Vec<Lane>,
    /// This step's normals in stream order, plus at most one left over from the last Box-Muller
    /// pair (`kernels::take_normals`): `normals[next..filled]` are drawn and not yet used.
    pub(crate) normals: Vec<Lane>,
    pub(crate) next: usize,
    pub(crate) filled: usize,
    /// Where this step's noise starts in `normals` (per bot: x, y, heading, as the plan uses).
    pub(crate) noise_at: usize,
    /// Bar angle of every link at the current positions (kept by the crest kernel for the next
    /// step's notch kernel).
    pub(crate) psi: Vec<Lane>,
    pub(crate) ofx: Vec<Lane>,
    pub(crate) ofy: Vec<Lane>,
    pub(crate) otq: Vec<Lane>,
    /// Candidate steric pairs within d + skin in some lane at the last rebuild.
    pub(crate) near: Vec<[usize; 2]>,
    /// Positions at the last neighbour-list rebuild.
    pub(crate) ref_x: Vec<Lane>,
    pub(crate) ref_y: Vec<Lane>,
    /// Instruction set chosen once, at creation.
    isa: dispatch::Isa,
    /// Per lane, the first link found broken this step (set by the links kernel).
    pub(crate) broken: [Option<usize>; LANES],
    /// Whether any entry of `broken` is set.
    pub(crate) any_broken: bool,
    /// Noise accumulator for coarse runs that reuse fine increments.
    pub(crate) noise_sum: Vec<Lane>,
    /// Positions before the last update (a bot that no position satisfies every wall for stays
    /// there); kept only for scenes with several walls.
    pub(crate) prev_x: Vec<Lane>,
    pub(crate) prev_y: Vec<Lane>,
    /// Velocity of the last (sub)step's contact and rigid-link projections (cm/s), which the
    /// heading alignment of the next one adds to the forces; empty unless the plan has them.
    pub(crate) cx: Vec<Lane>,
    pub(crate) cy: Vec<Lane>,
    /// Positions before the projections (to measure their displacement).
    pub(crate) pre_x: Vec<Lane>,
    pub(crate) pre_y: Vec<Lane>,
    /// Scratch of the rigid-link solve (bars, eliminated coefficients).
    pub(crate) solve: Vec<Lane>,
    /// Wall contacts of the wall projection before a rigid-link solve
    /// (`kernels::WallContacts`); empty unless the plan has rigid links and walls.
    pub(crate) wall_nx: Vec<Lane>,
    pub(crate) wall_ny: Vec<Lane>,
    pub(crate) wall_hits: Vec<Lane>,
    /// Bot positions and object poses before a settle round (`Batch::settle`).
    pub(crate) save: Vec<Lane>,
}

/// Settle rounds run on a replica while one of its links is off its length by more than this
/// fraction after the projections.
pub const JAM_TOL: f64 = 0.01;

/// Most settle rounds per (sub)step.
pub const MAX_SETTLE: usize = 8;

/// Attempts at redrawing a jittered initial condition that overlaps before giving up.
const MAX_REDRAWS: usize = 1000;

/// One replica's initial configuration: bot positions and headings, object poses.
struct Initial {
    pos: Vec<[f64; 2]>,
    phi: Vec<f64>,
    obj: Vec<[f64; 3]>,
}

fn draw_initial(plan: &Plan, mut uniform: impl FnMut() -> f64) -> Initial {
    let d = plan.d;
    let mut pos = Vec::with_capacity(plan.topo.bots);
    let mut phi = Vec::with_capacity(plan.topo.bots);
    for ch in &plan.scene.linkbots {
        let j = &ch.jitter;
        let mut c = ch.clone();
        // Fixed draw order: x, y, heading, then one shape draw per link.
        c.x += j.position * uniform();
        c.y += j.position * uniform();
        c.heading += j.heading * uniform();
        let deltas: Vec<f64> = (0..c.n.saturating_sub(1))
            .map(|_| j.shape * uniform())
            .collect();
        let p = match &c.shape {
            Shape::Neutral if j.shape == 0.0 => neutral_positions(&c, d),
            Shape::Neutral => shape_positions(&c, d, |k| deltas[k]),
            Shape::Straight => straight_positions(&c),
            Shape::Explicit(given) => {
                // Rigid motion of the given shape: rotate about the (unjittered) centre bot by
                // the heading jitter, then translate by the position jitter.
                let centre = given[(given.len() - 1) / 2];
                let (s, co) = (c.heading - ch.heading).sin_cos();
                given
                    .iter()
                    .map(|q| {
                        let (rx, ry) = (q[0] - centre[0], q[1] - centre[1]);
                        [
                            centre[0] + co * rx - s * ry + (c.x - ch.x),
                            centre[1] + s * rx + co * ry + (c.y - ch.y),
                        ]
                    })
                    .collect()
            }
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
                o.spec.x + j.position * uniform(),
                o.spec.y + j.position * uniform(),
                o.spec.angle + j.heading * uniform(),
            ]
        })
        .collect();
    Initial { pos, phi, obj }
}

/// The first overlap in an initial configuration, as the chain of the first bot or link named
/// and a message; `None` if it is clean.
///
/// Bots may touch but not overlap by more than 1e-9 cm; bots must not sit inside walls or objects.
fn overlap(plan: &Plan, init: &Initial) -> Option<(usize, String)> {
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
                return Some((
                    ci,
                    format!(
                        "bot {bi} of linkbot {ci} and bot {bj} of linkbot {cj} overlap: centres {r:.4} cm apart, less than d = {d} cm"
                    ),
                ));
            }
        }
        for (wi, w) in plan.walls.iter().enumerate() {
            let q = nearest_on_wall(init.pos[i], w);
            let r = dist2(init.pos[i], q).sqrt();
            if r < plan.radius - tol {
                let (ci, bi) = chain_bot(i);
                return Some((
                    ci,
                    format!(
                        "bot {bi} of linkbot {ci} overlaps wall {wi}: centre {r:.4} cm from it, less than d/2"
                    ),
                ));
            }
        }
        for (oi, o) in plan.objects.iter().enumerate() {
            let sd = distance_to_object(init.pos[i], init.obj[oi], &o.spec.shape);
            if sd < plan.radius - tol {
                let (ci, bi) = chain_bot(i);
                return Some((
                    ci,
                    format!(
                        "bot {bi} of linkbot {ci} overlaps object {oi} ({}): {sd:.4} cm from its surface",
                        o.spec.kind
                    ),
                ));
            }
        }
    }
    // Bars: no link may start across a wall or with a wall end point on it.
    for link in &plan.topo.links {
        let (p, q) = (init.pos[link.inner], init.pos[link.outer]);
        let (ci, bi) = chain_bot(link.inner);
        for (wi, w) in plan.walls.iter().enumerate() {
            if let crate::scene::Wall::Segment { a, b } = *w
                && segments_cross(p, q, a, b)
            {
                return Some((
                    ci,
                    format!("the link at bot {bi} of linkbot {ci} crosses wall {wi}"),
                ));
            }
        }
        for e in &plan.wall_points {
            let n = crate::geometry::nearest_on_segment(*e, p, q);
            if dist2(*e, n) < plan.bar_radius * plan.bar_radius {
                return Some((
                    ci,
                    format!(
                        "the link at bot {bi} of linkbot {ci} lies on a wall end point ({:.3}, {:.3})",
                        e[0], e[1]
                    ),
                ));
            }
        }
    }
    None
}

/// Whether segments p-q and a-b cross (strictly).
fn segments_cross(p: [f64; 2], q: [f64; 2], a: [f64; 2], b: [f64; 2]) -> bool {
    let o = |u: [f64; 2], v: [f64; 2], w: [f64; 2]| {
        (v[0] - u[0]) * (w[1] - u[1]) - (v[1] - u[1]) * (w[0] - u[0])
    };
    o(p, q, a) * o(p, q, b) < 0.0 && o(a, b, p) * o(a, b, q) < 0.0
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
    let init = draw_initial(&unjittered, || 0.0);
    match overlap(&unjittered, &init) {
        Some((chain, message)) => Err(InitError { message, chain }),
        None => Ok(()),
    }
}

impl Batch {
    /// Draws the initial state of each replica (at most [`LANES`]) from its own stream.
    pub fn new(plan: &Plan, seed: u64, replicas: &[u64]) -> Result<Batch, InitError> {
        assert!(
            !replicas.is_empty() && replicas.len() <= LANES,
            "a batch holds 1 to {LANES} replicas"
        );
        let nb = plan.topo.bots;
        let no = plan.objects.len();
        let mut keys = [replicas[0]; LANES];
        keys[..replicas.len()].copy_from_slice(replicas);
        let z = || vec![[0.0; LANES]; nb];
        let rigid_walls = plan.runs(Kernel::RigidLinks) && plan.runs(Kernel::Walls);
        let zo = || vec![[0.0; LANES]; no];
        let mut b = Batch {
            replicas: replicas.to_vec(),
            seed,
            step: 0,
            x: z(),
            y: z(),
            phi: z(),
            ox: zo(),
            oy: zo(),
            oa: zo(),
            failed: vec![None; replicas.len()],
            rng: LaneRng::new(seed, &keys),
            fx: z(),
            fy: z(),
            normals: Vec::new(),
            next: 0,
            filled: 0,
            noise_at: 0,
            psi: vec![[0.0; LANES]; plan.topo.links.len()],
            ofx: zo(),
            ofy: zo(),
            otq: zo(),
            near: Vec::new(),
            ref_x: z(),
            ref_y: z(),
            isa: dispatch::Isa::best(),
            broken: [None; LANES],
            any_broken: false,
            noise_sum: Vec::new(),
            prev_x: Vec::new(),
            prev_y: Vec::new(),
            cx: if plan.projections_turn() {
                z()
            } else {
                Vec::new()
            },
            cy: if plan.projections_turn() {
                z()
            } else {
                Vec::new()
            },
            pre_x: Vec::new(),
            pre_y: Vec::new(),
            solve: Vec::new(),
            wall_nx: if rigid_walls { z() } else { Vec::new() },
            wall_ny: if rigid_walls { z() } else { Vec::new() },
            wall_hits: if rigid_walls { z() } else { Vec::new() },
            save: Vec::new(),
        };
        for l in 0..replicas.len() {
            let mut tries = 0;
            let init = loop {
                let init = draw_initial(plan, || b.rng.symmetric_lane(l));
                match overlap(plan, &init) {
                    None => break init,
                    Some((chain, msg)) if tries + 1 >= MAX_REDRAWS => {
                        return Err(InitError {
                            message: format!(
                                "no non-overlapping initial condition in {MAX_REDRAWS} draws of the jitter (replica {}): {msg}",
                                replicas[l]
                            ),
                            chain,
                        });
                    }
                    Some(_) => tries += 1,
                }
            };
            for (i, (p, h)) in init.pos.iter().zip(&init.phi).enumerate() {
                b.x[i][l] = p[0];
                b.y[i][l] = p[1];
                b.phi[i][l] = *h;
            }
            for (k, o) in init.obj.iter().enumerate() {
                b.ox[k][l] = o[0];
                b.oy[k][l] = o[1];
                b.oa[k][l] = o[2];
            }
        }
        // Spare lanes repeat lane 0 exactly (state and stream).
        for l in replicas.len()..LANES {
            b.rng.copy_lane(0, l);
            for v in [
                &mut b.x, &mut b.y, &mut b.phi, &mut b.ox, &mut b.oy, &mut b.oa,
            ] {
                for e in v.iter_mut() {
                    e[l] = e[0];
                }
            }
        }
        kernels::rebuild_neighbours(plan, &mut b);
        // Headings start inside their windows, like every later step.
        if plan.runs(Kernel::Crest) {
            kernels::bar_angles(plan, &mut b);
            kernels::crest(plan, &mut b);
        }
        Ok(b)
    }

    /// Advances every lane by one step, with the widest SIMD instruction set this CPU has.
    pub fn step(&mut self, plan: &Plan) {
        dispatch::steps(plan, self, self.isa, 1);
    }

    /// Advances every lane by `n` steps in one call (cheaper per step than `n` calls of
    /// [`Batch::step`]; the result is the same).
    pub fn advance(&mut self, plan: &Plan, n: u64) {
        dispatch::steps(plan, self, self.isa, n);
    }

    /// Advances in one call to the next step that is a multiple of `every` (a recorded frame),
    /// or to the plan's last step if that comes first; returns the steps taken. A lane that fails
    /// on the way keeps the step it failed at ([`Batch::failures`]).
    pub fn advance_to_frame(&mut self, plan: &Plan, every: u64) -> u64 {
        let every = every.max(1);
        let left = plan.steps.saturating_sub(self.step);
        let n = (every - self.step % every).min(left);
        self.advance(plan, n);
        n
    }

    /// Advances every lane by `n` steps with a chosen instruction set (for tests that prove the
    /// result does not depend on it, and for benchmarks). Falls back to the baseline if the CPU
    /// lacks it.
    pub fn advance_with(&mut self, plan: &Plan, n: u64, isa: dispatch::Isa) {
        dispatch::steps(plan, self, isa, n);
    }

    /// The step itself; `#[inline(always)]` so each dispatch target compiles its own copy.
    ///
    /// With `plan.substeps = m > 1` the stiff stages (forces, update, objects, walls) run m times
    /// at dt/m, each taking 1/m of the step's noise, and the crest limits run once at the end.
    #[inline(always)]
    pub(crate) fn step_body(&mut self, plan: &Plan) {
        kernels::draw_noise(plan, self);
        let m = plan.substeps;
        let frac = 1.0 / m as f64;
        for sub in 0..m {
            if sub > 0 && plan.runs(Kernel::Notch) {
                kernels::bar_angles(plan, self); // notches need the bar angles of this substep
            }
            if plan.has_forces() {
                for f in self.fx.iter_mut().chain(self.fy.iter_mut()) {
                    *f = [0.0; LANES];
                }
            }
            for &k in &plan.kernels {
                match k {
                    Kernel::Links => kernels::links(plan, self),
                    Kernel::Notch => kernels::notch(plan, self),
                    Kernel::Objects => kernels::object_forces(plan, self),
                    // Sterics run once below for both pair kinds; the rest are stages that
                    // follow the forces.
                    Kernel::Sterics
                    | Kernel::InterChainSterics
                    | Kernel::Propulsion
                    | Kernel::TranslationalNoise
                    | Kernel::RotationalNoise
                    | Kernel::RigidLinks
                    | Kernel::LinkCrossing
                    | Kernel::InterChainLinks
                    | Kernel::LinkObjects
                    | Kernel::ObjectObjects
                    | Kernel::LinkWalls
                    | Kernel::Walls
                    | Kernel::Crest => {}
                }
            }
            if plan.runs(Kernel::Sterics) || plan.runs(Kernel::InterChainSterics) {
                kernels::sterics(plan, self);
            }
            if plan.walls.len() > 1 {
                self.prev_x.clone_from(&self.x);
                self.prev_y.clone_from(&self.y);
            }
            kernels::update(plan, self, frac);
            if plan.runs(Kernel::Objects) {
                kernels::move_objects(plan, self, frac);
            }
            self.project(plan, frac);
        }
        if plan.runs(Kernel::Crest) {
            kernels::bar_angles(plan, self);
            kernels::crest(plan, self);
        }
        self.step += 1;
        kernels::check_finite(self);
        kernels::maybe_rebuild_neighbours(plan, self);
    }

    /// The solid-body projections after the update, then settle rounds for jammed replicas.
    #[inline(always)]
    fn project(&mut self, plan: &Plan, frac: f64) {
        let turn = !self.cx.is_empty();
        if turn {
            for c in self.cx.iter_mut().chain(self.cy.iter_mut()) {
                *c = [0.0; LANES];
            }
        }
        self.projections(plan, turn, 1.0 / (plan.dt * frac));
        if plan.settles() {
            self.settle(plan);
        }
    }

    /// The solid-body projections in the plan's order: rigid links, bots against other bars,
    /// bars against objects (their displacement, as a velocity, turns the next headings like a
    /// force, when `turn`), objects against objects, bars against wall end points, and last bots
    /// and objects against walls, so no bot ends a step inside a wall.
    #[inline(always)]
    fn projections(&mut self, plan: &Plan, turn: bool, inv: f64) {
        if plan.runs(Kernel::RigidLinks) {
            // Each round: walls, then a rigid-link solve in which bots on a wall slide along it,
            // so the wall projection at the end changes link lengths by second-order amounts only
            // (with the projection after the solve alone, a bot driven into a wall left its links
            // a few per cent off).
            for _ in 0..plan.link_iterations {
                if plan.runs(Kernel::Walls) {
                    kernels::walls(plan, self, true);
                }
                // Only the solve's displacement turns headings, not the wall's.
                self.mark(turn);
                contacts::rigid_links(plan, self);
                self.add_turn(turn, inv);
            }
        }
        self.mark(turn);
        if plan.runs(Kernel::LinkCrossing) || plan.runs(Kernel::InterChainLinks) {
            contacts::link_contacts(plan, self);
        }
        if plan.runs(Kernel::LinkObjects) {
            contacts::link_objects(plan, self);
        }
        self.add_turn(turn, inv);
        if plan.runs(Kernel::ObjectObjects) {
            contacts::object_objects(plan, self);
        }
        if plan.runs(Kernel::LinkWalls) {
            contacts::link_walls(plan, self);
        }
        if plan.runs(Kernel::Walls) {
            kernels::walls(plan, self, false);
            if plan.runs(Kernel::Objects) {
                contacts::object_walls(plan, self);
            }
        }
    }

    /// Settle rounds: where the contacts after the solve left a replica's link more than
    /// [`JAM_TOL`] off its length (a chain jammed against wall end points, another chain or an
    /// object, where the last projections push bots across their links), the whole sequence of
    /// projections runs again, at most [`MAX_SETTLE`] times, on those replicas only: the others
    /// are restored bit for bit, so a replica's run does not depend on the replicas beside it
    /// in the batch. Settle rounds do not turn headings (they correct a jam, they are not part
    /// of the step's motion).
    #[inline(always)]
    fn settle(&mut self, plan: &Plan) {
        for _ in 0..MAX_SETTLE {
            let jammed = contacts::jammed(plan, self, JAM_TOL);
            if !jammed.iter().any(|&j| j) {
                return;
            }
            self.save.clear();
            for v in [&self.x, &self.y, &self.ox, &self.oy, &self.oa] {
                self.save.extend_from_slice(v);
            }
            self.projections(plan, false, 0.0);
            let mut k = 0;
            for v in [
                &mut self.x,
                &mut self.y,
                &mut self.ox,
                &mut self.oy,
                &mut self.oa,
            ] {
                for lane in v.iter_mut() {
                    let old = self.save[k];
                    for l in 0..LANES {
                        lane[l] = if jammed[l] { lane[l] } else { old[l] };
                    }
                    k += 1;
                }
            }
        }
    }

    /// Remembers the positions before a projection whose displacement turns headings.
    #[inline(always)]
    fn mark(&mut self, turn: bool) {
        if turn {
            self.pre_x.clone_from(&self.x);
            self.pre_y.clone_from(&self.y);
        }
    }

    /// Adds the displacement since [`Batch::mark`], as a velocity, to the heading-turning `C_i`.
    #[inline(always)]
    fn add_turn(&mut self, turn: bool, inv: f64) {
        if !turn {
            return;
        }
        for i in 0..self.x.len() {
            let (x, y, px, py) = (self.x[i], self.y[i], self.pre_x[i], self.pre_y[i]);
            let (mut cx, mut cy) = (self.cx[i], self.cy[i]);
            for l in 0..LANES {
                cx[l] += (x[l] - px[l]) * inv;
                cy[l] += (y[l] - py[l]) * inv;
            }
            (self.cx[i], self.cy[i]) = (cx, cy);
        }
    }

    /// Number of real replicas.
    pub fn lanes(&self) -> usize {
        self.replicas.len()
    }

    /// Replica id of each lane.
    pub fn replicas(&self) -> &[u64] {
        &self.replicas
    }

    /// Run seed shared by the lanes.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Steps taken.
    pub fn steps_taken(&self) -> u64 {
        self.step
    }

    /// First failure of each lane.
    pub fn failures(&self) -> &[Option<Failure>] {
        &self.failed
    }

    /// Position of bot `bot` in lane `lane`.
    pub fn pos(&self, bot: usize, lane: usize) -> [f64; 2] {
        [self.x[bot][lane], self.y[bot][lane]]
    }

    /// Heading of bot `bot` in lane `lane` (rad, unwrapped).
    pub fn heading(&self, bot: usize, lane: usize) -> f64 {
        self.phi[bot][lane]
    }

    /// Pose (x, y, angle) of object `object` in lane `lane`.
    pub fn object(&self, object: usize, lane: usize) -> [f64; 3] {
        [
            self.ox[object][lane],
            self.oy[object][lane],
            self.oa[object][lane],
        ]
    }

    /// Number of bots.
    pub fn bots(&self) -> usize {
        self.x.len()
    }

    /// Number of objects.
    pub fn objects(&self) -> usize {
        self.ox.len()
    }
}
