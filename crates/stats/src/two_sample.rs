//! Two-sample tests: a difference of two means or of two proportions.
//!
//! - Probabilities (k of n runs): **Fisher's exact test**, two-sided (the p-value sums every
//!   table with the same margins that is at most as likely as the observed one). Being
//!   discrete, it is conservative: the false-alarm rate is at most the nominal one.
//! - Means over runs (speeds, MSD): a **two-sample z test**, z = (now - base) / sqrt(se_b^2 +
//!   se_n^2); the SEs are across independent runs and the samples have hundreds of runs, so the
//!   normal approximation holds (central limit theorem).

/// z of a difference of two means with independent standard errors; 0 when both SEs are 0 and
/// the means agree, infinite when they are 0 and the means differ.
pub fn z_means(m_base: f64, se_base: f64, m_now: f64, se_now: f64) -> f64 {
    let s = (se_base * se_base + se_now * se_now).sqrt();
    let d = m_now - m_base;
    if s > 0.0 {
        d / s
    } else if d == 0.0 {
        0.0
    } else {
        d.signum() * f64::INFINITY
    }
}

/// The pooled two-proportion z, shown in the table as "difference in standard errors" for a
/// probability (the test itself is Fisher's). 0 when the pooled probability is 0 or 1.
pub fn z_proportions(k1: u64, n1: u64, k2: u64, n2: u64) -> f64 {
    if n1 == 0 || n2 == 0 {
        return f64::NAN;
    }
    let (k1, n1, k2, n2) = (k1 as f64, n1 as f64, k2 as f64, n2 as f64);
    let p = (k1 + k2) / (n1 + n2);
    let s = (p * (1.0 - p) * (1.0 / n1 + 1.0 / n2)).sqrt();
    if s > 0.0 {
        (k2 / n2 - k1 / n1) / s
    } else {
        0.0
    }
}

/// Two-sided Fisher exact test of k1 of n1 against k2 of n2.
pub fn fisher_exact(k1: u64, n1: u64, k2: u64, n2: u64) -> f64 {
    if n1 == 0 || n2 == 0 || k1 > n1 || k2 > n2 {
        return f64::NAN;
    }
    let n = (n1 + n2) as usize;
    // ln k! for k = 0..=n by running sums: exact enough (n is a few thousand) and no ln-gamma.
    let mut lf = vec![0.0f64; n + 1];
    for k in 1..=n {
        lf[k] = lf[k - 1] + (k as f64).ln();
    }
    let c = |a: u64, b: u64| lf[a as usize] - lf[b as usize] - lf[(a - b) as usize];
    let col = k1 + k2;
    // P(x) of the hypergeometric: x successes in row 1 given the margins.
    let lp = |x: u64| c(n1, x) + c(n2, col - x) - c(n1 + n2, col);
    let lo = col.saturating_sub(n2);
    let hi = col.min(n1);
    let obs = lp(k1);
    // Tables as likely as the observed one within rounding count as "at most as likely".
    let tol = obs + 1e-7;
    let p: f64 = (lo..=hi).map(lp).filter(|&l| l <= tol).map(f64::exp).sum();
    p.min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fisher_matches_the_tea_tasting_table() {
        // Fisher's lady tasting tea: 3 of 4 against 1 of 4, two-sided p = 0.4857.
        assert!((fisher_exact(3, 4, 1, 4) - 0.485_714).abs() < 1e-5);
        // 10/10 against 0/10: p = 2 / C(20, 10) = 1.0825e-5.
        assert!((fisher_exact(10, 10, 0, 10) - 1.082_509e-5).abs() < 1e-9);
        assert!((fisher_exact(0, 100, 0, 100) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn z_helpers() {
        assert_eq!(z_means(1.0, 0.0, 1.0, 0.0), 0.0);
        assert!((z_means(0.0, 3.0, 5.0, 4.0) - 1.0).abs() < 1e-12);
        assert_eq!(z_proportions(0, 10, 0, 10), 0.0);
    }
}
