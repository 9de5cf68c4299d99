//! A small iterative radix-2 complex FFT, just enough for autocorrelations.
//!
//! Why hand-written: the only use is the windowed MSD (autocorrelation of a zero-padded track),
//! where any power-of-two length is acceptable, so a 60-line radix-2 transform is all we need;
//! an FFT crate would add build time and an API to keep up with for no gain.

/// A complex number as `(re, im)`; a plain pair keeps the transform free of dependencies.
pub type C = (f64, f64);

/// Twiddle factors `e^{-2 pi i k / n}`, `k < n/2`, for transforms of length `n`: computed once
/// and shared by every track of the same length (sin/cos per call would cost as much as the
/// butterflies). Each factor is computed directly, not by repeated multiplication, so the error
/// does not grow with the length.
#[derive(Debug, Clone)]
pub struct Plan {
    n: usize,
    tw: Vec<C>,
}

impl Plan {
    /// A plan for power-of-two length `n` (`None` otherwise).
    pub fn new(n: usize) -> Option<Plan> {
        if !n.is_power_of_two() {
            return None;
        }
        let tw = (0..n / 2)
            .map(|k| {
                let t = -2.0 * std::f64::consts::PI * k as f64 / n as f64;
                (t.cos(), t.sin())
            })
            .collect();
        Some(Plan { n, tw })
    }

    /// The transform length.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether the length is zero (never: lengths are powers of two).
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// In-place forward (`inverse = false`) or unnormalised inverse FFT of `a`; `false` without
    /// touching the data when `a.len()` is not the plan's length.
    pub fn run(&self, a: &mut [C], inverse: bool) -> bool {
        let n = a.len();
        if n != self.n {
            return false;
        }
        if n <= 1 {
            return true;
        }
        // Bit-reversal permutation.
        let mut j = 0usize;
        for i in 1..n {
            let mut bit = n >> 1;
            while j & bit != 0 {
                j ^= bit;
                bit >>= 1;
            }
            j |= bit;
            if i < j {
                a.swap(i, j);
            }
        }
        let mut len = 2;
        while len <= n {
            let half = len / 2;
            let stride = n / len;
            for start in (0..n).step_by(len) {
                for k in 0..half {
                    let (wr, wi0) = self.tw[k * stride];
                    let wi = if inverse { -wi0 } else { wi0 };
                    let (ur, ui) = a[start + k];
                    let (xr, xi) = a[start + k + half];
                    let vr = xr * wr - xi * wi;
                    let vi = xr * wi + xi * wr;
                    a[start + k] = (ur + vr, ui + vi);
                    a[start + k + half] = (ur - vr, ui - vi);
                }
            }
            len <<= 1;
        }
        true
    }
}

/// In-place forward (`inverse = false`) or unnormalised inverse FFT of `a` with a fresh plan.
/// `a.len()` must be a power of two (callers pad with zeros); other lengths return `false`
/// without touching the data.
pub fn fft(a: &mut [C], inverse: bool) -> bool {
    match Plan::new(a.len().max(1)) {
        Some(p) => p.run(a, inverse),
        None => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fft_matches_direct_dft() {
        let n = 16;
        let x: Vec<C> = (0..n)
            .map(|i| ((i as f64 * 0.7).sin(), (i as f64 * 0.3).cos()))
            .collect();
        let mut a = x.clone();
        assert!(fft(&mut a, false));
        for (k, got) in a.iter().enumerate() {
            let mut s = (0.0, 0.0);
            for (j, v) in x.iter().enumerate() {
                let t = -2.0 * std::f64::consts::PI * (j * k) as f64 / n as f64;
                s.0 += v.0 * t.cos() - v.1 * t.sin();
                s.1 += v.0 * t.sin() + v.1 * t.cos();
            }
            assert!((got.0 - s.0).abs() < 1e-12 && (got.1 - s.1).abs() < 1e-12);
        }
        assert!(fft(&mut a, true));
        for (g, v) in a.iter().zip(&x) {
            assert!((g.0 / n as f64 - v.0).abs() < 1e-12);
        }
        assert!(!fft(&mut [(0.0, 0.0); 3], false));
    }
}
