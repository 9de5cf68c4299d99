//! Fitting the active Brownian MSD to a measured curve: D_t, D_r and v0 (calibration).
//!
//! The model `4 D_t t + v0^2 g(t; D_r)`, `g = 2/D_r^2 (D_r t + e^{-D_r t} - 1)`, is linear in
//! `(D_t, v0^2)` once D_r is fixed. So the fit is a one-dimensional search over log D_r (a grid,
//! then golden-section refinement) with a non-negative weighted linear least squares for the other
//! two at every trial D_r: no starting guess needed, and no local minimum of the two linear
//! parameters to get stuck in. Weights are 1/se^2 when the curve has standard errors, else
//! 1/msd^2 (relative errors), because log-spaced lags span decades and absolute residuals would
//! let the longest lags decide everything.

use crate::error::{Error, MsdProblem};
use crate::msd::abp_msd;

/// The fitted parameters and their standard errors (from the weighted Jacobian at the optimum,
/// scaled by the reduced chi-square; NaN when the curve does not determine them). For an
/// ensemble curve these errors are too small (see [`bootstrap_se`]); they are what a single
/// measured curve without its runs allows.
#[derive(Debug, Clone, PartialEq)]
pub struct AbpFit {
    /// Translational diffusion coefficient (cm^2/s).
    pub d_t: f64,
    /// Rotational diffusion coefficient (rad^2/s).
    pub d_r: f64,
    /// Self-propulsion speed (cm/s).
    pub v0: f64,
    /// Standard errors of `d_t`, `d_r`, `v0`.
    pub se: [f64; 3],
    /// Root mean square of the weighted residuals (relative residual when unweighted).
    pub rms: f64,
    /// Points used.
    pub points: usize,
}

/// Search range of D_r (rad^2/s): from a heading that barely turns in a 20 s run to one that
/// decorrelates in a millisecond.
const DR_MIN: f64 = 1e-3;
const DR_MAX: f64 = 1e3;

fn g(t: f64, d_r: f64) -> f64 {
    abp_msd(t, 0.0, d_r, 1.0)
}

/// Non-negative weighted least squares of `y ~ a * 4t + b * g(t)`: returns `(a, b, chi2)`.
fn linear(t: &[f64], y: &[f64], w: &[f64], d_r: f64) -> (f64, f64, f64) {
    let f1: Vec<f64> = t.iter().map(|t| 4.0 * t).collect();
    let f2: Vec<f64> = t.iter().map(|&t| g(t, d_r)).collect();
    let chi2 = |a: f64, b: f64| -> f64 {
        (0..t.len())
            .map(|i| w[i] * (y[i] - a * f1[i] - b * f2[i]).powi(2))
            .sum()
    };
    let dot = |u: &[f64], v: &[f64]| -> f64 { (0..t.len()).map(|i| w[i] * u[i] * v[i]).sum() };
    let (s11, s12, s22) = (dot(&f1, &f1), dot(&f1, &f2), dot(&f2, &f2));
    let (r1, r2) = (dot(&f1, y), dot(&f2, y));
    let det = s11 * s22 - s12 * s12;
    let mut best = (0.0, 0.0, chi2(0.0, 0.0));
    let mut consider = |a: f64, b: f64| {
        if a >= 0.0 && b >= 0.0 && a.is_finite() && b.is_finite() {
            let c = chi2(a, b);
            if c < best.2 {
                best = (a, b, c);
            }
        }
    };
    if det.abs() > 1e-300 {
        consider((r1 * s22 - r2 * s12) / det, (r2 * s11 - r1 * s12) / det);
    }
    if s11 > 0.0 {
        consider(r1 / s11, 0.0);
    }
    if s22 > 0.0 {
        consider(0.0, r2 / s22);
    }
    best
}

/// Fits the ABP MSD to `(lag s, msd cm^2, se)` points; `se` may be empty (relative weights).
/// Returns [`Error::FitPoints`] when fewer than three usable points remain.
pub fn fit_abp(lag: &[f64], msd: &[f64], se: &[f64]) -> Result<AbpFit, Error> {
    let mut t = Vec::new();
    let mut y = Vec::new();
    let mut w = Vec::new();
    for i in 0..lag.len().min(msd.len()) {
        let (l, m) = (lag[i], msd[i]);
        if !(l > 0.0 && l.is_finite() && m.is_finite() && m > 0.0) {
            continue;
        }
        let s = se
            .get(i)
            .copied()
            .filter(|s| *s > 0.0 && s.is_finite())
            .unwrap_or(m);
        t.push(l);
        y.push(m);
        w.push(1.0 / (s * s));
    }
    if t.len() < 3 {
        return Err(Error::FitPoints { got: t.len() });
    }
    let cost = |ln_dr: f64| linear(&t, &y, &w, ln_dr.exp()).2;
    let (lo, hi) = (DR_MIN.ln(), DR_MAX.ln());
    let steps = 240;
    let mut best = (lo, f64::INFINITY);
    for i in 0..=steps {
        let x = lo + (hi - lo) * i as f64 / steps as f64;
        let c = cost(x);
        if c < best.1 {
            best = (x, c);
        }
    }
    // Golden-section refinement in the grid cell either side of the best grid point.
    let h = (hi - lo) / steps as f64;
    let (mut a, mut b) = ((best.0 - h).max(lo), (best.0 + h).min(hi));
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - phi * (b - a), a + phi * (b - a));
    let (mut fc, mut fd) = (cost(c), cost(d));
    for _ in 0..80 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - phi * (b - a);
            fc = cost(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + phi * (b - a);
            fd = cost(d);
        }
    }
    let d_r = (0.5 * (a + b)).exp();
    let (d_t, v2, chi2) = linear(&t, &y, &w, d_r);
    let v0 = v2.sqrt();
    let n = t.len();
    let dof = n.saturating_sub(3).max(1) as f64;
    let se = param_errors(&t, &w, [d_t, d_r, v0], chi2 / dof);
    Ok(AbpFit {
        d_t,
        d_r,
        v0,
        se,
        rms: (chi2 / n as f64).sqrt(),
        points: n,
    })
}

/// Standard errors of `d_t`, `d_r`, `v0` by a bootstrap over runs: `resamples` times, draw as
/// many runs as there are, with replacement, average their MSD curves and fit that mean with the
/// same standard errors `se` as weights; the result is each parameter's standard deviation across
/// the resamples.
///
/// Why not the Jacobian errors of [`fit_abp`]: they treat the lags as independent points, but
/// every lag of an ensemble curve comes from the same runs, so neighbouring lags are strongly
/// correlated and those errors come out several times too small. Resampling whole runs keeps
/// that correlation. Deterministic for a given `seed` (each resample draws from its own
/// SplitMix64 stream, so the thread count does not matter). NaN with fewer than 2 runs or when
/// fewer than half the resamples can be fitted.
pub fn bootstrap_se(
    lag: &[f64],
    per_run: &[Vec<f64>],
    se: &[f64],
    resamples: usize,
    seed: u64,
) -> [f64; 3] {
    use rayon::prelude::*;
    let n = per_run.len();
    if n < 2 || resamples < 2 {
        return [f64::NAN; 3];
    }
    let fits: Vec<[f64; 3]> = (0..resamples as u64)
        .into_par_iter()
        .filter_map(|b| {
            let mut state = splitmix(seed ^ splitmix(b.wrapping_add(0x5EED)));
            let picks: Vec<Vec<f64>> = (0..n)
                .map(|_| {
                    state = splitmix(state);
                    per_run[(state % n as u64) as usize].clone()
                })
                .collect();
            let (mean, _) = crate::msd::mean_se_across(&picks, lag.len());
            fit_abp(lag, &mean, se).ok().map(|f| [f.d_t, f.d_r, f.v0])
        })
        .collect();
    if 2 * fits.len() < resamples {
        return [f64::NAN; 3];
    }
    [0, 1, 2].map(|k| {
        let v: Vec<f64> = fits.iter().map(|f| f[k]).collect();
        // mean_se gives sd / sqrt(m); the bootstrap error is the sd itself.
        crate::stats::mean_se(&v).1 * (v.len() as f64).sqrt()
    })
}

/// SplitMix64 finaliser: a cheap, well-mixed hash of a counter (bootstrap draws).
fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Standard errors from `s2 (J^T W J)^{-1}`, J by central differences.
fn param_errors(t: &[f64], w: &[f64], p: [f64; 3], s2: f64) -> [f64; 3] {
    let model = |q: [f64; 3], t: f64| abp_msd(t, q[0], q[1], q[2]);
    let mut jtj = [[0.0; 3]; 3];
    for (i, &ti) in t.iter().enumerate() {
        let mut row = [0.0; 3];
        for (k, r) in row.iter_mut().enumerate() {
            let h = (p[k].abs() * 1e-6).max(1e-9);
            let (mut up, mut dn) = (p, p);
            up[k] += h;
            dn[k] -= h;
            *r = (model(up, ti) - model(dn, ti)) / (2.0 * h);
        }
        for a in 0..3 {
            for b in 0..3 {
                jtj[a][b] += w[i] * row[a] * row[b];
            }
        }
    }
    match invert3(jtj) {
        Some(inv) => [0, 1, 2].map(|k| (inv[k][k] * s2).max(0.0).sqrt()),
        None => [f64::NAN; 3],
    }
}

fn invert3(m: [[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let c = |r: usize, s: usize| {
        let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
        let (s1, s2) = ((s + 1) % 3, (s + 2) % 3);
        m[r1][s1] * m[r2][s2] - m[r1][s2] * m[r2][s1]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    if !det.is_finite() || det.abs() < 1e-300 {
        return None;
    }
    let mut inv = [[0.0; 3]; 3];
    for (r, row) in inv.iter_mut().enumerate() {
        for (s, v) in row.iter_mut().enumerate() {
            *v = c(s, r) / det;
        }
    }
    Some(inv)
}

/// A measured MSD curve: lags (s), MSD values (cm^2) and standard errors (empty when none).
pub type MsdCurve = (Vec<f64>, Vec<f64>, Vec<f64>);

/// Reads a `(lag, msd[, se])` CSV: a header naming the columns (`lag`, `msd`, optional `se`, in
/// any order; other columns ignored) or no header (then columns 1, 2 and optional 3). `#` lines
/// and blank lines are skipped. Every error names the file and line.
pub fn read_msd_csv(path: &std::path::Path) -> Result<MsdCurve, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let mut cols: Option<(usize, usize, Option<usize>)> = None;
    let (mut lag, mut msd, mut se) = (Vec::new(), Vec::new(), Vec::new());
    for (i, line) in text.lines().enumerate() {
        let ln = i + 1;
        let bad = |problem: MsdProblem| Error::MsdLine {
            path: path.to_path_buf(),
            line: ln,
            problem,
        };
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line
            .split(',')
            .map(|f| f.trim().trim_matches('"'))
            .collect();
        if cols.is_none() {
            if fields.iter().all(|f| f.parse::<f64>().is_err()) {
                let find = |n: &str| fields.iter().position(|f| f.eq_ignore_ascii_case(n));
                let (Some(l), Some(m)) = (find("lag"), find("msd")) else {
                    return Err(bad(MsdProblem::Header(line.to_string())));
                };
                cols = Some((l, m, find("se")));
                continue;
            }
            cols = Some((0, 1, (fields.len() > 2).then_some(2)));
        }
        let Some((l, m, s)) = cols else { continue };
        let num = |k: usize, column: &'static str| -> Result<f64, Error> {
            let f = fields.get(k).ok_or_else(|| {
                bad(MsdProblem::Missing {
                    column,
                    fields: fields.len(),
                })
            })?;
            let v: f64 = f.parse().map_err(|_| {
                bad(MsdProblem::NotANumber {
                    column,
                    value: f.to_string(),
                })
            })?;
            if !v.is_finite() {
                return Err(bad(MsdProblem::NotFinite {
                    column,
                    value: f.to_string(),
                }));
            }
            Ok(v)
        };
        let lv = num(l, "lag")?;
        let mv = num(m, "msd")?;
        if lv < 0.0 || mv < 0.0 {
            return Err(bad(MsdProblem::Negative { lag: lv, msd: mv }));
        }
        lag.push(lv);
        msd.push(mv);
        if let Some(s) = s {
            se.push(num(s, "se")?);
        }
    }
    if lag.len() < 3 {
        return Err(Error::MsdRows {
            path: path.to_path_buf(),
            rows: lag.len(),
        });
    }
    Ok((lag, msd, se))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `runs` active Brownian tracks (v0 = 8 cm/s, D_r = 2 rad^2/s, D_t = 0.02 cm^2/s), Euler-
    /// Maruyama at the frame interval 0.01 s, `frames` frames, interleaved x, y.
    fn abp_tracks(runs: usize, frames: usize, seed: u64) -> Vec<Vec<f64>> {
        let dt: f64 = 0.01;
        let mut state = splitmix(seed);
        let mut normal = move || {
            state = splitmix(state);
            let u1 = ((state >> 11) as f64 + 1.0) / (1u64 << 53) as f64;
            state = splitmix(state);
            let u2 = (state >> 11) as f64 / (1u64 << 53) as f64;
            (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        };
        (0..runs)
            .map(|_| {
                let (mut x, mut y, mut phi) = (0.0, 0.0, 0.0_f64);
                let mut t = Vec::with_capacity(2 * frames);
                for _ in 0..frames {
                    t.extend([x, y]);
                    x += 8.0 * phi.cos() * dt + (2.0 * 0.02 * dt).sqrt() * normal();
                    y += 8.0 * phi.sin() * dt + (2.0 * 0.02 * dt).sqrt() * normal();
                    phi += (2.0 * 2.0 * dt).sqrt() * normal();
                }
                t
            })
            .collect()
    }

    /// The bootstrap errors match the scatter of the fitted values across independent
    /// ensembles (what an error bar promises); the Jacobian errors, which treat correlated lags
    /// as independent, fall far short of it, so this test tells the two apart.
    #[test]
    fn bootstrap_errors_match_the_scatter_across_ensembles() {
        let lags = crate::msd::log_lags(1, 1000, 30);
        let t: Vec<f64> = lags.iter().map(|&l| l as f64 * 0.01).collect();
        let (mut fits, mut boot, mut jac) = (Vec::new(), Vec::new(), Vec::new());
        for e in 0..24 {
            let per = crate::msd::per_track_msd(&abp_tracks(32, 2000, e), &lags);
            let (m, se) = crate::msd::mean_se_across(&per, lags.len());
            let f = fit_abp(&t, &m, &se).expect("fit");
            boot.push(bootstrap_se(&t, &per, &se, 100, e));
            jac.push(f.se);
            fits.push([f.d_t, f.d_r, f.v0]);
        }
        let median = |mut v: Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        for (k, name) in [(1, "D_r"), (2, "v0")] {
            let vals: Vec<f64> = fits.iter().map(|f| f[k]).collect();
            let sd = crate::stats::mean_se(&vals).1 * (vals.len() as f64).sqrt();
            let b = median(boot.iter().map(|e| e[k]).collect());
            let j = median(jac.iter().map(|e| e[k]).collect());
            eprintln!("{name}: scatter {sd:.4}, bootstrap {b:.4}, jacobian {j:.4}");
            assert!(
                (0.6..1.6).contains(&(b / sd)),
                "{name}: bootstrap SE {b} against scatter {sd}"
            );
            assert!(j < 0.5 * sd, "{name}: Jacobian SE {j} against scatter {sd}");
        }
        // Reproducible: the same seed gives the same errors.
        let per = crate::msd::per_track_msd(&abp_tracks(8, 500, 99), &lags[..20]);
        let (_, se) = crate::msd::mean_se_across(&per, 20);
        let a = bootstrap_se(&t[..20], &per, &se, 50, 7);
        assert_eq!(a, bootstrap_se(&t[..20], &per, &se, 50, 7));
    }

    #[test]
    fn fit_recovers_exact_abp_curve() {
        let lags = crate::msd::log_lags(1, 1000, 30);
        let t: Vec<f64> = lags.iter().map(|&l| l as f64 * 0.01).collect();
        let y: Vec<f64> = t.iter().map(|&t| abp_msd(t, 0.02, 2.0, 8.0)).collect();
        let f = fit_abp(&t, &y, &[]).expect("fit");
        assert!((f.d_t - 0.02).abs() < 1e-4, "{f:?}");
        assert!((f.d_r - 2.0).abs() < 1e-4, "{f:?}");
        assert!((f.v0 - 8.0).abs() < 1e-4, "{f:?}");
        assert!(fit_abp(&t[..2], &y[..2], &[]).is_err());
    }
}
