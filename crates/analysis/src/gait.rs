//! Gaits at a straight wall: translation, oscillation or stationary, from the centre bot's
//! position along the wall after a transient.
//!
//! Algorithm (every threshold is a field of [`GaitParams`]; defaults in `docs/analysis.md`):
//! 1. Keep frames from `max(transient, first wall touch)` to the end of the valid frames; fewer
//!    than `min_window` seconds left means [`Gait::Unclassified`].
//! 2. Smooth the along-wall coordinate x(t) with a centred moving average of `smooth` seconds
//!    (removes the bot-scale jitter of translational noise and sterics) and differentiate: v(t).
//! 3. Count reversals with hysteresis: the sign of v flips only when v crosses from above
//!    `+reversal_speed` to below `-reversal_speed` (or back), so noise around zero never counts.
//!    Oscillation period = 2 x mean time between reversals; amplitude = half the mean distance
//!    travelled between consecutive reversals.
//! 4. Stationary if the smoothed x stays within a band `stationary_range` wide over the whole
//!    window, whatever its reversals: the class words' "stays at the wall within a few cm along
//!    it" (a chain wandering 2-5 cm with hysteresis turns is not oscillating; `docs/analysis.md`,
//!    "The stationary band").
//! 5. Oscillation if reversals >= `min_reversals`, amplitude >= `min_amplitude`, and the
//!    oscillation is periodic rather than a few turns: it persists to the end of the window (the
//!    time after the last reversal is at most `persist_factor` times the longest time between
//!    reversals, so a chain that turns twice and then stops is not oscillating) and goes back
//!    and forth (the net drift is at most `max_drift_fraction` of the distance travelled, so a
//!    chain creeping one way with small steps back is not oscillating); otherwise translation
//!    if the net drift speed |x_end - x_start| / window >= `translation_speed`; otherwise
//!    stationary.
//!
//! Why oscillation is tested first: an oscillating run that stops at a turning point has a net
//! drift of up to twice its amplitude over the window, which a drift test alone would call
//! translation; a translating run practically never shows two large hysteresis reversals.

/// Centred moving average over `2 half + 1` samples, shortened at the ends (the gait
/// classifier's smoothing; `linkbots inspect` shows the same signal).
pub fn moving_average(xs: &[f64], half: usize) -> Vec<f64> {
    (0..xs.len())
        .map(|i| {
            let a = i.saturating_sub(half);
            let b = (i + half + 1).min(xs.len());
            xs[a..b].iter().sum::<f64>() / (b - a) as f64
        })
        .collect()
}

/// Thresholds of the gait classifier (see the module docs for how each is used).
#[derive(Debug, Clone, PartialEq)]
pub struct GaitParams {
    /// Seconds discarded at the start of every run (approach and first contact), s.
    pub transient: f64,
    /// Shortest analysis window that is classified, s.
    pub min_window: f64,
    /// Moving-average window applied to the along-wall position, s.
    pub smooth: f64,
    /// Hysteresis speed for a reversal of the along-wall velocity, cm/s.
    pub reversal_speed: f64,
    /// Reversals needed for an oscillation.
    pub min_reversals: usize,
    /// Smallest oscillation amplitude (half the distance between turning points), cm.
    pub min_amplitude: f64,
    /// Net drift speed from which a run is a translation, cm/s.
    pub translation_speed: f64,
    /// Longest quiet stretch after the last reversal, in units of the longest time between
    /// reversals, for an oscillation.
    pub persist_factor: f64,
    /// Largest net drift of an oscillation, as a fraction of the distance travelled.
    pub max_drift_fraction: f64,
    /// Width of the band along the wall within which a chain that never leaves it is
    /// stationary, cm.
    pub stationary_range: f64,
}

impl Default for GaitParams {
    fn default() -> Self {
        GaitParams {
            transient: 2.0,
            min_window: 4.0,
            smooth: 0.5,
            reversal_speed: 1.0,
            min_reversals: 2,
            min_amplitude: 1.0,
            translation_speed: 0.2,
            persist_factor: 2.0,
            max_drift_fraction: 0.5,
            stationary_range: 5.0,
        }
    }
}

/// The class of one run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gait {
    /// Steady motion along the wall in one direction.
    Translation,
    /// Back and forth along the wall.
    Oscillation,
    /// Neither: stuck at the wall.
    Stationary,
    /// Not classified: the run failed, never touched the wall, or left too short a window.
    Unclassified,
}

impl Gait {
    /// Name used in tables.
    pub fn name(self) -> &'static str {
        match self {
            Gait::Translation => "translation",
            Gait::Oscillation => "oscillation",
            Gait::Stationary => "stationary",
            Gait::Unclassified => "unclassified",
        }
    }
}

/// What the classifier measured on one run.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitResult {
    /// The class.
    pub gait: Gait,
    /// Net drift speed along the wall over the window, signed (cm/s).
    pub drift_speed: f64,
    /// Mean |v| of the smoothed along-wall velocity (cm/s).
    pub mean_speed: f64,
    /// Hysteresis reversals counted.
    pub reversals: usize,
    /// Oscillation period (s), NaN with fewer than two reversals.
    pub period: f64,
    /// Oscillation amplitude (cm), NaN with fewer than two reversals.
    pub amplitude: f64,
    /// Length of the analysed window (s).
    pub window: f64,
    /// Width of the band the smoothed x stayed in over the window (max - min), cm.
    pub range: f64,
}

impl GaitResult {
    fn unclassified() -> Self {
        GaitResult {
            gait: Gait::Unclassified,
            drift_speed: f64::NAN,
            mean_speed: f64::NAN,
            reversals: 0,
            period: f64::NAN,
            amplitude: f64::NAN,
            window: 0.0,
            range: f64::NAN,
        }
    }
}

/// Classifies the along-wall coordinate `x` (cm) sampled every `frame_dt` seconds from t = 0,
/// considering only samples at or after `start` seconds (the caller passes the later of the
/// transient and the first touch). Non-finite samples end the series (a failed run).
pub fn classify(x: &[f64], frame_dt: f64, start: f64, p: &GaitParams) -> GaitResult {
    if frame_dt.is_nan() || frame_dt <= 0.0 {
        return GaitResult::unclassified();
    }
    let valid = x.iter().position(|v| !v.is_finite()).unwrap_or(x.len());
    let first = (start.max(0.0) / frame_dt).ceil() as usize;
    if first >= valid {
        return GaitResult::unclassified();
    }
    let xs = &x[first..valid];
    let window = (xs.len().saturating_sub(1)) as f64 * frame_dt;
    if window < p.min_window || xs.len() < 3 {
        return GaitResult {
            window,
            ..GaitResult::unclassified()
        };
    }
    let sm = moving_average(xs, (p.smooth / frame_dt / 2.0).round() as usize);
    let v: Vec<f64> = sm.windows(2).map(|w| (w[1] - w[0]) / frame_dt).collect();
    let mean_speed = v.iter().map(|v| v.abs()).sum::<f64>() / v.len() as f64;
    let drift = (sm[sm.len() - 1] - sm[0]) / window;
    let mut state = 0i8;
    let mut rev: Vec<(f64, f64)> = Vec::new();
    for (i, &vi) in v.iter().enumerate() {
        let s = if vi > p.reversal_speed {
            1
        } else if vi < -p.reversal_speed {
            -1
        } else {
            0
        };
        if s != 0 {
            if state != 0 && s != state {
                // The turning point itself: the extreme of the smoothed track since the last
                // reversal (the threshold crossing comes a little after the turn).
                let from = rev
                    .last()
                    .map_or(0, |r: &(f64, f64)| (r.0 / frame_dt) as usize);
                let seg = &sm[from.min(i)..=i];
                let (k, xv) = seg.iter().enumerate().fold((0, seg[0]), |acc, (k, &xv)| {
                    let better = if state > 0 { xv > acc.1 } else { xv < acc.1 };
                    if better { (k, xv) } else { acc }
                });
                rev.push(((from.min(i) + k) as f64 * frame_dt, xv));
            }
            state = s;
        }
    }
    let (period, amplitude) = if rev.len() >= 2 {
        let n = (rev.len() - 1) as f64;
        let dt: f64 = rev.windows(2).map(|w| w[1].0 - w[0].0).sum::<f64>() / n;
        let dx: f64 = rev.windows(2).map(|w| (w[1].1 - w[0].1).abs()).sum::<f64>() / n;
        (2.0 * dt, dx / 2.0)
    } else {
        (f64::NAN, f64::NAN)
    };
    let travel: f64 = sm.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
    let periodic = rev.len() >= 2 && {
        let longest = rev
            .windows(2)
            .map(|w| w[1].0 - w[0].0)
            .chain(std::iter::once(rev[0].0))
            .fold(0.0, f64::max);
        let quiet = window - rev[rev.len() - 1].0;
        quiet <= p.persist_factor * longest
            && (sm[sm.len() - 1] - sm[0]).abs() <= p.max_drift_fraction * travel
    };
    let range = sm.iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v))
        - sm.iter().fold(f64::INFINITY, |m, &v| m.min(v));
    let gait = if range < p.stationary_range {
        Gait::Stationary
    } else if rev.len() >= p.min_reversals && amplitude >= p.min_amplitude && periodic {
        Gait::Oscillation
    } else if drift.abs() >= p.translation_speed {
        Gait::Translation
    } else {
        Gait::Stationary
    };
    GaitResult {
        gait,
        drift_speed: drift,
        mean_speed,
        reversals: rev.len(),
        period,
        amplitude,
        window,
        range,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn noise(n: usize, seed: u64, amp: f64) -> Vec<f64> {
        let mut s = seed | 1;
        (0..n)
            .map(|_| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                amp * ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
            })
            .collect()
    }

    const DT: f64 = 0.1;
    const N: usize = 201;

    #[test]
    fn translation_is_recognised() {
        let nz = noise(N, 3, 0.3);
        let x: Vec<f64> = (0..N).map(|i| -2.5 * i as f64 * DT + nz[i]).collect();
        let r = classify(&x, DT, 2.0, &GaitParams::default());
        assert_eq!(r.gait, Gait::Translation, "{r:?}");
        assert!((r.drift_speed + 2.5).abs() < 0.1);
    }

    #[test]
    fn oscillation_period_and_amplitude() {
        let nz = noise(N, 5, 0.3);
        let x: Vec<f64> = (0..N)
            .map(|i| 5.0 * (2.0 * std::f64::consts::PI * i as f64 * DT / 6.0).sin() + nz[i])
            .collect();
        let r = classify(&x, DT, 2.0, &GaitParams::default());
        assert_eq!(r.gait, Gait::Oscillation, "{r:?}");
        assert!((r.period - 6.0).abs() < 0.5, "{r:?}");
        assert!((r.amplitude - 5.0).abs() < 0.7, "{r:?}");
    }

    #[test]
    fn stationary_and_noise_are_stationary() {
        let x = vec![3.0; N];
        assert_eq!(
            classify(&x, DT, 2.0, &GaitParams::default()).gait,
            Gait::Stationary
        );
        // White jitter of +-0.5 cm and a diffusive walk with D = 0.02 cm^2/s (the bot's own
        // translational noise): neither may come out as a gait.
        for seed in 1..20 {
            let x = noise(N, seed, 1.0);
            let r = classify(&x, DT, 2.0, &GaitParams::default());
            assert_eq!(r.gait, Gait::Stationary, "seed {seed}: {r:?}");
            let steps = noise(N, seed + 100, (2.0 * 0.02 * DT * 12.0f64).sqrt() * 2.0);
            let walk: Vec<f64> = steps
                .iter()
                .scan(0.0, |s, d| {
                    *s += d;
                    Some(*s)
                })
                .collect();
            let r = classify(&walk, DT, 2.0, &GaitParams::default());
            assert_eq!(r.gait, Gait::Stationary, "walk seed {seed}: {r:?}");
        }
    }

    /// A chain that swings with turning points 3 cm apart inside a 4 cm band turns by the
    /// reversal rule but never leaves "a few cm": stationary. The same swing 3 x larger (a 9 cm
    /// band) is an oscillation, so the band decides, not the turns.
    #[test]
    fn a_swing_inside_the_stationary_band_is_stationary() {
        let swing = |a: f64| -> Vec<f64> {
            (0..601)
                .map(|i| a * (2.0 * std::f64::consts::PI * i as f64 * DT / 8.0).sin())
                .collect()
        };
        let p = GaitParams::default();
        let small = classify(&swing(2.0), DT, 2.0, &p);
        assert!(
            small.reversals >= 2 && small.amplitude >= p.min_amplitude,
            "{small:?}"
        );
        assert!((small.range - 4.0).abs() < 0.3, "{small:?}");
        assert_eq!(small.gait, Gait::Stationary, "{small:?}");
        let large = classify(&swing(4.5), DT, 2.0, &p);
        assert_eq!(large.gait, Gait::Oscillation, "{large:?}");
        let off = GaitParams {
            stationary_range: 0.0,
            ..p
        };
        assert_eq!(classify(&swing(2.0), DT, 2.0, &off).gait, Gait::Oscillation);
    }

    #[test]
    fn short_or_failed_runs_are_unclassified() {
        let x = vec![0.0; 30];
        assert_eq!(
            classify(&x, DT, 2.0, &GaitParams::default()).gait,
            Gait::Unclassified
        );
        let mut x = vec![0.0; N];
        x[40] = f64::NAN;
        assert_eq!(
            classify(&x, DT, 2.0, &GaitParams::default()).gait,
            Gait::Unclassified
        );
    }
}
