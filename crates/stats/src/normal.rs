//! The standard normal distribution: tails (from `erfc`) and quantiles.

/// Complementary error function (Numerical Recipes `erfcc`, Chebyshev fit, relative error
/// < 1.2e-7 everywhere): enough for p-values compared with thresholds of order 1e-3.
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

/// Two-sided p-value of a standard normal z.
pub fn normal_p(z: f64) -> f64 {
    if z.is_nan() {
        return f64::NAN;
    }
    erfc(z.abs() / std::f64::consts::SQRT_2).min(1.0)
}

/// Upper tail P(Z > z) of a standard normal: the one-sided p-value of a z statistic. NaN for a
/// NaN z; exact 0 and 1 at the infinities.
pub fn upper_tail(z: f64) -> f64 {
    if z.is_nan() {
        return f64::NAN;
    }
    (0.5 * erfc(z / std::f64::consts::SQRT_2)).clamp(0.0, 1.0)
}

/// The z with P(Z <= z) = `p`, for 0 < p < 1, by bisection on [`upper_tail`] (as accurate as
/// `erfc`, about 1e-7):
/// the few quantiles a report needs do not justify a rational approximation. NaN outside (0, 1).
pub fn normal_quantile(p: f64) -> f64 {
    if !(p > 0.0 && p < 1.0) {
        return f64::NAN;
    }
    let (mut lo, mut hi) = (-40.0f64, 40.0f64);
    while hi - lo > 1e-12 {
        let mid = 0.5 * (lo + hi);
        if 1.0 - upper_tail(mid) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_p_known_values() {
        assert!((normal_p(1.959_963_985) - 0.05).abs() < 1e-6);
        assert!((normal_p(-2.575_829_3) - 0.01).abs() < 1e-6);
        assert!((normal_p(0.0) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn upper_tail_and_quantile_invert_each_other() {
        assert!((upper_tail(1.644_853_627) - 0.05).abs() < 1e-7);
        assert!((upper_tail(-1.644_853_627) - 0.95).abs() < 1e-7);
        assert_eq!(upper_tail(f64::INFINITY), 0.0);
        assert_eq!(upper_tail(f64::NEG_INFINITY), 1.0);
        assert!(upper_tail(f64::NAN).is_nan());
        assert!((normal_quantile(0.975) - 1.959_963_985).abs() < 1e-6);
        assert!(normal_quantile(0.5).abs() < 1e-6);
        assert!(normal_quantile(1.0).is_nan());
    }
}
