//! The binomial distribution: exact tails and intervals for k successes in n runs.

/// ln Gamma(x) for x > 0 (Lanczos, g = 7, nine coefficients: relative error below 1e-15),
/// for binomial coefficients of any n without tables.
fn ln_gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Gamma(x) Gamma(1 - x) = pi / sin(pi x).
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let t = x + 7.5;
    let mut a = G[0];
    for (i, g) in G.iter().enumerate().skip(1) {
        a += g / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// ln P(X = k) for X ~ Binomial(n, p), with the limits p = 0 and p = 1 exact.
fn ln_pmf(k: u64, n: u64, p: f64) -> f64 {
    let (kf, nf) = (k as f64, n as f64);
    let ln_choose = ln_gamma(nf + 1.0) - ln_gamma(kf + 1.0) - ln_gamma(nf - kf + 1.0);
    let term = |c: f64, q: f64| if c == 0.0 { 0.0 } else { c * q.ln() };
    ln_choose + term(kf, p) + term(nf - kf, 1.0 - p)
}

/// P(X >= k) for X ~ Binomial(n, p): the one-sided p-value of "the probability exceeds p" when
/// k of n runs had the event. Summed term by term (n is at most a few times 10^4 here). NaN for
/// k > n or p outside [0, 1].
pub fn binomial_at_least(k: u64, n: u64, p: f64) -> f64 {
    if k > n || !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    if k == 0 {
        return 1.0;
    }
    (k..=n).map(|j| ln_pmf(j, n, p).exp()).sum::<f64>().min(1.0)
}

/// P(X <= k) for X ~ Binomial(n, p): the one-sided p-value of "the probability is below p".
pub fn binomial_at_most(k: u64, n: u64, p: f64) -> f64 {
    if k > n || !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    if k == n {
        return 1.0;
    }
    (0..=k).map(|j| ln_pmf(j, n, p).exp()).sum::<f64>().min(1.0)
}

/// The Clopper-Pearson ("exact") interval of level 1 - alpha for k of n: the p whose one-sided
/// tails at k are alpha / 2, by bisection. Its coverage is at least 1 - alpha for every p, and
/// it agrees with the exact tests: the lower bound exceeds p0 exactly when
/// `binomial_at_least(k, n, p0) < alpha / 2`. (NaN, NaN) for n = 0.
pub fn clopper_pearson(k: u64, n: u64, alpha: f64) -> (f64, f64) {
    if n == 0 || k > n {
        return (f64::NAN, f64::NAN);
    }
    let half = alpha / 2.0;
    // The tails are monotone in p: P(X >= k) rises with p, P(X <= k) falls.
    let bisect = |f: &dyn Fn(f64) -> bool| {
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if f(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let lower = if k == 0 {
        0.0
    } else {
        bisect(&|p| binomial_at_least(k, n, p) >= half)
    };
    let upper = if k == n {
        1.0
    } else {
        bisect(&|p| binomial_at_most(k, n, p) < half)
    };
    (lower, upper)
}

/// Wilson score interval for k of n at the normal quantile `z` (1.96 for 95 %): `(p_hat, lo,
/// hi)`. Why Wilson and not p +- z sqrt(p(1-p)/n): the normal interval collapses to zero width
/// at p = 0 or 1 and leaves [0, 1] for small n, exactly the regime of rare gaits and rare
/// escapes. With n = 0 everything is NaN (no information).
pub fn wilson(k: usize, n: usize, z: f64) -> (f64, f64, f64) {
    if n == 0 {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = z / denom * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    (p, (centre - half).max(0.0), (centre + half).min(1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ln_gamma_matches_factorials() {
        let mut f = 1.0f64;
        for n in 1..30u32 {
            f *= n as f64;
            assert!((ln_gamma(n as f64 + 1.0) - f.ln()).abs() < 1e-10, "{n}");
        }
        assert!((ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-12);
    }

    #[test]
    fn tails_match_hand_computed_values() {
        // Binomial(10, 0.5): P(X >= 8) = (45 + 10 + 1) / 1024.
        assert!((binomial_at_least(8, 10, 0.5) - 56.0 / 1024.0).abs() < 1e-12);
        assert!((binomial_at_most(2, 10, 0.5) - 56.0 / 1024.0).abs() < 1e-12);
        assert_eq!(binomial_at_least(0, 10, 0.3), 1.0);
        assert_eq!(binomial_at_most(10, 10, 0.3), 1.0);
        assert_eq!(binomial_at_least(1, 10, 0.0), 0.0);
        assert!(binomial_at_least(11, 10, 0.5).is_nan());
        // Tails of one n sum to 1 across a split.
        let s = binomial_at_least(400, 1000, 0.41) + binomial_at_most(399, 1000, 0.41);
        assert!((s - 1.0).abs() < 1e-10, "{s}");
    }

    #[test]
    fn clopper_pearson_matches_published_values() {
        // 0 of 10 at 95 %: [0, 1 - 0.025^(1/10)] = [0, 0.3085].
        let (lo, hi) = clopper_pearson(0, 10, 0.05);
        assert_eq!(lo, 0.0);
        assert!((hi - (1.0 - 0.025f64.powf(0.1))).abs() < 1e-9);
        // 5 of 10 at 95 %: [0.1871, 0.8129] (Clopper & Pearson's tables).
        let (lo, hi) = clopper_pearson(5, 10, 0.05);
        assert!((lo - 0.187_086).abs() < 1e-5 && (hi - 0.812_914).abs() < 1e-5);
        // Symmetry k <-> n - k.
        let (a, b) = clopper_pearson(3, 40, 0.05);
        let (c, d) = clopper_pearson(37, 40, 0.05);
        assert!((a - (1.0 - d)).abs() < 1e-9 && (b - (1.0 - c)).abs() < 1e-9);
    }

    #[test]
    fn clopper_pearson_covers_at_least_nominal() {
        // Exact coverage at p = 0.3, n = 50: the sum of P(X = k) over the k whose interval
        // holds p is at least 0.95.
        let (n, p) = (50u64, 0.3);
        let cover: f64 = (0..=n)
            .filter(|&k| {
                let (lo, hi) = clopper_pearson(k, n, 0.05);
                lo <= p && p <= hi
            })
            .map(|k| ln_pmf(k, n, p).exp())
            .sum();
        assert!(cover >= 0.95, "{cover}");
    }

    #[test]
    fn wilson_is_inside_the_unit_interval() {
        let (p, lo, hi) = wilson(0, 16, 1.959_963_984_540_054);
        assert_eq!(p, 0.0);
        assert_eq!(lo, 0.0);
        assert!((hi - 0.193_607_680_534_436_5).abs() < 1e-12);
        assert!(wilson(0, 0, 1.96).0.is_nan());
    }
}
