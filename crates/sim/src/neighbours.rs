//! The steric neighbour list: the bot pairs close enough to touch, shared by the steric force
//! kernel and the bot-bar contacts. It reads the state and is rebuilt after a step when some
//! bot has moved far enough that an unlisted pair could have come into contact.

use crate::plan::Plan;
use crate::rng::LANES;
use crate::state::{Lane, State, any_closer};

/// Neighbour lists pay off once there are more pairs than bots (N >= 5 chains): only about
/// one pair per bot is ever close.
fn uses_neighbour_list(plan: &Plan) -> bool {
    plan.pairs.len() + plan.inter_pairs.len() > plan.topo.bots
}

/// Extra distance beyond d kept in the neighbour list (cm).
const SKIN: f64 = 0.3;

/// Candidate steric pairs and the positions they were found at.
#[derive(Debug, Clone, Default)]
pub(crate) struct Neighbours {
    /// Candidate steric pairs within d + skin in some lane at the last rebuild.
    pub near: Vec<[usize; 2]>,
    /// Positions at the last rebuild.
    ref_x: Vec<Lane>,
    ref_y: Vec<Lane>,
}

impl Neighbours {
    /// Rebuilds the steric candidate list: every pair closer than d + skin in any lane, in the
    /// (i, j) order of the full pair list. A lane adds a pair's force only when that pair overlaps
    /// in that lane, so the force sums are term for term those of the full list: the result is the
    /// same whatever the batch holds.
    #[inline(always)]
    pub fn rebuild(&mut self, plan: &Plan, s: &State) {
        self.near.clear();
        let cut = plan.d + SKIN;
        let mut all: Vec<[usize; 2]> = plan
            .pairs
            .iter()
            .chain(&plan.inter_pairs)
            .copied()
            .collect();
        all.sort_unstable();
        if !uses_neighbour_list(plan) {
            self.near = all;
            return;
        }
        for [i, j] in all {
            if any_closer(&s.x[j], &s.y[j], &s.x[i], &s.y[i], cut * cut) {
                self.near.push([i, j]);
            }
        }
        self.ref_x.clone_from(&s.x);
        self.ref_y.clone_from(&s.y);
    }

    /// Rebuilds the list once some bot in some lane has moved more than skin/2 since the last build
    /// (so no pair can have come within d unseen).
    #[inline(always)]
    pub fn maybe_rebuild(&mut self, plan: &Plan, s: &State) {
        if !uses_neighbour_list(plan) {
            return;
        }
        let lim = 0.25 * SKIN * SKIN;
        let mut far = false;
        for i in 0..s.x.len() {
            for l in 0..LANES {
                let dx = s.x[i][l] - self.ref_x[i][l];
                let dy = s.y[i][l] - self.ref_y[i][l];
                far |= dx * dx + dy * dy > lim;
            }
        }
        if far {
            self.rebuild(plan, s);
        }
    }
}
