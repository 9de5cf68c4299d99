//! Our tails and intervals against statrs 0.19 (an independent, widely used implementation),
//! over the ranges the claims, the design certificates and the baseline check use. statrs is a
//! dev-dependency only: every verdict is computed by this crate's own dependency-free functions,
//! and this test bounds how far they are from statrs's (`docs/dependencies.md`).
//!
//! Measured on 2026-12-24 (the bounds below leave a margin over these):
//! - `erfc`: worst relative error 1.07e-7 over x in [-6, 26] (the Numerical Recipes fit's
//!   documented 1.2e-7); `upper_tail` and `normal_p` are `erfc`.
//! - `normal_quantile`: worst 1.04e-7 in z for p in [1e-9, 1 - 1e-9], near the median (the
//!   `erfc` fit's error over the density); 8e-6 at p = 1e-12 or 1 - 1e-12, where `1 - P(Z > z)`
//!   cancels in f64 (the levels the claims and designs use are 1e-7 and above).
//! - binomial tails: worst relative error 2.4e-11 (n up to 10^4, every tail above 1e-280).
//! - Clopper-Pearson: worst absolute error 1.9e-12 against the Beta quantiles.
#![allow(clippy::unwrap_used)]

use linkbots_stats::{
    binomial_at_least, binomial_at_most, clopper_pearson, erfc, normal_p, normal_quantile,
    upper_tail,
};
use statrs::distribution::{Beta, Binomial, ContinuousCDF, DiscreteCDF, Normal};

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
    }
}

#[test]
fn normal_tails_are_within_the_fits_documented_error() {
    for i in -600..=2600 {
        let x = i as f64 * 0.01;
        let e = rel(erfc(x), statrs::function::erf::erfc(x));
        assert!(e < 1.2e-7, "erfc({x}): relative error {e:.3e}");
        let z = x * std::f64::consts::SQRT_2;
        let up = 0.5 * statrs::function::erf::erfc(x);
        let e = rel(upper_tail(z), up);
        assert!(e < 1.2e-7, "upper_tail({z}): relative error {e:.3e}");
        if x >= 0.0 {
            let e = rel(normal_p(z), 2.0 * up);
            assert!(e < 1.2e-7, "normal_p({z}): relative error {e:.3e}");
        }
    }
}

#[test]
fn normal_quantiles_match() {
    let n01 = Normal::new(0.0, 1.0).unwrap();
    let mut ps: Vec<f64> = (1..10_000).map(|i| i as f64 / 10_000.0).collect();
    for e in 2..=9 {
        ps.push(10f64.powi(-e));
        ps.push(1.0 - 10f64.powi(-e));
    }
    let mut worst = 0.0f64;
    for p in ps {
        let d = (normal_quantile(p) - n01.inverse_cdf(p)).abs();
        worst = worst.max(d);
        assert!(d < 2e-7, "normal_quantile({p:e}): off by {d:.3e}");
    }
    println!("normal_quantile: worst {worst:.3e}");
}

#[test]
fn binomial_tails_match() {
    for n in [1u64, 2, 5, 10, 20, 50, 100, 400, 1000, 4000, 10_000] {
        for p in [
            0.001, 0.01, 0.05, 0.1, 0.3, 0.5, 0.7, 0.9, 0.95, 0.99, 0.999,
        ] {
            let b = Binomial::new(p, n).unwrap();
            let step = (n / 50).max(1);
            for k in (0..=n).step_by(step as usize) {
                let at_most = b.cdf(k);
                if at_most > 1e-280 {
                    let e = rel(binomial_at_most(k, n, p), at_most);
                    assert!(
                        e < 1e-9,
                        "P(X <= {k}), n {n}, p {p}: relative error {e:.3e}"
                    );
                }
                let at_least = if k == 0 { 1.0 } else { b.sf(k - 1) };
                if at_least > 1e-280 {
                    let e = rel(binomial_at_least(k, n, p), at_least);
                    assert!(
                        e < 1e-9,
                        "P(X >= {k}), n {n}, p {p}: relative error {e:.3e}"
                    );
                }
            }
        }
    }
}

#[test]
fn clopper_pearson_matches_the_beta_quantiles() {
    for n in [1u64, 2, 5, 10, 30, 100, 1000, 10_000] {
        let step = (n / 40).max(1);
        for k in (0..=n).step_by(step as usize) {
            for alpha in [0.05, 0.01, 1e-4] {
                let (lo, hi) = clopper_pearson(k, n, alpha);
                let want_lo = if k == 0 {
                    0.0
                } else {
                    Beta::new(k as f64, (n - k + 1) as f64)
                        .unwrap()
                        .inverse_cdf(alpha / 2.0)
                };
                let want_hi = if k == n {
                    1.0
                } else {
                    Beta::new((k + 1) as f64, (n - k) as f64)
                        .unwrap()
                        .inverse_cdf(1.0 - alpha / 2.0)
                };
                let d = (lo - want_lo).abs().max((hi - want_hi).abs());
                assert!(d < 1e-10, "{k} of {n} at alpha {alpha}: off by {d:.3e}");
            }
        }
    }
}
