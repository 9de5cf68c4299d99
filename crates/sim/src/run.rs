//! Running replicas to the end and recording decimated trajectories.

use crate::batch::{Batch, Failure};
use crate::init::InitError;
use crate::plan::Plan;
use crate::rng::LANES;

/// The recorded trajectory of one replica.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Replica id.
    pub replica: u64,
    /// Step number of each frame.
    pub steps: Vec<u64>,
    /// Bot x per frame, `frame * bots + bot` (cm).
    pub x: Vec<f64>,
    /// Bot y per frame (cm).
    pub y: Vec<f64>,
    /// Bot heading per frame (rad, unwrapped).
    pub phi: Vec<f64>,
    /// Object pose per frame, `(frame * objects + object) * 3 + {x, y, angle}`.
    pub objects: Vec<f64>,
    /// Set when the run went non-finite; frames stop at the last finite one.
    pub failure: Option<Failure>,
}

impl Track {
    /// Number of recorded frames.
    pub fn frames(&self) -> usize {
        self.steps.len()
    }
}

fn record(b: &Batch, lane: usize, t: &mut Track) {
    t.steps.push(b.steps_taken());
    for bot in 0..b.bots() {
        let [x, y] = b.pos(bot, lane);
        t.x.push(x);
        t.y.push(y);
        t.phi.push(b.heading(bot, lane));
    }
    for o in 0..b.objects() {
        t.objects.extend(b.object(o, lane));
    }
}

/// Runs `replicas` of `plan` for `plan.steps` steps, in batches of [`LANES`] lanes, recording
/// every `every`-th step (and step 0). A lane that fails stops recording; the others go on.
pub fn run_batch(
    plan: &Plan,
    seed: u64,
    replicas: &[u64],
    every: u64,
) -> Result<Vec<Track>, InitError> {
    let mut out = Vec::with_capacity(replicas.len());
    for chunk in replicas.chunks(LANES) {
        out.extend(run_block(plan, seed, chunk, every)?);
    }
    Ok(out)
}

fn run_block(
    plan: &Plan,
    seed: u64,
    replicas: &[u64],
    every: u64,
) -> Result<Vec<Track>, InitError> {
    let mut b = Batch::new(plan, seed, replicas)?;
    let mut tracks: Vec<Track> = replicas
        .iter()
        .map(|&replica| Track {
            replica,
            steps: Vec::new(),
            x: Vec::new(),
            y: Vec::new(),
            phi: Vec::new(),
            objects: Vec::new(),
            failure: None,
        })
        .collect();
    for (l, t) in tracks.iter_mut().enumerate() {
        record(&b, l, t);
    }
    let every = every.max(1);
    while b.steps_taken() < plan.steps {
        b.advance_to_frame(plan, every);
        let due = b.steps_taken() % every == 0;
        for (l, t) in tracks.iter_mut().enumerate() {
            if t.failure.is_some() {
                continue;
            }
            if let Some(f) = b.failures()[l] {
                t.failure = Some(f);
            } else if due {
                record(&b, l, t);
            }
        }
        if tracks.iter().all(|t| t.failure.is_some()) {
            break;
        }
    }
    Ok(tracks)
}

/// Runs one replica alone.
pub fn run_one(plan: &Plan, seed: u64, replica: u64, every: u64) -> Result<Track, InitError> {
    let mut v = run_batch(plan, seed, &[replica], every)?;
    Ok(v.remove(0))
}
