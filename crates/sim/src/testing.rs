//! Helpers for the kernels' unit tests (`contacts`, `rigid`, `objects`), which build small
//! chains and place their bots by hand: one copy here rather than one per test module.

use crate::rng::LANES;
use crate::scene::LinkbotSpec;
use crate::state::State;

/// A three-bot chain with the default link parameters, its first bot at (x, y).
pub(crate) fn chain3(x: f64, y: f64) -> LinkbotSpec {
    LinkbotSpec {
        n: 3,
        x,
        y,
        ..LinkbotSpec::default_chain()
    }
}

/// Puts bot `bot` at `p` in every lane.
pub(crate) fn set(b: &mut State, bot: usize, p: [f64; 2]) {
    b.x[bot] = [p[0]; LANES];
    b.y[bot] = [p[1]; LANES];
}

/// Sum of the positions of `bots` in lane 0 (the centre of mass times their number).
pub(crate) fn sum_pos(b: &State, bots: std::ops::Range<usize>) -> [f64; 2] {
    bots.fold([0.0, 0.0], |a, k| [a[0] + b.x[k][0], a[1] + b.y[k][0]])
}
