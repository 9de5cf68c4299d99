//! The bottom layer of the engine: what a step advances (positions, headings, object poses, the
//! step count and each lane's failure), and the per-step record of broken links.
//!
//! Every per-bot quantity is a `Vec<[f64; LANES]>` indexed by bot: the kernels loop over bots
//! (links, pairs, joints) outside and over the eight lanes inside, so the inner loops run the same
//! arithmetic on adjacent memory and compile to SIMD code. Lanes never interact: a lane's
//! trajectory depends only on its own (seed, replica) stream.
//!
//! Force kernels get a `&State` (they cannot move anything); only the motion kernels (the
//! position update, object motion) and the projections get a `&mut State`.

use crate::rng::LANES;

/// One value per lane.
pub(crate) type Lane = [f64; LANES];

/// Whether in some lane the points (ax, ay) and (bx, by) are closer than `sqrt(r2)`: the
/// whole-vector test by which a kernel skips a pair (bot pair, bot and object, chain and wall
/// end) that no lane is near, one copy for every such kernel. It only decides whether a kernel
/// looks at the pair, so it cannot change a lane's result; `#[inline(always)]` and call-free,
/// so it stays inside each dispatch copy of the step.
#[inline(always)]
pub(crate) fn any_closer(ax: &Lane, ay: &Lane, bx: &Lane, by: &Lane, r2: f64) -> bool {
    let mut any = false;
    for l in 0..LANES {
        let (dx, dy) = (ax[l] - bx[l], ay[l] - by[l]);
        any |= dx * dx + dy * dy < r2;
    }
    any
}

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

/// The dynamical state of every lane.
#[derive(Debug, Clone)]
pub(crate) struct State {
    /// Steps taken.
    pub step: u64,
    /// Bot positions (cm).
    pub x: Vec<Lane>,
    pub y: Vec<Lane>,
    /// Bot headings (rad, unwrapped).
    pub phi: Vec<Lane>,
    /// Object poses: centroid (cm) and angle (rad).
    pub ox: Vec<Lane>,
    pub oy: Vec<Lane>,
    pub oa: Vec<Lane>,
    /// First failure of each real lane.
    pub failed: Vec<Option<Failure>>,
}

impl State {
    /// All zero, for `bots` bots, `objects` objects and `lanes` real lanes.
    pub fn new(bots: usize, objects: usize, lanes: usize) -> State {
        State {
            step: 0,
            x: vec![[0.0; LANES]; bots],
            y: vec![[0.0; LANES]; bots],
            phi: vec![[0.0; LANES]; bots],
            ox: vec![[0.0; LANES]; objects],
            oy: vec![[0.0; LANES]; objects],
            oa: vec![[0.0; LANES]; objects],
            failed: vec![None; lanes],
        }
    }
}

/// Links found broken during a step, per lane: written by the spring-link force kernel and by
/// the rigid-link solve (neither may touch [`State::failed`]), turned into failures by
/// [`check_finite`] at the end of the step.
#[derive(Debug, Clone, Default)]
pub(crate) struct Breaks {
    /// Per lane, the inner bot of the first link found broken this step.
    pub first: [Option<usize>; LANES],
    /// Whether any entry of `first` is set.
    pub any: bool,
}

impl Breaks {
    /// Records link `bot` as broken in the lanes where `broken` is set (unless a lane already
    /// has a break this step).
    #[inline(always)]
    pub fn record(&mut self, broken: &[bool; LANES], bot: usize) {
        if broken.iter().any(|&x| x) {
            self.any = true;
            for l in 0..LANES {
                if broken[l] && self.first[l].is_none() {
                    self.first[l] = Some(bot);
                }
            }
        }
    }
}

/// Records the first non-finite position or heading, or broken link, of each real lane.
#[inline(always)]
pub(crate) fn check_finite(s: &mut State, breaks: &mut Breaks) {
    // v - v is 0 for a finite v and NaN for an infinite or NaN one, so the sums stay 0 exactly
    // while every value is finite: three subtractions and adds per bot instead of classifying
    // every value (which cost a fifth of a free bot's step).
    let mut acc = [0.0; LANES];
    for i in 0..s.x.len() {
        let (x, y, phi) = (&s.x[i], &s.y[i], &s.phi[i]);
        for l in 0..LANES {
            #[allow(clippy::eq_op)] // v - v is the test itself
            let nan_if_not_finite = ((x[l] - x[l]) + (y[l] - y[l])) + (phi[l] - phi[l]);
            acc[l] += nan_if_not_finite;
        }
    }
    if acc.iter().all(|&a| a == 0.0) && !breaks.any {
        return;
    }
    let broken = breaks.first;
    *breaks = Breaks::default();
    for l in 0..s.failed.len() {
        if s.failed[l].is_some() {
            continue;
        }
        let nonfinite = (0..s.x.len()).find(|&i| {
            !(s.x[i][l].is_finite() && s.y[i][l].is_finite() && s.phi[i][l].is_finite())
        });
        s.failed[l] = match (nonfinite, broken[l]) {
            (Some(bot), _) => Some(Failure {
                step: s.step,
                bot,
                kind: FailureKind::NonFinite,
            }),
            (None, Some(bot)) => Some(Failure {
                step: s.step,
                bot,
                kind: FailureKind::LinkBroken,
            }),
            (None, None) => None,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_finite_flags_exactly_the_lanes_with_a_nan_or_infinity() {
        let mut s = State::new(7, 0, 6);
        let mut br = Breaks::default();
        // Huge but finite values are not failures.
        s.x[0][0] = 1e300;
        s.phi[6][5] = -1e300;
        check_finite(&mut s, &mut br);
        assert!(s.failed.iter().all(|f| f.is_none()));
        s.y[3][1] = f64::NAN;
        s.phi[5][4] = f64::NEG_INFINITY;
        s.x[6][4] = f64::INFINITY;
        check_finite(&mut s, &mut br);
        let got: Vec<Option<(usize, FailureKind)>> = s
            .failed
            .iter()
            .map(|f| f.map(|f| (f.bot, f.kind)))
            .collect();
        let nf = FailureKind::NonFinite;
        assert_eq!(got, [None, Some((3, nf)), None, None, Some((5, nf)), None]);
        // A broken link is reported for its lane only, once.
        let mut lanes = [false; LANES];
        lanes[2] = true;
        br.record(&lanes, 4);
        check_finite(&mut s, &mut br);
        assert_eq!(s.failed[2].map(|f| f.kind), Some(FailureKind::LinkBroken));
        assert!(!br.any && br.first.iter().all(|x| x.is_none()));
        assert!(s.failed[0].is_none() && s.failed[3].is_none());
    }
}
