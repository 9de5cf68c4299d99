//! The step: the engine's buffers in layers and the sequence that runs a plan's kernels on them.
//!
//! [`Engine`] holds the state ([`State`]: positions, headings, object poses, failures), what the
//! force kernels write ([`Forces`]), the noise, the neighbour list and scratch buffers. The step
//! (see [`Engine::step_body`]) is, in order: this step's noise; then per (sub)step the plan's
//! force passes (reading the state, writing forces), the position and heading update
//! (propulsion, forces, noise, alignment), the objects' motion, and the plan's projections
//! (rigid links, contacts, walls: the kernels that move the state); then the crest clamp at the
//! new positions. The order of the force passes and projections is the plan's
//! ([`Plan::kernels`]); each `match` arm is one kernel, inlined into every instruction-set copy
//! of the step loop (`dispatch.rs`).

use crate::contacts;
use crate::crest;
use crate::forces::{self, Forces};
use crate::motion::{self, ContactVelocity};
use crate::neighbours::Neighbours;
use crate::noise::Noise;
use crate::objects;
use crate::plan::{ForceKernel, Kernel, Plan, Projection};
use crate::rigid;
use crate::rng::{LANES, LaneRng};
use crate::state::{Breaks, Lane, State, check_finite};
use crate::walls::{self, Previous, WallHits};

/// Settle rounds run on a replica while one of its links is off its length by more than this
/// fraction after the projections.
pub(crate) const JAM_TOL: f64 = 0.01;

/// Most settle rounds per (sub)step.
pub(crate) const MAX_SETTLE: usize = 8;

/// Every buffer the step reads or writes, one layer per field.
#[derive(Debug, Clone)]
pub(crate) struct Engine {
    /// What the step advances.
    pub state: State,
    /// What the force kernels write and the update reads.
    pub forces: Forces,
    /// The lanes' streams and this step's normals.
    pub noise: Noise,
    /// Candidate steric pairs.
    pub neighbours: Neighbours,
    /// Links found broken this step.
    pub breaks: Breaks,
    /// Velocity of the last projections that turn headings (carried to the next update).
    pub contact: ContactVelocity,
    /// Bar angle of every link at the current positions (left by the crest clamp for the next
    /// step's notch kernel).
    pub psi: Vec<Lane>,
    /// Positions before the update (scenes with several walls only).
    pub prev: Previous,
    /// Positions before the projections that turn headings (to measure their displacement).
    pub marked: Previous,
    /// Scratch of the rigid-link solve (bars, eliminated coefficients).
    pub solve: Vec<Lane>,
    /// Wall contacts of the wall projection before a rigid-link solve.
    pub wall_hits: WallHits,
    /// Bot positions and object poses before a settle round ([`Engine::settle`]).
    pub save: Vec<Lane>,
}

impl Engine {
    /// Zero state for `lanes` real lanes of `plan`, with the lanes' streams.
    pub fn new(plan: &Plan, lanes: usize, rng: LaneRng) -> Engine {
        let nb = plan.topo.bots;
        let no = plan.objects.len();
        let z = || vec![[0.0; LANES]; nb];
        let rigid_walls = plan.runs(Kernel::RigidLinks) && plan.runs(Kernel::Walls);
        let contact = if plan.projections_turn() {
            ContactVelocity { cx: z(), cy: z() }
        } else {
            ContactVelocity::default()
        };
        let wall_hits = if rigid_walls {
            WallHits {
                nx: z(),
                ny: z(),
                count: z(),
            }
        } else {
            WallHits::default()
        };
        Engine {
            state: State::new(nb, no, lanes),
            forces: Forces::new(nb, no),
            noise: Noise::new(rng),
            neighbours: Neighbours::default(),
            breaks: Breaks::default(),
            contact,
            psi: vec![[0.0; LANES]; plan.topo.links.len()],
            prev: Previous::default(),
            marked: Previous::default(),
            solve: Vec::new(),
            wall_hits,
            save: Vec::new(),
        }
    }

    /// Gets a freshly drawn initial state ready for its first step: the neighbour list, and
    /// headings inside their windows like after every later step.
    pub fn start(&mut self, plan: &Plan) {
        self.neighbours.rebuild(plan, &self.state);
        if plan.runs(Kernel::Crest) {
            crest::bar_angles(plan, &self.state, &mut self.psi);
            crest::crest(plan, &mut self.state, &self.psi);
        }
    }

    /// The step itself; `#[inline(always)]` so each dispatch target compiles its own copy.
    ///
    /// With `plan.substeps = m > 1` the stiff stages (forces, update, objects, projections) run
    /// m times at dt/m, each taking 1/m of the step's noise, and the crest clamp runs once at
    /// the end.
    #[inline(always)]
    pub(crate) fn step_body(&mut self, plan: &Plan) {
        self.noise.draw(plan);
        let m = plan.substeps;
        let frac = 1.0 / m as f64;
        for sub in 0..m {
            if plan.has_forces() {
                self.forces.clear();
            }
            let s = &self.state;
            for &k in &plan.force_passes {
                match k {
                    ForceKernel::Links => {
                        forces::links(plan, s, &mut self.forces, &mut self.breaks)
                    }
                    ForceKernel::Notch => {
                        if sub > 0 {
                            // The bar angles of this substep (the first uses the crest clamp's).
                            crest::bar_angles(plan, s, &mut self.psi);
                        }
                        forces::notch(plan, s, &self.psi, &mut self.forces);
                    }
                    ForceKernel::Objects => forces::object_forces(plan, s, &mut self.forces),
                    ForceKernel::Sterics => {
                        forces::sterics(plan, s, &self.neighbours.near, &mut self.forces)
                    }
                }
            }
            if plan.walls.len() > 1 {
                self.prev.x.clone_from(&self.state.x);
                self.prev.y.clone_from(&self.state.y);
            }
            motion::update(
                plan,
                &mut self.state,
                &self.forces,
                &self.contact,
                &self.noise,
                frac,
            );
            if plan.runs(Kernel::Objects) {
                motion::move_objects(plan, &mut self.state, &self.forces, frac);
            }
            self.project(plan, frac);
        }
        if plan.runs(Kernel::Crest) {
            crest::bar_angles(plan, &self.state, &mut self.psi);
            crest::crest(plan, &mut self.state, &self.psi);
        }
        self.state.step += 1;
        check_finite(&mut self.state, &mut self.breaks);
        self.neighbours.maybe_rebuild(plan, &self.state);
    }

    /// The projections after the update, then settle rounds for jammed replicas.
    #[inline(always)]
    fn project(&mut self, plan: &Plan, frac: f64) {
        let turn = !self.contact.cx.is_empty();
        if turn {
            for c in self.contact.cx.iter_mut().chain(self.contact.cy.iter_mut()) {
                *c = [0.0; LANES];
            }
        }
        self.projections(plan, turn, 1.0 / (plan.dt * frac));
        if plan.settles() {
            self.settle(plan);
        }
    }

    /// The plan's projections in order. The displacement of the contacts that stand for forces
    /// ([`Projection::turns`]) and of each rigid-link solve turns the next headings like a
    /// force, when `turn`, as a velocity (`inv` = 1 / time step). Walls come last, so no bot
    /// ends a step inside a wall, unless the plan opts out of that closing projection
    /// ([`Plan::closing_walls`]).
    #[inline(always)]
    fn projections(&mut self, plan: &Plan, turn: bool, inv: f64) {
        let mut marked = false;
        for &p in &plan.projections {
            if p.turns() != marked {
                if marked {
                    self.add_turn(turn, inv);
                } else {
                    self.mark(turn);
                }
                marked = !marked;
            }
            match p {
                Projection::RigidLinks => {
                    // Each round: walls, then a rigid-link solve in which bots on a wall slide
                    // along it, so the wall projection at the end changes link lengths by
                    // second-order amounts only (with the projection after the solve alone, a
                    // bot driven into a wall left its links a few per cent off).
                    for _ in 0..plan.link_iterations {
                        if plan.runs(Kernel::Walls) {
                            walls::walls(
                                plan,
                                &mut self.state,
                                &self.prev,
                                &mut self.wall_hits,
                                true,
                            );
                        }
                        // Only the solve's displacement turns headings, not the wall's.
                        self.mark(turn);
                        rigid::rigid_links(
                            plan,
                            &mut self.state,
                            &self.wall_hits,
                            &mut self.solve,
                            &mut self.breaks,
                        );
                        self.add_turn(turn, inv);
                    }
                }
                Projection::BotBars => {
                    contacts::link_contacts(plan, &mut self.state, &self.neighbours.near)
                }
                Projection::LinkObjects => contacts::link_objects(plan, &mut self.state),
                Projection::ObjectObjects => objects::object_objects(plan, &mut self.state),
                Projection::LinkWalls => contacts::link_walls(plan, &mut self.state),
                Projection::Walls => {
                    if plan.closing_walls {
                        walls::walls(
                            plan,
                            &mut self.state,
                            &self.prev,
                            &mut self.wall_hits,
                            false,
                        );
                    }
                    if plan.runs(Kernel::Objects) {
                        objects::object_walls(plan, &mut self.state);
                    }
                }
            }
        }
        if marked {
            self.add_turn(turn, inv);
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
            let jammed = rigid::jammed(plan, &self.state, JAM_TOL);
            if !jammed.iter().any(|&j| j) {
                return;
            }
            let s = &self.state;
            self.save.clear();
            for v in [&s.x, &s.y, &s.ox, &s.oy, &s.oa] {
                self.save.extend_from_slice(v);
            }
            self.projections(plan, false, 0.0);
            let s = &mut self.state;
            let mut k = 0;
            for v in [&mut s.x, &mut s.y, &mut s.ox, &mut s.oy, &mut s.oa] {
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
            self.marked.x.clone_from(&self.state.x);
            self.marked.y.clone_from(&self.state.y);
        }
    }

    /// Adds the displacement since [`Engine::mark`], as a velocity, to the heading-turning
    /// contact velocity.
    #[inline(always)]
    fn add_turn(&mut self, turn: bool, inv: f64) {
        if !turn {
            return;
        }
        let (s, m, c) = (&self.state, &self.marked, &mut self.contact);
        for i in 0..s.x.len() {
            let (x, y, px, py) = (s.x[i], s.y[i], m.x[i], m.y[i]);
            let (mut cx, mut cy) = (c.cx[i], c.cy[i]);
            for l in 0..LANES {
                cx[l] += (x[l] - px[l]) * inv;
                cy[l] += (y[l] - py[l]) * inv;
            }
            (c.cx[i], c.cy[i]) = (cx, cy);
        }
    }
}
