//! Small statistics: mean and standard error, Wilson score intervals, Kaplan-Meier survival.

/// z for a two-sided 95 % interval.
pub const Z95: f64 = 1.959_963_984_540_054;

/// Mean and standard error of the mean over the finite values of `v` (NaN values are skipped;
/// the SE is NaN with fewer than two values, the mean NaN with none).
pub fn mean_se(v: &[f64]) -> (f64, f64) {
    let f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    let n = f.len() as f64;
    if f.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let mean = f.iter().sum::<f64>() / n;
    if f.len() < 2 {
        return (mean, f64::NAN);
    }
    let var = f.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

/// Wilson score 95 % interval for `k` successes out of `n`: `(p_hat, lo, hi)`
/// ([`linkbots_stats::wilson`] at z = 1.96, the level of every table's `_lo`/`_hi` columns).
pub fn wilson(k: usize, n: usize) -> (f64, f64, f64) {
    linkbots_stats::wilson(k, n, Z95)
}

/// One step of a Kaplan-Meier curve: at `time`, `events` of the `at_risk` runs had the event
/// and `censored` left observation; `survival` is S(time) just after, `se` its Greenwood error.
#[derive(Debug, Clone, PartialEq)]
pub struct KmStep {
    /// Time of the step (s).
    pub time: f64,
    /// Runs still under observation just before `time`.
    pub at_risk: usize,
    /// Events at `time`.
    pub events: usize,
    /// Runs censored at `time` (counted at risk at this time, removed after).
    pub censored: usize,
    /// Survival S(t) just after `time`.
    pub survival: f64,
    /// Greenwood standard error of `survival`.
    pub se: f64,
}

/// Kaplan-Meier estimate from `(time, happened)` pairs: `happened = false` means the run was
/// observed until `time` without the event (censored: it never escaped within the run, or the
/// run failed then). Why not just the fraction of runs that escaped and the mean escape time of
/// those that did: that drops the censored runs and biases the times low; KM keeps them in the
/// risk set until they leave observation.
pub fn kaplan_meier(obs: &[(f64, bool)]) -> Vec<KmStep> {
    let mut o: Vec<(f64, bool)> = obs.iter().copied().filter(|o| o.0.is_finite()).collect();
    o.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut at_risk = o.len();
    let mut s = 1.0;
    let mut green = 0.0;
    let mut out = Vec::new();
    let mut i = 0;
    while i < o.len() {
        let t = o[i].0;
        let (mut d, mut c) = (0, 0);
        while i < o.len() && o[i].0 == t {
            if o[i].1 {
                d += 1
            } else {
                c += 1
            }
            i += 1;
        }
        if d > 0 {
            s *= 1.0 - d as f64 / at_risk as f64;
            if at_risk > d {
                green += d as f64 / (at_risk as f64 * (at_risk - d) as f64);
            }
        }
        out.push(KmStep {
            time: t,
            at_risk,
            events: d,
            censored: c,
            survival: s,
            se: s * green.sqrt(),
        });
        at_risk -= d + c;
    }
    out
}

/// The median time of a KM curve (first time S <= 0.5), or NaN when it never gets there.
pub fn km_median(km: &[KmStep]) -> f64 {
    km.iter()
        .find(|s| s.survival <= 0.5)
        .map_or(f64::NAN, |s| s.time)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_known_values() {
        // 0 of 10: [0, 0.2775]; 5 of 10: [0.2366, 0.7634] (standard tables).
        let (_, lo, hi) = wilson(0, 10);
        assert!(lo == 0.0 && (hi - 0.2775).abs() < 1e-3);
        let (p, lo, hi) = wilson(5, 10);
        assert!(p == 0.5 && (lo - 0.2366).abs() < 1e-3 && (hi - 0.7634).abs() < 1e-3);
        assert!(wilson(0, 0).0.is_nan());
    }

    #[test]
    fn kaplan_meier_textbook() {
        // Times 1, 2+, 3, 3, 4+ (+ = censored): S = 4/5 after 1, then 4/5 * (1 - 2/3) after 3.
        let km = kaplan_meier(&[
            (1.0, true),
            (2.0, false),
            (3.0, true),
            (3.0, true),
            (4.0, false),
        ]);
        assert_eq!(km.len(), 4);
        assert!((km[0].survival - 0.8).abs() < 1e-12);
        assert_eq!(km[2].at_risk, 3);
        assert!((km[2].survival - 0.8 / 3.0).abs() < 1e-12);
        assert_eq!(km_median(&km), 3.0);
        // No censoring: KM equals the empirical survival.
        let km = kaplan_meier(&[(1.0, true), (2.0, true)]);
        assert_eq!(km[1].survival, 0.0);
    }

    #[test]
    fn mean_se_skips_nan() {
        let (m, s) = mean_se(&[1.0, f64::NAN, 3.0]);
        assert_eq!(m, 2.0);
        assert!((s - 1.0).abs() < 1e-12);
    }
}
