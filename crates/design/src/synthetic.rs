//! A synthetic evaluator: designs with known probabilities and no simulation, for proving the
//! search's guarantees by repetition (crates/design/tests/synthetic.rs). Run `k` of design `d`
//! under engine seed `s` is a hit of target `j` when a uniform keyed by `(s, k, d, j)` falls
//! below `p[d][j]`: as deterministic in its seeds as the engine, and as independent across
//! seeds and engine seeds.

use crate::error::Error;
use crate::search::{Batch, Count, Evaluator, Tally};

/// Known probabilities per design and target.
#[derive(Debug, Clone)]
pub struct Synthetic {
    /// `p[design][target]`.
    pub p: Vec<Vec<f64>>,
    /// Bot-steps one seed costs (any positive constant).
    pub cost: u64,
}

fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A uniform in [0, 1) keyed by four numbers.
pub fn uniform(a: u64, b: u64, c: u64, d: u64) -> f64 {
    let h = mix(mix(mix(mix(a) ^ b) ^ c) ^ d);
    (h >> 11) as f64 / (1u64 << 53) as f64
}

impl Evaluator for Synthetic {
    fn cost_per_seed(&mut self, _design: usize) -> Result<Option<u64>, Error> {
        Ok(Some(self.cost))
    }

    fn run(&mut self, batch: &Batch) -> Result<Vec<Tally>, Error> {
        Ok(batch
            .designs
            .iter()
            .map(|&d| Tally {
                targets: self.p[d]
                    .iter()
                    .enumerate()
                    .map(|(j, &p)| {
                        let hits = (0..batch.seeds)
                            .filter(|&k| uniform(batch.base_seed, k, d as u64, j as u64) < p)
                            .count() as u64;
                        Count {
                            among: batch.seeds,
                            hits,
                            cells: Default::default(),
                            moments: Default::default(),
                        }
                    })
                    .collect(),
                moments: Default::default(),
            })
            .collect())
    }
}
