//! Random streams keyed by (seed, replica), eight replicas side by side.
//!
//! Every replica owns one xoshiro256++ stream derived from its (seed, replica) key by SplitMix64
//! mixing, and consumes it in a fixed order (initial jitter first, then per step and per bot:
//! x noise, y noise, heading noise). The eight lanes of a batch keep their states in
//! structure-of-arrays form so one call advances all of them with SIMD integer operations, and
//! normals come from a Box-Muller transform built on [`crate::math`], so the whole noise kernel
//! vectorises. A replica therefore draws exactly the same numbers alone, in any lane of any
//! batch, on any thread and at any SIMD width.

use crate::math::{ln, sin_cos};

/// Replicas stepped together in one batch (SIMD lanes).
pub const LANES: usize = 8;

/// SplitMix64 finaliser: a bijective mixer, so distinct keys give distinct seeds.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The xoshiro256++ state of one replica, derived from its key.
fn seed_state(seed: u64, replica: u64) -> [u64; 4] {
    let a = mix(seed);
    let b = mix(a ^ mix(replica ^ 0x6A09_E667_F3BC_C909));
    let mut s = [0u64; 4];
    for (k, v) in s.iter_mut().enumerate() {
        *v = mix(b.wrapping_add(k as u64));
    }
    if s == [0; 4] {
        s[0] = 1; // the all-zero state is a fixed point of xoshiro
    }
    s
}

/// Uniform double in [0, 1) from the top 52 bits, by bit manipulation (vectorises).
#[inline(always)]
fn unit(x: u64) -> f64 {
    f64::from_bits(0x3FF0_0000_0000_0000 | (x >> 12)) - 1.0
}

/// Eight independent xoshiro256++ streams in structure-of-arrays form.
#[derive(Debug, Clone)]
pub struct LaneRng {
    s: [[u64; LANES]; 4],
}

impl LaneRng {
    /// Streams for the given (seed, replica) keys, one per lane.
    pub fn new(seed: u64, replicas: &[u64; LANES]) -> LaneRng {
        let mut s = [[0u64; LANES]; 4];
        for (l, &r) in replicas.iter().enumerate() {
            let st = seed_state(seed, r);
            for k in 0..4 {
                s[k][l] = st[k];
            }
        }
        LaneRng { s }
    }

    /// Copies lane `from`'s stream into lane `to` (padding lanes mirror a real one).
    pub fn copy_lane(&mut self, from: usize, to: usize) {
        for k in 0..4 {
            self.s[k][to] = self.s[k][from];
        }
    }

    /// Next 64-bit output of every lane.
    #[inline(always)]
    pub fn next_all(&mut self) -> [u64; LANES] {
        let mut out = [0u64; LANES];
        for (l, o) in out.iter_mut().enumerate() {
            *o = self.next_lane(l);
        }
        out
    }

    /// Next output of one lane (xoshiro256++). The lane loop of [`LaneRng::next_all`] over this
    /// compiles to SIMD integer code.
    #[inline(always)]
    pub fn next_lane(&mut self, l: usize) -> u64 {
        let [s0, s1, s2, s3] = &mut self.s;
        let out = s0[l]
            .wrapping_add(s3[l])
            .rotate_left(23)
            .wrapping_add(s0[l]);
        let t = s1[l] << 17;
        s2[l] ^= s0[l];
        s3[l] ^= s1[l];
        s1[l] ^= s2[l];
        s0[l] ^= s3[l];
        s2[l] ^= t;
        s3[l] = s3[l].rotate_left(45);
        out
    }

    /// A uniform deviate in [-1, 1) for one lane.
    pub fn symmetric_lane(&mut self, l: usize) -> f64 {
        2.0 * unit(self.next_lane(l)) - 1.0
    }

    /// Two independent standard normals per lane (Box-Muller).
    #[inline(always)]
    pub fn normal_pair(&mut self) -> ([f64; LANES], [f64; LANES]) {
        let a = self.next_all();
        let b = self.next_all();
        let mut z0 = [0.0; LANES];
        let mut z1 = [0.0; LANES];
        for l in 0..LANES {
            // u1 in (0, 1] so the logarithm is finite.
            let u1 = 1.0 - unit(a[l]);
            let r = (-2.0 * ln(u1)).sqrt();
            let (s, c) = sin_cos(std::f64::consts::TAU * unit(b[l]));
            z0[l] = r * c;
            z1[l] = r * s;
        }
        (z0, z1)
    }

    /// Two independent uniforms of mean 0 and variance 1 per lane, on [-sqrt 3, sqrt 3), from
    /// the two 32-bit halves of one draw (at the centres of 2^32 equal cells, so the set of
    /// values is symmetric about 0 and the mean is exactly 0): the increments of
    /// `[integrator] increments = "uniform"`, with no transcendental function.
    #[inline(always)]
    pub fn uniform_pair(&mut self) -> ([f64; LANES], [f64; LANES]) {
        const HALF_WIDTH: f64 = 1.732_050_807_568_877_2; // sqrt 3
        const CELL: f64 = 2.0 * HALF_WIDTH / 4_294_967_296.0;
        let a = self.next_all();
        let mut z0 = [0.0; LANES];
        let mut z1 = [0.0; LANES];
        for l in 0..LANES {
            z0[l] = ((a[l] >> 32) as f64 + 0.5) * CELL - HALF_WIDTH;
            z1[l] = ((a[l] & 0xffff_ffff) as f64 + 0.5) * CELL - HALF_WIDTH;
        }
        (z0, z1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_xoshiro::rand_core::{Rng, SeedableRng};
    use rand_xoshiro::{SplitMix64, Xoshiro256PlusPlus};

    /// Each lane is xoshiro256++ as published: its raw outputs equal, bit for bit, those of
    /// `rand_xoshiro`'s reference implementation started from the same state.
    #[test]
    fn every_lane_is_the_reference_xoshiro256plusplus() {
        let keys = [0, 1, 2, 3, 7, 1000, u64::MAX, 42];
        for seed in [0, 1, 77, u64::MAX] {
            let mut lanes = LaneRng::new(seed, &keys);
            let mut reference: Vec<Xoshiro256PlusPlus> = keys
                .iter()
                .map(|&r| {
                    let mut bytes = [0u8; 32];
                    for (k, w) in seed_state(seed, r).iter().enumerate() {
                        bytes[8 * k..8 * k + 8].copy_from_slice(&w.to_le_bytes());
                    }
                    Xoshiro256PlusPlus::from_seed(bytes)
                })
                .collect();
            for _ in 0..1000 {
                let got = lanes.next_all();
                for (l, g) in reference.iter_mut().enumerate() {
                    assert_eq!(got[l], g.next_u64(), "seed {seed}, lane {l}");
                }
            }
        }
    }

    /// The key mixer is SplitMix64's output function: `mix(z)` is the first output of
    /// `rand_xoshiro`'s SplitMix64 seeded with `z`.
    #[test]
    fn mix_is_splitmix64() {
        for z in [0, 1, 0x6A09_E667_F3BC_C909, u64::MAX] {
            assert_eq!(mix(z), SplitMix64::seed_from_u64(z).next_u64(), "{z}");
        }
    }

    #[test]
    fn lanes_are_independent_of_their_neighbours() {
        let a = LaneRng::new(7, &[0, 1, 2, 3, 4, 5, 6, 7]);
        let b = LaneRng::new(7, &[9, 9, 9, 3, 9, 9, 9, 9]);
        let (mut a, mut b) = (a, b);
        for _ in 0..10 {
            let (x, y) = (a.normal_pair(), b.normal_pair());
            assert_eq!(x.0[3], y.0[3]);
            assert_eq!(x.1[3], y.1[3]);
            assert_ne!(x.0[2], y.0[2]);
        }
        let mut c = LaneRng::new(8, &[3; LANES]);
        assert_ne!(
            c.normal_pair().0[0],
            LaneRng::new(7, &[3; LANES]).normal_pair().0[0]
        );
    }

    /// The uniform increments have mean 0, variance 1, no skew and the uniform's fourth
    /// moment 9/5 (a normal's is 3), within 5 standard errors; and the two halves of a draw
    /// are uncorrelated.
    #[test]
    fn uniform_increments_have_the_uniform_moments() {
        let mut r = LaneRng::new(1, &[0, 1, 2, 3, 4, 5, 6, 7]);
        let (mut m1, mut m2, mut m3, mut m4, mut c, mut n) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0_f64);
        let mut extreme = 0.0_f64;
        for _ in 0..50_000 {
            let (a, b) = r.uniform_pair();
            for (x, y) in a.into_iter().zip(b) {
                for z in [x, y] {
                    m1 += z;
                    m2 += z * z;
                    m3 += z * z * z;
                    m4 += z * z * z * z;
                    extreme = extreme.max(z.abs());
                    n += 1.0;
                }
                c += x * y;
            }
        }
        let se = (1.0 / n).sqrt();
        // Standard deviations of the sample moments of a unit uniform: var(z^2) = 9/5 - 1,
        // var(z^3) = 27/7, var(z^4) = 81/9 - 81/25.
        assert!((m1 / n).abs() < 5.0 * se, "mean {}", m1 / n);
        assert!(
            (m2 / n - 1.0).abs() < 5.0 * se * 0.8f64.sqrt(),
            "var {}",
            m2 / n
        );
        assert!((m3 / n).abs() < 5.0 * se * (27.0f64 / 7.0).sqrt());
        assert!(
            (m4 / n - 1.8).abs() < 5.0 * se * (9.0f64 - 81.0 / 25.0).sqrt(),
            "{}",
            m4 / n
        );
        assert!((c / (n / 2.0)).abs() < 5.0 * se * 2f64.sqrt());
        assert!(extreme < 3f64.sqrt());
    }

    #[test]
    fn normals_have_the_first_four_moments() {
        let mut r = LaneRng::new(1, &[0, 1, 2, 3, 4, 5, 6, 7]);
        let (mut m1, mut m2, mut m3, mut m4, mut n) = (0.0, 0.0, 0.0, 0.0, 0.0_f64);
        for _ in 0..50_000 {
            let (a, b) = r.normal_pair();
            for x in a.into_iter().chain(b) {
                m1 += x;
                m2 += x * x;
                m3 += x * x * x;
                m4 += x * x * x * x;
                n += 1.0;
            }
        }
        let se = (1.0 / n).sqrt();
        assert!((m1 / n).abs() < 5.0 * se);
        assert!((m2 / n - 1.0).abs() < 5.0 * se * 2f64.sqrt());
        assert!((m3 / n).abs() < 5.0 * se * 15f64.sqrt());
        assert!((m4 / n - 3.0).abs() < 5.0 * se * 96f64.sqrt());
    }
}
