//! This step's noise: every lane's normals, drawn from its own stream in the fixed per-replica
//! order, which the position update reads.

use crate::plan::Plan;
use crate::rng::{LANES, LaneRng};
use crate::state::Lane;

/// The lanes' random streams and the pool of normals drawn from them.
#[derive(Debug, Clone)]
pub(crate) struct Noise {
    /// One xoshiro256++ stream per lane.
    pub rng: LaneRng,
    /// This step's normals in stream order, plus at most one left over from the last Box-Muller
    /// pair ([`Noise::take`]): `normals[next..filled]` are drawn and not yet used.
    pub normals: Vec<Lane>,
    next: usize,
    filled: usize,
    /// Where this step's noise starts in `normals` (per bot: x, y, heading, as the plan uses).
    pub at: usize,
    /// Accumulator for coarse runs that reuse fine increments.
    sum: Vec<Lane>,
}

impl Noise {
    /// An empty pool over the given streams.
    pub fn new(rng: LaneRng) -> Noise {
        Noise {
            rng,
            normals: Vec::new(),
            next: 0,
            filled: 0,
            at: 0,
            sum: Vec::new(),
        }
    }

    /// Draws this step's noise for every bot of every lane, in the fixed per-replica order
    /// (x, y, heading per bot), and leaves it at `normals[at..]`.
    #[inline(always)]
    pub fn draw(&mut self, plan: &Plan) {
        let trans = plan.trans_amp > 0.0;
        let rot = plan.rot_amp > 0.0;
        if !trans && !rot {
            return;
        }
        let nb = plan.topo.bots;
        // Slots used per bot: x and y if translational, heading if rotational.
        let per = 2 * usize::from(trans) + usize::from(rot);
        let total = per * nb;
        let c = plan.noise_substeps;
        let uniform = plan.uniform_increments;
        if c <= 1 {
            self.at = self.take(total, uniform);
        } else {
            // Sum c fine draws per slot: the coarse step's increment is exactly the sum of the c fine
            // increments a run at dt / c with the same seed would use.
            self.sum.resize(total, [0.0; LANES]);
            self.sum[..total].fill([0.0; LANES]);
            let mut at = 0;
            for _ in 0..c {
                at = self.take(total, uniform);
                for k in 0..total {
                    for l in 0..LANES {
                        self.sum[k][l] += self.normals[at + k][l];
                    }
                }
            }
            // The last slice taken is this step's to overwrite: its normals are used up.
            let norm = 1.0 / (c as f64).sqrt();
            for k in 0..total {
                for l in 0..LANES {
                    self.normals[at + k][l] = self.sum[k][l] * norm;
                }
            }
            self.at = at;
        }
        if let Some(f) = plan.noise_frame {
            for bot in 0..nb {
                let base = self.at + bot * per;
                for l in 0..LANES {
                    if trans {
                        let (x, y) = (self.normals[base][l], self.normals[base + 1][l]);
                        self.normals[base][l] = f.m[0] * x + f.m[1] * y;
                        self.normals[base + 1][l] = f.m[2] * x + f.m[3] * y;
                    }
                    if rot {
                        self.normals[base + per - 1][l] *= f.rot_sign;
                    }
                }
            }
        }
    }

    /// Takes the next `total` normals (or, with `uniform`, unit-variance uniforms) of every
    /// lane's stream and returns where they start in `normals`. Both come in pairs; a pool
    /// refilled with just enough whole pairs keeps the odd one left over for the next call, so
    /// every number of a replica's stream is used once and in order, however the stream is cut
    /// into steps. (Drawing further ahead was measured slower: a step's own draws overlap with
    /// its update on an out-of-order CPU, a burst does not.)
    #[inline(always)]
    fn take(&mut self, total: usize, uniform: bool) -> usize {
        if self.filled - self.next < total {
            self.normals.copy_within(self.next..self.filled, 0);
            self.filled -= self.next;
            self.next = 0;
            let end = self.filled + 2 * (total - self.filled).div_ceil(2);
            if self.normals.len() < end {
                self.normals.resize(end, [0.0; LANES]);
            }
            for k in (self.filled..end).step_by(2) {
                let (z0, z1) = if uniform {
                    self.rng.uniform_pair()
                } else {
                    self.rng.normal_pair()
                };
                self.normals[k] = z0;
                self.normals[k + 1] = z1;
            }
            self.filled = end;
        }
        let at = self.next;
        self.next += total;
        at
    }
}
