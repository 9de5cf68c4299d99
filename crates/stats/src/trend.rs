//! Monotone trends: the Jonckheere-Terpstra test over ordered groups of run-level values, and
//! the slope of a weighted least-squares line through point-level estimates.

use crate::normal::upper_tail;

/// The Jonckheere-Terpstra statistic of groups in their order, with its null mean and
/// tie-corrected variance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jonckheere {
    /// J = sum over group pairs i < j of #(x_i < x_j) + #(x_i = x_j) / 2.
    pub j: f64,
    /// E[J] under no trend.
    pub mean: f64,
    /// Var[J] under no trend, corrected for ties (Hollander and Wolfe, eq. 6.19).
    pub var: f64,
    /// z = (J - mean) / sqrt(var): positive for values that rise along the groups; NaN when
    /// the variance is 0 (every value tied, or fewer than two non-empty groups).
    pub z: f64,
}

impl Jonckheere {
    /// One-sided p-value of a rising trend (`increasing`) or a falling one; NaN counts as 1.
    pub fn p(&self, increasing: bool) -> f64 {
        let z = if increasing { self.z } else { -self.z };
        if z.is_nan() { 1.0 } else { upper_tail(z) }
    }
}

/// Jonckheere-Terpstra test of groups ordered by the swept parameter (NaN values dropped).
/// Why this test: it asks exactly "do values tend to rise from each group to the later ones",
/// with no model of how (a step, a saturation, a line), and it works for 0/1 outcomes (a
/// probability's trend, with its many ties) and for speeds alike. O(N log N) by sorting.
pub fn jonckheere(groups: &[Vec<f64>]) -> Jonckheere {
    let groups: Vec<Vec<f64>> = groups
        .iter()
        .map(|g| {
            let mut v: Vec<f64> = g.iter().copied().filter(|x| !x.is_nan()).collect();
            v.sort_by(f64::total_cmp);
            v
        })
        .collect();
    let mut j = 0.0;
    for (a, ga) in groups.iter().enumerate() {
        for gb in &groups[a + 1..] {
            for &x in ga {
                // In the sorted gb: values > x count 1, values == x count 1/2.
                let below_or_eq = gb.partition_point(|&y| y <= x);
                let below = gb.partition_point(|&y| y < x);
                j += (gb.len() - below_or_eq) as f64 + 0.5 * (below_or_eq - below) as f64;
            }
        }
    }
    let sizes: Vec<f64> = groups.iter().map(|g| g.len() as f64).collect();
    let n: f64 = sizes.iter().sum();
    let mut all: Vec<f64> = groups.iter().flatten().copied().collect();
    all.sort_by(f64::total_cmp);
    let mut ties = Vec::new();
    let mut i = 0;
    while i < all.len() {
        let k = all[i..].partition_point(|&y| y <= all[i]);
        ties.push(k as f64);
        i += k;
    }
    let s = |v: &[f64], f: &dyn Fn(f64) -> f64| v.iter().map(|&x| f(x)).sum::<f64>();
    let mean = (n * n - s(&sizes, &|x| x * x)) / 4.0;
    let a = |x: f64| x * (x - 1.0) * (2.0 * x + 5.0);
    let b = |x: f64| x * (x - 1.0) * (x - 2.0);
    let c = |x: f64| x * (x - 1.0);
    let mut var = (a(n) - s(&sizes, &a) - s(&ties, &a)) / 72.0;
    if n > 2.0 {
        var += s(&sizes, &b) * s(&ties, &b) / (36.0 * n * (n - 1.0) * (n - 2.0));
    }
    if n > 1.0 {
        var += s(&sizes, &c) * s(&ties, &c) / (8.0 * n * (n - 1.0));
    }
    let z = if var > 1e-12 {
        (j - mean) / var.sqrt()
    } else {
        f64::NAN
    };
    Jonckheere { j, mean, var, z }
}

/// Slope of the weighted least-squares line through `(x, y)` with weights 1 / se^2, and its
/// standard error: for a trend in estimates that come only as a point-level mean with its SE
/// (a shape mode's amplitude). The SE is 1 / sqrt(sum w (x - x_w)^2), scaled by the Birge ratio
/// sqrt(chi^2 / (k - 2)) when that exceeds 1: a response that is not a line (or SEs that are
/// too small) widens the slope's error instead of making any wiggle significant. Points with a
/// non-finite or zero SE are dropped; (NaN, NaN) with fewer than two distinct x left.
pub fn weighted_slope(x: &[f64], y: &[f64], se: &[f64]) -> (f64, f64) {
    let pts: Vec<(f64, f64, f64)> = x
        .iter()
        .zip(y)
        .zip(se)
        .filter(|((x, y), s)| x.is_finite() && y.is_finite() && s.is_finite() && **s > 0.0)
        .map(|((&x, &y), &s)| (x, y, 1.0 / (s * s)))
        .collect();
    let sw: f64 = pts.iter().map(|p| p.2).sum();
    if pts.len() < 2 || sw <= 0.0 {
        return (f64::NAN, f64::NAN);
    }
    let xm = pts.iter().map(|p| p.2 * p.0).sum::<f64>() / sw;
    let ym = pts.iter().map(|p| p.2 * p.1).sum::<f64>() / sw;
    let sxx: f64 = pts.iter().map(|p| p.2 * (p.0 - xm).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| p.2 * (p.0 - xm) * (p.1 - ym)).sum();
    if sxx <= 0.0 {
        return (f64::NAN, f64::NAN);
    }
    let b = sxy / sxx;
    let chi2: f64 = pts
        .iter()
        .map(|p| p.2 * (p.1 - ym - b * (p.0 - xm)).powi(2))
        .sum();
    let dof = pts.len() as f64 - 2.0;
    let birge = if dof > 0.0 {
        (chi2 / dof).max(1.0).sqrt()
    } else {
        1.0
    };
    (b, birge / sxx.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jonckheere_counts_pairs_and_ties() {
        // Groups [1, 2], [2, 3]: pairs (1,2) 1, (1,3) 1, (2,2) 1/2, (2,3) 1 -> J = 3.5.
        let t = jonckheere(&[vec![1.0, 2.0], vec![2.0, 3.0]]);
        assert!((t.j - 3.5).abs() < 1e-12);
        assert!((t.mean - 2.0).abs() < 1e-12);
        assert!(t.z > 0.0);
    }

    #[test]
    fn jonckheere_without_ties_matches_the_textbook_variance() {
        // No ties: Var = (N^2 (2N + 3) - sum n_i^2 (2 n_i + 3)) / 72.
        let g = vec![
            vec![1.0, 4.0, 7.0],
            vec![2.0, 5.0, 8.0],
            vec![3.0, 6.0, 9.0],
        ];
        let t = jonckheere(&g);
        let want = (81.0 * 21.0 - 3.0 * 9.0 * 9.0) / 72.0;
        assert!((t.var - want).abs() < 1e-9, "{} {want}", t.var);
        // Mann-Whitney as the two-group case: U = 9 for fully separated groups of 3.
        let t = jonckheere(&[vec![1.0, 2.0, 3.0], vec![4.0, 5.0, 6.0]]);
        assert!((t.j - 9.0).abs() < 1e-12);
    }

    #[test]
    fn jonckheere_sees_a_trend_in_binary_outcomes() {
        // 0/1 outcomes with rising rates 0.2, 0.5, 0.8 over 100 runs each.
        let g: Vec<Vec<f64>> = [20, 50, 80]
            .iter()
            .map(|&k| (0..100).map(|i| if i < k { 1.0 } else { 0.0 }).collect())
            .collect();
        let t = jonckheere(&g);
        assert!(t.z > 8.0, "{t:?}");
        assert!(t.p(true) < 1e-10 && t.p(false) > 0.999_999);
        // All tied: no information.
        let t = jonckheere(&[vec![1.0; 5], vec![1.0; 5]]);
        assert!(t.z.is_nan() && t.p(true) == 1.0);
    }

    #[test]
    fn weighted_slope_recovers_a_line() {
        let x = [1.0, 2.0, 3.0, 4.0];
        let y = [3.0, 5.0, 7.0, 9.0];
        let (b, se) = weighted_slope(&x, &y, &[0.1; 4]);
        assert!((b - 2.0).abs() < 1e-12);
        // sum w (x - xm)^2 = 100 * 5.
        assert!((se - 1.0 / 500f64.sqrt()).abs() < 1e-12);
        assert!(weighted_slope(&[1.0], &[1.0], &[1.0]).0.is_nan());
        // A zig-zag with tiny SEs: the misfit, not the SEs, sets the slope's error.
        let (b, se) = weighted_slope(&x, &[1.0, 3.0, 1.0, 3.0], &[1e-6; 4]);
        assert!((b - 0.4).abs() < 1e-9 && se > 0.3, "{b} {se}");
    }
}
