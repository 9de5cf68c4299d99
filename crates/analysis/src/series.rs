//! Per-run time series that figures and `linkbots inspect` draw, computed here so that a
//! picture shows the quantity the analysis means: the centre bot's windowed speed, its velocity
//! along a wall (smoothed as the gait classifier smooths), and the V angle at the centre bot
//! (the engine's own definition, `linkbots_sim::topology::v_angle`).

use crate::gait::moving_average;
use crate::point::{PointData, Wall};

/// Frames of run `r` before the first non-finite centre position of chain 0.
pub fn valid_frames(p: &PointData, r: usize) -> usize {
    (0..p.frames)
        .take_while(|&f| {
            let c = p.centre_at(r, f, 0);
            c[0].is_finite() && c[1].is_finite()
        })
        .count()
}

/// Speed (cm/s) of chain `chain`'s centre bot in run `r` over windows of `w` frames: the
/// displacement across each window over its duration, at the window's centre time. Windows
/// average the translational noise, which a frame-to-frame speed would measure instead.
pub fn windowed_speed(p: &PointData, r: usize, chain: usize, w: usize) -> (Vec<f64>, Vec<f64>) {
    let w = w.max(1);
    let n = valid_frames(p, r);
    let dt = p.frame_dt();
    (0..n.saturating_sub(w))
        .map(|f| {
            let a = p.centre_at(r, f, chain);
            let b = p.centre_at(r, f + w, chain);
            (
                p.time[f] + 0.5 * w as f64 * dt,
                (b[0] - a[0]).hypot(b[1] - a[1]) / (w as f64 * dt),
            )
        })
        .unzip()
}

/// Velocity (cm/s) of chain 0's centre bot along the first wall (its direction a -> b; +x when
/// the first wall is not straight) in run `r`: the position along the wall smoothed by a centred
/// moving average of `smooth` s ([`moving_average`], the gait classifier's), then a central
/// difference.
pub fn wall_velocity(p: &PointData, r: usize, smooth: f64) -> (Vec<f64>, Vec<f64>) {
    let (ux, uy) = match p.walls.first() {
        Some(Wall::Segment { a, b, .. }) => {
            let l = (b[0] - a[0]).hypot(b[1] - a[1]);
            ((b[0] - a[0]) / l, (b[1] - a[1]) / l)
        }
        _ => (1.0, 0.0),
    };
    let n = valid_frames(p, r);
    let dt = p.frame_dt();
    let s: Vec<f64> = (0..n)
        .map(|f| {
            let c = p.centre_at(r, f, 0);
            c[0] * ux + c[1] * uy
        })
        .collect();
    let sm = moving_average(&s, (smooth / dt / 2.0).round() as usize);
    (1..n.saturating_sub(1))
        .map(|i| (p.time[i], (sm[i + 1] - sm[i - 1]) / (2.0 * dt)))
        .unzip()
}

/// The V angle at the centre bot of a chain with bots at `pos` (deg); NaN for fewer than three
/// bots or a non-finite position.
pub fn v_angle_deg(pos: &[[f64; 2]]) -> f64 {
    if pos.len() < 3 || pos.iter().any(|q| !(q[0].is_finite() && q[1].is_finite())) {
        return f64::NAN;
    }
    linkbots_sim::topology::v_angle(pos).to_degrees()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::point::testing::point_with_centre;

    #[test]
    fn windowed_speed_of_a_steady_drift() {
        // 3 cm/s along x, frames every 0.1 s.
        let p = point_with_centre(
            0.1,
            &(0..50).map(|f| [0.3 * f as f64, 1.0]).collect::<Vec<_>>(),
        );
        let (t, v) = windowed_speed(&p, 0, 0, 5);
        assert_eq!(t.len(), 45);
        assert!((t[0] - 0.25).abs() < 1e-12);
        assert!(v.iter().all(|v| (v - 3.0).abs() < 1e-9), "{v:?}");
    }

    #[test]
    fn wall_velocity_is_signed_along_the_wall_and_stops_at_a_failure() {
        // Back along x at 2 cm/s, then a NaN frame ends the run.
        let mut track: Vec<[f64; 2]> = (0..40).map(|f| [-0.2 * f as f64, 0.0]).collect();
        track[30] = [f64::NAN, f64::NAN];
        let p = point_with_centre(0.1, &track);
        let (t, v) = wall_velocity(&p, 0, 0.5);
        assert_eq!(t.len(), 28);
        // Away from the shortened ends the moving average of a line is the line.
        assert!(v[5..20].iter().all(|v| (v + 2.0).abs() < 1e-9), "{v:?}");
    }

    #[test]
    fn v_angle_is_the_engines_in_degrees() {
        let right = [[-1.0, -1.0], [0.0, 0.0], [1.0, -1.0]];
        assert!((v_angle_deg(&right) - 90.0).abs() < 1e-12);
        let straight = [[-2.0, 0.0], [-1.0, 0.0], [0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
        assert!((v_angle_deg(&straight) - 180.0).abs() < 1e-12);
        assert!(v_angle_deg(&right[..2]).is_nan());
        assert!(v_angle_deg(&[[0.0, 0.0], [f64::NAN, 0.0], [1.0, 0.0]]).is_nan());
    }
}
