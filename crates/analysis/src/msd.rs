//! Windowed (time-origin averaged) mean squared displacement of 2-D tracks, by FFT.
//!
//! For a track r_0..r_{N-1} the windowed MSD at lag m is
//! `MSD(m) = 1/(N-m) sum_k |r_{k+m} - r_k|^2 = S1(m) - 2 S2(m)` with
//! `S1(m) = 1/(N-m) sum_k (|r_k|^2 + |r_{k+m}|^2)` (a running sum, O(N)) and
//! `S2(m) = 1/(N-m) sum_k r_k . r_{k+m}` (an autocorrelation: O(N log N) by FFT of the track
//! zero-padded to a power of two >= 2N, so the circular correlation equals the linear one).
//! x and y are packed as one complex signal z = x + iy: the real part of the autocorrelation of
//! z is exactly the sum of the x and y autocorrelations, so one transform does both axes.
//! The track's mean is removed first (the MSD does not change) so S1 and 2 S2 stay small and their
//! difference keeps its precision over long tracks.

use crate::fft::{C, Plan};
use rayon::prelude::*;

/// The windowed MSD of one track at every lag 0..N-1 (cm^2 for cm input), by FFT.
/// `xy` holds N points as `[x0, y0, x1, y1, ...]`.
pub fn msd_fft(xy: &[f64]) -> Vec<f64> {
    match plan_for(xy.len() / 2) {
        Some(plan) => msd_fft_with(&plan, xy),
        None => Vec::new(),
    }
}

/// The FFT plan for tracks of `n` points (length the next power of two >= 2n).
pub fn plan_for(n: usize) -> Option<Plan> {
    Plan::new((2 * n).next_power_of_two().max(1))
}

/// [`msd_fft`] with a plan made by [`plan_for`] for this track length, shared across tracks;
/// an empty result when the plan does not fit the track.
pub fn msd_fft_with(plan: &Plan, xy: &[f64]) -> Vec<f64> {
    let n = xy.len() / 2;
    if n == 0 || plan.len() < 2 * n {
        return Vec::new();
    }
    let (mx, my) = xy
        .chunks_exact(2)
        .fold((0.0, 0.0), |(a, b), p| (a + p[0], b + p[1]));
    let (mx, my) = (mx / n as f64, my / n as f64);
    let m = plan.len();
    let mut z: Vec<C> = vec![(0.0, 0.0); m];
    let mut d = vec![0.0; n];
    for (k, p) in xy.chunks_exact(2).enumerate() {
        let (x, y) = (p[0] - mx, p[1] - my);
        z[k] = (x, y);
        d[k] = x * x + y * y;
    }
    // `z` has the plan's length by construction, so `run` cannot refuse it.
    plan.run(&mut z, false);
    for c in z.iter_mut() {
        *c = (c.0 * c.0 + c.1 * c.1, 0.0);
    }
    plan.run(&mut z, true);
    let mut out = vec![0.0; n];
    let mut q = 2.0 * d.iter().sum::<f64>();
    for lag in 0..n {
        if lag > 0 {
            q -= d[lag - 1] + d[n - lag];
        }
        let w = (n - lag) as f64;
        let s2 = z[lag].0 / m as f64 / w;
        out[lag] = (q / w - 2.0 * s2).max(0.0);
    }
    out[0] = 0.0;
    out
}

/// The same quantity by the O(N^2) definition, at the given lags only: the reference the FFT is
/// tested against (and a fallback nobody should need).
pub fn msd_direct(xy: &[f64], lags: &[usize]) -> Vec<f64> {
    let n = xy.len() / 2;
    lags.iter()
        .map(|&m| {
            if m >= n {
                return f64::NAN;
            }
            let s: f64 = (0..n - m)
                .map(|k| {
                    let dx = xy[2 * (k + m)] - xy[2 * k];
                    let dy = xy[2 * (k + m) + 1] - xy[2 * k + 1];
                    dx * dx + dy * dy
                })
                .sum();
            s / (n - m) as f64
        })
        .collect()
}

/// `count` distinct frame lags spaced evenly in log between `min` and `max` (inclusive, frames),
/// rounded to integers; fewer come back when the range holds fewer integers.
pub fn log_lags(min: usize, max: usize, count: usize) -> Vec<usize> {
    let (min, max) = (min.max(1), max.max(1));
    if max < min || count == 0 {
        return Vec::new();
    }
    let mut v: Vec<usize> = (0..count)
        .map(|i| {
            let f = if count == 1 {
                1.0
            } else {
                i as f64 / (count - 1) as f64
            };
            ((min as f64).ln() + f * ((max as f64).ln() - (min as f64).ln()))
                .exp()
                .round() as usize
        })
        .collect();
    v.dedup();
    v
}

/// Ensemble MSD at `lags`: each track's windowed MSD (FFT), then mean and standard error
/// across tracks. Why across tracks and never across windows: windows of one track overlap and
/// are strongly correlated, so their scatter understates the error; independent runs do not.
/// Returns `(mean, se)` per lag (se is NaN with fewer than two tracks).
pub fn ensemble_msd(tracks: &[Vec<f64>], lags: &[usize]) -> (Vec<f64>, Vec<f64>) {
    mean_se_across(&per_track_msd(tracks, lags), lags.len())
}

/// Each track's windowed MSD (FFT) at `lags`, one curve per track (NaN past a track's end).
pub fn per_track_msd(tracks: &[Vec<f64>], lags: &[usize]) -> Vec<Vec<f64>> {
    let plan = plan_for(tracks.first().map_or(0, |t| t.len() / 2));
    tracks
        .par_iter()
        .map(|t| {
            let full = match &plan {
                Some(p) if p.len() >= t.len() => msd_fft_with(p, t),
                _ => msd_fft(t),
            };
            lags.iter()
                .map(|&l| full.get(l).copied().unwrap_or(f64::NAN))
                .collect()
        })
        .collect()
}

/// Mean and standard error at each of `lags` lags across per-track curves (all NaN without
/// curves).
pub fn mean_se_across(per: &[Vec<f64>], lags: usize) -> (Vec<f64>, Vec<f64>) {
    let n = lags;
    let mut mean = vec![f64::NAN; n];
    let mut se = vec![f64::NAN; n];
    for i in 0..n {
        let vals: Vec<f64> = per
            .iter()
            .map(|p| p.get(i).copied().unwrap_or(f64::NAN))
            .collect();
        (mean[i], se[i]) = crate::stats::mean_se(&vals);
    }
    (mean, se)
}

/// Particle-averaged windowed MSD at every lag, for many tracks of equal length, in parallel:
/// what `freud.msd.MSD(mode="window")` computes (the benchmark).
pub fn mean_msd_all_lags(tracks: &[Vec<f64>]) -> Vec<f64> {
    let n = tracks.first().map_or(0, |t| t.len() / 2);
    let sum = tracks.par_iter().map(|t| msd_fft(t)).reduce(
        || vec![0.0; n],
        |mut a, b| {
            for (x, y) in a.iter_mut().zip(b) {
                *x += y;
            }
            a
        },
    );
    sum.into_iter()
        .map(|s| s / tracks.len().max(1) as f64)
        .collect()
}

/// The active Brownian particle's MSD in 2-D: `4 D_t t + 2 v0^2/D_r^2 (D_r t + e^{-D_r t} - 1)`.
pub fn abp_msd(t: f64, d_t: f64, d_r: f64, v0: f64) -> f64 {
    let x = d_r * t;
    // For small D_r t the bracket loses precision: use its series x^2/2 - x^3/6 + x^4/24.
    let bracket = if x < 1e-4 {
        x * x / 2.0 - x * x * x / 6.0 + x * x * x * x / 24.0
    } else {
        x + (-x).exp() - 1.0
    };
    4.0 * d_t * t + 2.0 * v0 * v0 / (d_r * d_r) * bracket
}

#[cfg(test)]
mod tests {
    use super::*;

    fn walk(n: usize, seed: u64) -> Vec<f64> {
        // A deterministic pseudo-random walk (xorshift), enough to exercise every lag.
        let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let (mut x, mut y) = (100.0, -50.0);
        let mut v = Vec::with_capacity(2 * n);
        for _ in 0..n {
            x += next() + 0.05;
            y += next();
            v.push(x);
            v.push(y);
        }
        v
    }

    #[test]
    fn fft_msd_matches_direct_at_every_lag() {
        for n in [1, 2, 3, 17, 256, 1000] {
            let t = walk(n, n as u64);
            let lags: Vec<usize> = (0..n).collect();
            let a = msd_fft(&t);
            let b = msd_direct(&t, &lags);
            for (l, (x, y)) in a.iter().zip(&b).enumerate() {
                assert!(
                    (x - y).abs() <= 1e-9 * y.abs().max(1.0),
                    "n {n} lag {l}: fft {x} direct {y}"
                );
            }
        }
    }

    #[test]
    fn log_lags_are_increasing_and_bounded() {
        let l = log_lags(1, 1000, 30);
        assert_eq!(l.first(), Some(&1));
        assert_eq!(l.last(), Some(&1000));
        assert!(l.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(log_lags(5, 4, 10), Vec::<usize>::new());
    }

    #[test]
    fn abp_limits() {
        // Short times: ballistic v0^2 t^2 + diffusive 4 D_t t; long times: 4 (D_t + v0^2/2D_r) t.
        let (dt, dr, v0) = (0.02, 2.0, 8.0);
        let t = 1e-3;
        assert!((abp_msd(t, dt, dr, v0) - (4.0 * dt * t + v0 * v0 * t * t)).abs() < 1e-6);
        let t = 1e4;
        let lin = 4.0 * (dt + v0 * v0 / (2.0 * dr)) * t;
        assert!((abp_msd(t, dt, dr, v0) / lin - 1.0).abs() < 1e-3);
    }
}
