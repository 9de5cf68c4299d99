//! Caption wording shared by the figures: numbers, degrees and the ensemble-size sentence.

use linkbots_report::Axis;

/// Below this many runs per point a probability figure cannot resolve differences between
/// conditions (a Wilson interval at p = 0.5 is about +-0.2 wide at 16 runs), and the caption
/// says so rather than letting a reader see a trend in noise.
pub(crate) const FEW_RUNS: usize = 100;

pub(crate) fn cm(name: &str) -> Axis {
    Axis::new(name, "cm")
}

pub(crate) fn prob_axis() -> Axis {
    Axis::dimensionless("probability")
}

/// The caption sentence about the ensemble size, with a warning when it is too small to show a
/// trend between conditions.
pub(crate) fn size_note(runs: usize, points: usize, trend: bool) -> String {
    let mut s = format!("Ensemble: {runs} run(s) per point, {points} point(s).");
    if trend && runs < FEW_RUNS {
        s.push_str(&format!(
            " With only {runs} runs per point (quick profile) the 95 % intervals are about \
             ±{:.2} wide at p = 0.5: differences between conditions smaller than the whiskers \
             are not resolved; the `paper` profile (1000 runs) is needed for trends.",
            1.96 * (0.25 / runs.max(1) as f64).sqrt()
        ));
    }
    s
}

pub(crate) fn deg(v: f64) -> String {
    format!("{}°", fmt_num(v))
}

pub(crate) fn fmt_num(v: f64) -> String {
    let r = (v * 100.0).round() / 100.0;
    if (r - r.round()).abs() < 1e-9 {
        format!("{}", r.round() as i64)
    } else {
        format!("{r}")
    }
}
