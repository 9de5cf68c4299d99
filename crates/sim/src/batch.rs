//! A batch of up to [`LANES`] replicas of one scene stepping together in SIMD lanes: the
//! public face of the engine. A batch of fewer than eight replicas fills the spare lanes with
//! copies of its first replica, whose results are discarded. The step itself is in `step.rs`,
//! its per-instruction-set loops in `dispatch.rs`.

use crate::dispatch;
use crate::init::{InitError, draw_lanes};
use crate::plan::Plan;
use crate::rng::{LANES, LaneRng};
use crate::step::Engine;

pub use crate::state::{Failure, FailureKind};

/// A batch of replicas stepping together.
#[derive(Debug, Clone)]
pub struct Batch {
    replicas: Vec<u64>,
    seed: u64,
    /// Instruction set chosen once, at creation.
    isa: dispatch::Isa,
    /// State, forces and scratch of the lanes.
    pub(crate) engine: Engine,
}

impl Batch {
    /// Draws the initial state of each replica (at most [`LANES`]) from its own stream.
    pub fn new(plan: &Plan, seed: u64, replicas: &[u64]) -> Result<Batch, InitError> {
        assert!(
            !replicas.is_empty() && replicas.len() <= LANES,
            "a batch holds 1 to {LANES} replicas"
        );
        let mut keys = [replicas[0]; LANES];
        keys[..replicas.len()].copy_from_slice(replicas);
        let mut engine = Engine::new(plan, replicas.len(), LaneRng::new(seed, &keys));
        draw_lanes(plan, &mut engine.noise.rng, &mut engine.state, replicas)?;
        engine.start(plan);
        Ok(Batch {
            replicas: replicas.to_vec(),
            seed,
            isa: dispatch::Isa::best(),
            engine,
        })
    }

    /// Advances every lane by one step, with the widest SIMD instruction set this CPU has.
    pub fn step(&mut self, plan: &Plan) {
        dispatch::steps(plan, &mut self.engine, self.isa, 1);
    }

    /// Advances every lane by `n` steps in one call (cheaper per step than `n` calls of
    /// [`Batch::step`]; the result is the same).
    pub fn advance(&mut self, plan: &Plan, n: u64) {
        dispatch::steps(plan, &mut self.engine, self.isa, n);
    }

    /// Advances in one call to the next step that is a multiple of `every` (a recorded frame),
    /// or to the plan's last step if that comes first; returns the steps taken. A lane that fails
    /// on the way keeps the step it failed at ([`Batch::failures`]).
    pub fn advance_to_frame(&mut self, plan: &Plan, every: u64) -> u64 {
        let every = every.max(1);
        let left = plan.steps.saturating_sub(self.engine.state.step);
        let n = (every - self.engine.state.step % every).min(left);
        self.advance(plan, n);
        n
    }

    /// Advances every lane by `n` steps with a chosen instruction set (for tests that prove the
    /// result does not depend on it, and for benchmarks). Falls back to the baseline if the CPU
    /// lacks it.
    pub fn advance_with(&mut self, plan: &Plan, n: u64, isa: dispatch::Isa) {
        dispatch::steps(plan, &mut self.engine, isa, n);
    }

    /// Makes lane `lane` non-finite (bot 0's x becomes NaN), so that it fails in the next step
    /// exactly as a blow-up would: the ensemble's `inject_failure`, which proves that a failed
    /// run is counted wherever results are shown. Other lanes are untouched (lanes never
    /// interact).
    pub fn poison(&mut self, lane: usize) {
        self.engine.state.x[0][lane] = f64::NAN;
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
        self.engine.state.step
    }

    /// First failure of each lane.
    pub fn failures(&self) -> &[Option<Failure>] {
        &self.engine.state.failed
    }

    /// Position of bot `bot` in lane `lane`.
    pub fn pos(&self, bot: usize, lane: usize) -> [f64; 2] {
        [
            self.engine.state.x[bot][lane],
            self.engine.state.y[bot][lane],
        ]
    }

    /// Heading of bot `bot` in lane `lane` (rad, unwrapped).
    pub fn heading(&self, bot: usize, lane: usize) -> f64 {
        self.engine.state.phi[bot][lane]
    }

    /// Pose (x, y, angle) of object `object` in lane `lane`.
    pub fn object(&self, object: usize, lane: usize) -> [f64; 3] {
        let s = &self.engine.state;
        [s.ox[object][lane], s.oy[object][lane], s.oa[object][lane]]
    }

    /// Number of bots.
    pub fn bots(&self) -> usize {
        self.engine.state.x.len()
    }

    /// Number of objects.
    pub fn objects(&self) -> usize {
        self.engine.state.ox.len()
    }
}
