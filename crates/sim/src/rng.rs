//! Random streams keyed by (seed, replica).
//!
//! Every replica owns one Xoshiro256++ stream derived from its (seed, replica) key and consumes it
//! in a fixed order (initial jitter first, then per step and per bot: x noise, y noise, heading
//! noise). A replica therefore draws exactly the same numbers whether it runs alone, in any lane
//! of any batch, or on any thread: batching and threading cannot change a trajectory.

use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal, Uniform};
use rand_xoshiro::Xoshiro256PlusPlus;

/// One replica's random stream.
#[derive(Debug, Clone)]
pub struct Stream(Xoshiro256PlusPlus);

/// SplitMix64 finaliser: a bijective mixer, so distinct keys give distinct seeds.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Stream {
    /// The stream of replica `replica` of run seed `seed`.
    pub fn new(seed: u64, replica: u64) -> Stream {
        let a = mix(seed);
        let b = mix(a ^ mix(replica ^ 0x6A09_E667_F3BC_C909));
        let mut s = [0u8; 32];
        for (k, chunk) in s.chunks_mut(8).enumerate() {
            chunk.copy_from_slice(&mix(b.wrapping_add(k as u64)).to_le_bytes());
        }
        Stream(Xoshiro256PlusPlus::from_seed(s))
    }

    /// A standard normal deviate (ziggurat).
    #[inline]
    pub fn normal(&mut self) -> f64 {
        StandardNormal.sample(&mut self.0)
    }

    /// A uniform deviate in [-1, 1).
    pub fn symmetric(&mut self) -> f64 {
        match Uniform::new(-1.0, 1.0) {
            Ok(u) => u.sample(&mut self.0),
            Err(_) => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let mut a = Stream::new(7, 3);
        let mut b = Stream::new(7, 3);
        let mut c = Stream::new(7, 4);
        let mut d = Stream::new(8, 3);
        let xa: Vec<f64> = (0..8).map(|_| a.normal()).collect();
        let xb: Vec<f64> = (0..8).map(|_| b.normal()).collect();
        let xc: Vec<f64> = (0..8).map(|_| c.normal()).collect();
        let xd: Vec<f64> = (0..8).map(|_| d.normal()).collect();
        assert_eq!(xa, xb);
        assert_ne!(xa, xc);
        assert_ne!(xa, xd);
    }

    #[test]
    fn normal_has_unit_variance() {
        let mut s = Stream::new(1, 0);
        let n = 200_000;
        let (mut m, mut v) = (0.0, 0.0);
        for _ in 0..n {
            let x = s.normal();
            m += x;
            v += x * x;
        }
        m /= n as f64;
        v = v / n as f64 - m * m;
        assert!(m.abs() < 5.0 / (n as f64).sqrt());
        assert!((v - 1.0).abs() < 0.02);
    }
}
