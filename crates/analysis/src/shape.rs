//! Shape modes of a chain: breathing and flapping amplitudes from an SVD of the bot positions in
//! the link-bot frame (faer).
//!
//! Frame: origin at the centre bot, x axis from the midpoint of its two neighbours to the centre
//! bot (the direction the V's vertex points), y axis 90 deg counter-clockwise. Why the
//! neighbours and not the end bots: an axis through the ends would turn with the arms, so a
//! sideways swing of both arms would look like a rigid rotation and vanish from the modes. In that frame a shape is the
//! vector `(x_0, y_0, ..., x_{n-1}, y_{n-1})`; subtracting the mean shape leaves the
//! fluctuations, one row per (run, frame). The right singular vectors of that matrix are the
//! shape modes (principal components) and `s_k / sqrt(rows)` the RMS amplitude of mode k (cm).
//! The mirror of the chain about its axis maps bot i to bot n-1-i and y to -y; a mode that the
//! mirror keeps (symmetry +1) opens and closes the V: **breathing**; one it flips (-1) swings
//! both arms to the same side: **flapping**. Breathing and flapping amplitudes are those of the
//! strongest mode of each symmetry; their errors are the SE across runs of each run's RMS
//! projection on the mode. Why an SVD and not the V angle alone: the angle sees only the centre
//! joint, the modes see how the whole arm bends, and they come ordered by variance.

use faer::Mat;

/// One shape mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Rank by variance (0 = largest).
    pub index: usize,
    /// RMS amplitude (cm).
    pub amplitude: f64,
    /// Fraction of the total shape variance.
    pub variance_fraction: f64,
    /// Mirror symmetry v . (M v): +1 breathing-like, -1 flapping-like.
    pub symmetry: f64,
    /// `"breathing"` or `"flapping"` (sign of `symmetry`).
    pub kind: &'static str,
    /// Mean over runs of each run's RMS projection on the mode (cm) and its SE.
    pub per_run: (f64, f64),
}

/// The result for one chain: modes by decreasing variance.
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeModes {
    /// Every mode (2n of them, the last three or so carry almost nothing: the frame fixes the
    /// centre bot and the axis).
    pub modes: Vec<Mode>,
    /// Rows (run-frames) used.
    pub rows: usize,
    /// Runs used.
    pub runs: usize,
}

impl ShapeModes {
    /// The strongest mode of the given kind.
    pub fn strongest(&self, kind: &str) -> Option<&Mode> {
        self.modes.iter().find(|m| m.kind == kind)
    }
}

/// Shape vector of one frame in the link-bot frame; `None` when degenerate or non-finite.
fn frame_shape(p: &[f64], n: usize) -> Option<Vec<f64>> {
    let c = n / 2;
    let (cx, cy) = (p[2 * c], p[2 * c + 1]);
    let mx = 0.5 * (p[2 * (c - 1)] + p[2 * (c + 1)]);
    let my = 0.5 * (p[2 * (c - 1) + 1] + p[2 * (c + 1) + 1]);
    let (ex, ey) = (cx - mx, cy - my);
    let len = (ex * ex + ey * ey).sqrt();
    if len.is_nan() || len <= 1e-9 || p.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let (ex, ey) = (ex / len, ey / len);
    let mut s = Vec::with_capacity(2 * n);
    for i in 0..n {
        let (dx, dy) = (p[2 * i] - cx, p[2 * i + 1] - cy);
        s.push(dx * ex + dy * ey);
        s.push(-dx * ey + dy * ex);
    }
    Some(s)
}

/// Shape modes from `pos` = `[runs, frames, n, 2]` positions (cm), skipping the first `skip`
/// frames of every run (the transient). `None` with fewer than two usable frames, n < 3, or an
/// SVD that does not converge.
pub fn shape_modes(
    pos: &[f64],
    runs: usize,
    frames: usize,
    n: usize,
    skip: usize,
) -> Option<ShapeModes> {
    if n < 3 || pos.len() != runs * frames * n * 2 {
        return None;
    }
    let dim = 2 * n;
    let mut rows: Vec<(usize, Vec<f64>)> = Vec::new();
    for r in 0..runs {
        for f in skip..frames {
            let base = (r * frames + f) * dim;
            if let Some(s) = frame_shape(&pos[base..base + dim], n) {
                rows.push((r, s));
            }
        }
    }
    let m = rows.len();
    if m < 2 {
        return None;
    }
    let mut mean = vec![0.0; dim];
    for (_, s) in &rows {
        for (a, b) in mean.iter_mut().zip(s) {
            *a += b / m as f64;
        }
    }
    let x = Mat::<f64>::from_fn(m, dim, |i, j| rows[i].1[j] - mean[j]);
    let svd = x.thin_svd().ok()?;
    let (s, v) = (svd.S().column_vector(), svd.V());
    let k = s.nrows();
    let total: f64 = (0..k).map(|i| s[i] * s[i]).sum();
    let used_runs: Vec<usize> = {
        let mut u: Vec<usize> = rows.iter().map(|r| r.0).collect();
        u.dedup();
        u
    };
    let mut modes = Vec::new();
    for j in 0..k {
        let col: Vec<f64> = (0..dim).map(|i| v[(i, j)]).collect();
        // Mirror: bot i <-> n-1-i, x kept, y negated.
        let sym: f64 = (0..n)
            .map(|i| {
                let m = n - 1 - i;
                col[2 * i] * col[2 * m] - col[2 * i + 1] * col[2 * m + 1]
            })
            .sum();
        let mut per = Vec::new();
        for &r in &used_runs {
            let (mut ss, mut cnt) = (0.0, 0usize);
            for (rr, srow) in rows.iter() {
                if *rr == r {
                    let c: f64 = (0..dim).map(|i| (srow[i] - mean[i]) * col[i]).sum();
                    ss += c * c;
                    cnt += 1;
                }
            }
            if cnt > 0 {
                per.push((ss / cnt as f64).sqrt());
            }
        }
        modes.push(Mode {
            index: j,
            amplitude: s[j] / (m as f64).sqrt(),
            variance_fraction: if total > 0.0 {
                s[j] * s[j] / total
            } else {
                f64::NAN
            },
            symmetry: sym,
            kind: if sym >= 0.0 { "breathing" } else { "flapping" },
            per_run: crate::stats::mean_se(&per),
        });
    }
    Some(ShapeModes {
        modes,
        rows: m,
        runs: used_runs.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A V of 7 bots pointing along +y placed at `(ox, oy)`: inner links at +-`half` rad from
    /// the backward axis; the outer links of both arms turned by `tilt` (a sideways swing).
    fn v_shape(half: f64, tilt: f64, ox: f64, oy: f64) -> Vec<f64> {
        let n = 7;
        let mut p = vec![0.0; 2 * n];
        p[6] = ox;
        p[7] = oy;
        for side in [-1i32, 1] {
            let (mut x, mut y) = (ox, oy);
            for k in 1..=3 {
                let ang = -std::f64::consts::FRAC_PI_2
                    + side as f64 * half
                    + if k > 1 { tilt } else { 0.0 };
                x += 1.6 * ang.cos();
                y += 1.6 * ang.sin();
                let i = (3 + side * k) as usize;
                p[2 * i] = x;
                p[2 * i + 1] = y;
            }
        }
        p
    }

    #[test]
    fn breathing_and_flapping_are_separated() {
        // Breathing of 0.2 rad and flapping of 0.05 rad at incommensurate frequencies.
        let frames = 400;
        let mut pos = Vec::new();
        for f in 0..frames {
            let t = f as f64 * 0.05;
            pos.extend(v_shape(
                0.8 + 0.2 * (2.1 * t).sin(),
                0.08 * (3.7 * t).sin(),
                t,
                -t,
            ));
        }
        let m = shape_modes(&pos, 1, frames, 7, 0).expect("modes");
        assert_eq!(m.modes[0].kind, "breathing", "{:?}", m.modes[0]);
        let b = m.strongest("breathing").expect("breathing").amplitude;
        let f = m.strongest("flapping").expect("flapping").amplitude;
        assert!(b > 3.0 * f && f > 0.05, "breathing {b} flapping {f}");
        assert!(shape_modes(&pos, 1, frames, 2, 0).is_none());
    }
}
