//! Initial conditions: each replica's bot positions, headings and object poses, drawn from its
//! own stream, and the checks that they do not overlap.

use crate::geometry::{dist2, distance_to_object, nearest_on_wall};
use crate::plan::Plan;
use crate::rng::{LANES, LaneRng};
use crate::scene::Shape;
use crate::state::State;
use crate::topology::{neutral_positions, shape_positions, straight_positions};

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

/// Draws the initial state of each real lane of `s` from its own stream (redrawing a jittered
/// condition that overlaps), and makes the spare lanes copies of lane 0, state and stream.
pub(crate) fn draw_lanes(
    plan: &Plan,
    rng: &mut LaneRng,
    s: &mut State,
    replicas: &[u64],
) -> Result<(), InitError> {
    for l in 0..replicas.len() {
        let mut tries = 0;
        let init = loop {
            let init = draw_initial(plan, || rng.symmetric_lane(l));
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
            s.x[i][l] = p[0];
            s.y[i][l] = p[1];
            s.phi[i][l] = *h;
        }
        for (k, o) in init.obj.iter().enumerate() {
            s.ox[k][l] = o[0];
            s.oy[k][l] = o[1];
            s.oa[k][l] = o[2];
        }
    }
    // Spare lanes repeat lane 0 exactly (state and stream).
    for l in replicas.len()..LANES {
        rng.copy_lane(0, l);
        for v in [
            &mut s.x, &mut s.y, &mut s.phi, &mut s.ox, &mut s.oy, &mut s.oa,
        ] {
            for e in v.iter_mut() {
                e[l] = e[0];
            }
        }
    }
    Ok(())
}
