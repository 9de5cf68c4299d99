//! The family-wise correction: Holm's step-down procedure.
//!
//! It keeps the probability of one or more false rejections at most alpha under any dependence
//! between the statistics (several come from the same runs), like Bonferroni, and rejects at
//! least as often.

/// Holm-adjusted p-values (same order as `p`): reject statistic i at family-wise level alpha
/// iff `adjusted[i] <= alpha`. NaN p-values count as 1.
pub fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut idx: Vec<usize> = (0..m).collect();
    let val = |i: usize| if p[i].is_nan() { 1.0 } else { p[i] };
    idx.sort_by(|&a, &b| val(a).total_cmp(&val(b)).then(a.cmp(&b)));
    let mut out = vec![1.0; m];
    let mut running: f64 = 0.0;
    for (rank, &i) in idx.iter().enumerate() {
        let adj = ((m - rank) as f64 * val(i)).min(1.0);
        running = running.max(adj);
        out[i] = running;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holm_step_down() {
        // m = 4: sorted 0.01, 0.02, 0.03, 0.5 -> 0.04, 0.06, 0.06, 0.5.
        let a = holm(&[0.03, 0.01, 0.5, 0.02]);
        let want = [0.06, 0.04, 0.5, 0.06];
        for (x, w) in a.iter().zip(want) {
            assert!((x - w).abs() < 1e-12, "{a:?}");
        }
    }

    #[test]
    fn holm_counts_nan_as_one() {
        assert_eq!(holm(&[f64::NAN, 0.01]), vec![1.0, 0.02]);
    }
}
