//! The crest clamp: every heading held inside the crest windows of its links, at the bar angles
//! of the current positions (a kernel that moves the state: it writes headings).

use crate::math::{atan2, wrap_half_closed};
use crate::plan::Plan;
use crate::rng::LANES;
use crate::state::{Lane, State};
use std::f64::consts::PI;

/// Bar angle of every link at the current positions.
#[inline(always)]
pub(crate) fn bar_angles(plan: &Plan, s: &State, psi: &mut [Lane]) {
    for (k, link) in plan.topo.links.iter().enumerate() {
        let (i, j) = (link.inner, link.outer);
        let mut p = [0.0; LANES];
        for l in 0..LANES {
            p[l] = atan2(s.y[j][l] - s.y[i][l], s.x[j][l] - s.x[i][l]);
        }
        psi[k] = p;
    }
}

/// Clamps `phi` into the allowed headings of one or two windows; returns the clamped heading.
///
/// A window is the set of crest axes within `w/2` of its centre `c`, modulo pi (a crest fits
/// its notch either way round). With two windows the allowed set is their intersection and the
/// heading moves to its nearest point (a projection), by the smallest axis rotation, so a bot
/// never flips to face backwards. When the intersection is empty (a joint past its notch limit)
/// the target is the midpoint of the gap between the windows, which is continuous with the single
/// point left at g = 0. A window of width pi or more admits every heading. Written with selects
/// and non-short-circuit `&`/`|` only, so a loop over lanes vectorises.
#[inline(always)]
pub(crate) fn clamp_heading(phi: f64, ca: f64, wa: f64, second: Option<(f64, f64)>) -> f64 {
    let (ha, a) = (0.5 * wa, wrap_half_closed(phi - ca));
    let full_a = wa >= PI;
    let Some((cb, wb)) = second else {
        let inside = full_a | (a.abs() <= ha);
        let edge = if a > 0.0 { ha } else { -ha };
        let target = if inside { a } else { edge };
        return phi + wrap_half_closed(target - a);
    };
    let (hb, delta) = (0.5 * wb, wrap_half_closed(cb - ca));
    let full_b = wb >= PI;
    let in_a = |x: f64| full_a | (x.abs() <= ha);
    let in_b = |x: f64| full_b | (wrap_half_closed(x - delta).abs() <= hb);
    // Candidate nearest points: the window edges that lie in the other window. The 1e-12 nudge
    // toward the other window's centre keeps an edge that lies exactly on the other window's
    // edge (g = 0).
    let shrink = 1.0 - 1e-12;
    let c1 = (ha, !full_a & in_b(ha * shrink + delta * 1e-12));
    let c2 = (-ha, !full_a & in_b(-ha * shrink + delta * 1e-12));
    let c3 = (
        delta + hb,
        !full_b & in_a(wrap_half_closed(delta + hb) * shrink),
    );
    let c4 = (
        delta - hb,
        !full_b & in_a(wrap_half_closed(delta - hb) * shrink),
    );
    let mut best = f64::INFINITY;
    let mut target = 0.0;
    for (t, ok) in [c1, c2, c3, c4] {
        let dist = wrap_half_closed(t - a).abs();
        let better = ok & (dist < best);
        best = if better { dist } else { best };
        target = if better { t } else { target };
    }
    let any = c1.1 | c2.1 | c3.1 | c4.1;
    // Disjoint windows: the midpoint of the gap between them.
    let gap = if delta > 0.0 {
        0.5 * (ha + delta - hb)
    } else {
        0.5 * (-ha + delta + hb)
    };
    let target = if any { target } else { gap };
    let target = if in_a(a) & in_b(a) { a } else { target };
    phi + wrap_half_closed(target - a)
}

/// Crest limits at the current positions (bar angles already computed), for every joint and end
/// bot of every lane.
#[inline(always)]
pub(crate) fn crest(plan: &Plan, s: &mut State, psi: &[Lane]) {
    let links = &plan.topo.links;
    for joint in &plan.topo.joints {
        let (la, lb) = (links[joint.a], links[joint.b]);
        let (pa, pb) = (psi[joint.a], psi[joint.b]);
        let phi = &mut s.phi[joint.bot];
        for l in 0..LANES {
            phi[l] = clamp_heading(
                phi[l],
                pa[l] + la.offset,
                la.width,
                Some((pb[l] + lb.offset, lb.width)),
            );
        }
    }
    for end in &plan.topo.ends {
        let lk = links[end.link];
        let p = psi[end.link];
        let phi = &mut s.phi[end.bot];
        for l in 0..LANES {
            phi[l] = clamp_heading(phi[l], p[l] + lk.offset, lk.width, None);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamp_single_window() {
        assert_eq!(clamp_heading(0.1, 0.0, 0.4, None), 0.1);
        assert!((clamp_heading(0.5, 0.0, 0.4, None) - 0.2).abs() < 1e-15);
        assert!((clamp_heading(-0.9, 0.0, 0.4, None) + 0.2).abs() < 1e-15);
        // A crest axis: a heading near the opposite direction is clamped into the opposite window.
        assert!((clamp_heading(PI - 0.5, 0.0, 0.4, None) - (PI - 0.2)).abs() < 1e-12);
        // A 180 deg notch admits everything.
        assert_eq!(clamp_heading(1.3, 0.0, PI, None), 1.3);
    }

    #[test]
    fn clamp_intersection_and_empty_fallback() {
        // Windows [-0.2, 0.2] and [0.1, 0.5]: intersection [0.1, 0.2].
        let phi = clamp_heading(0.4, 0.0, 0.4, Some((0.3, 0.4)));
        assert!((phi - 0.2).abs() < 1e-15);
        let phi = clamp_heading(-0.4, 0.0, 0.4, Some((0.3, 0.4)));
        assert!((phi - 0.1).abs() < 1e-15);
        // Disjoint [-0.2, 0.2] and [0.4, 0.8]: gap (0.2, 0.4), midpoint 0.3.
        let phi = clamp_heading(-1.0, 0.0, 0.4, Some((0.6, 0.4)));
        assert!((phi - 0.3).abs() < 1e-12);
        // Continuity at g = 0: touching windows give their common point from both sides.
        let touch = clamp_heading(1.0, 0.0, 0.4, Some((0.4, 0.4)));
        let gap = clamp_heading(1.0, 0.0, 0.4, Some((0.4 + 1e-9, 0.4)));
        assert!((touch - 0.2).abs() < 1e-9 && (touch - gap).abs() < 1e-9);
        // Window centres differing by pi are the same axis window.
        let phi = clamp_heading(0.4, 0.0, 0.4, Some((0.3 + PI, 0.4)));
        assert!((phi - 0.2).abs() < 1e-12);
        // A full window leaves the other alone.
        let phi = clamp_heading(0.9, 0.0, PI, Some((0.5, 0.4)));
        assert!((phi - 0.7).abs() < 1e-12);
    }
}
