//! Events of a point: reaching the boundary, passage through walls, leaving a curved surface
//! (Kaplan-Meier with censoring at the last observed frame), the end states of gap and barrier
//! runs, and channel speed.

use super::{Geometry, PointOut, Row, V, f, i, mean_cols, s};
use crate::analyze::Options;
use crate::point::{PointData, Wall};
use crate::stats::{Z95, kaplan_meier, km_median, wilson};

/// Time of the last finite frame of run `r` (its end of observation).
pub(super) fn observed_until(p: &PointData, r: usize) -> f64 {
    let last = (0..p.frames)
        .rev()
        .find(|&k| p.centre_at(r, k, 0)[0].is_finite())
        .unwrap_or(0);
    p.time.get(last).copied().unwrap_or(0.0)
}

/// KM rows and a summary (probability of the event by the end with a Greenwood 95 % interval,
/// median time, counts) under `prefix`.
pub(super) fn survival(out: &mut PointOut, point: i64, event: &str, obs: &[(f64, bool)]) {
    let km = kaplan_meier(obs);
    for st in &km {
        out.survival.push(vec![
            i("point", point),
            s("event", event),
            f("time_s", st.time),
            i("at_risk", st.at_risk as i64),
            i("events", st.events as i64),
            i("censored", st.censored as i64),
            f("survival", st.survival),
            f("survival_se", st.se),
        ]);
    }
    let (sv, se) = km
        .last()
        .map_or((f64::NAN, f64::NAN), |s| (s.survival, s.se));
    let events = obs.iter().filter(|o| o.1).count();
    let p = 1.0 - sv;
    // Greenwood's SE is 0 when S reaches 0 or stays 1 (every run escaped, or none did), which
    // would claim certainty from a handful of runs: there the Wilson interval of events / runs
    // is used instead (exact when nothing was censored before the end).
    let (lo, hi) = if se > 0.0 && sv > 0.0 && sv < 1.0 {
        ((p - Z95 * se).max(0.0), (p + Z95 * se).min(1.0))
    } else {
        let (_, lo, hi) = wilson(events, obs.len());
        (lo, hi)
    };
    out.point.extend([
        i(&format!("{event}_runs"), obs.len() as i64),
        i(&format!("{event}_events"), events as i64),
        i(&format!("{event}_censored"), (obs.len() - events) as i64),
        f(&format!("{event}_prob"), p),
        f(&format!("{event}_prob_lo"), lo),
        f(&format!("{event}_prob_hi"), hi),
        f(&format!("{event}_median_s"), km_median(&km)),
    ]);
}

pub(super) fn escape(
    p: &PointData,
    o: &Options,
    g: &Geometry,
    runs: &mut [Row],
    out: &mut PointOut,
) {
    let nw = p
        .chain_crossed
        .len()
        .checked_div(p.runs * p.chains)
        .unwrap_or(0);
    let ends: Vec<f64> = (0..p.runs).map(|r| observed_until(p, r)).collect();
    // Reaching the event boundary: every scene.
    let obs: Vec<(f64, bool)> = (0..p.runs)
        .map(|r| {
            let t = p.reached_boundary[r * p.chains];
            if t >= 0.0 {
                (t, true)
            } else {
                (ends[r], false)
            }
        })
        .collect();
    for (r, ob) in obs.iter().enumerate() {
        runs[r].push(f("boundary_time_s", if ob.1 { ob.0 } else { f64::NAN }));
    }
    survival(out, p.index, "boundary", &obs);

    if g.barrier {
        let obs: Vec<(f64, bool)> = (0..p.runs)
            .map(|r| {
                let times: Vec<f64> = g
                    .segments
                    .iter()
                    .filter(|(w, _, _)| *w < nw)
                    .map(|(w, _, _)| p.chain_crossed[r * p.chains * nw + w])
                    .collect();
                if !times.is_empty() && times.iter().all(|&t| t >= 0.0) {
                    (times.iter().copied().fold(0.0, f64::max), true)
                } else {
                    (ends[r], false)
                }
            })
            .collect();
        for (r, ob) in obs.iter().enumerate() {
            runs[r].push(f("passage_time_s", if ob.1 { ob.0 } else { f64::NAN }));
        }
        survival(out, p.index, "passage", &obs);
        // The other chains' whole-chain passage, for scenes with several (two link-bots at a
        // gap): `passage_time_s_chain<c>`, null when chain c did not get through every wall.
        for c in 1..p.chains {
            for r in 0..p.runs {
                let times: Vec<f64> = g
                    .segments
                    .iter()
                    .filter(|(w, _, _)| *w < nw)
                    .map(|(w, _, _)| p.chain_crossed[(r * p.chains + c) * nw + w])
                    .collect();
                let t = if !times.is_empty() && times.iter().all(|&t| t >= 0.0) {
                    times.iter().copied().fold(0.0, f64::max)
                } else {
                    f64::NAN
                };
                runs[r].push(f(&format!("passage_time_s_chain{c}"), t));
            }
        }
        end_states(p, g, nw, &ends, runs);
    }

    if let Some((c, rad)) = g.obstacle {
        let d = p.param("physics.d");
        let dtf = p.frame_dt();
        let mut obs = Vec::new();
        let mut arcs = Vec::new();
        for r in 0..p.runs {
            let touch = p.touched[r * p.chains];
            let left = p.left_surface[r * p.chains];
            if touch < 0.0 {
                runs[r].extend([f("leave_time_s", f64::NAN), f("arc_length_cm", f64::NAN)]);
                continue;
            }
            let (dur, ev) = if left >= 0.0 {
                (left - touch, true)
            } else {
                (ends[r] - touch, false)
            };
            obs.push((dur, ev));
            // Arc length: unwrapped polar angle of the centre bot about the arc centre from
            // touching to leaving (or the end), times the radius of the bot-centre path.
            let k0 = (touch / dtf).round() as usize;
            let k1 = ((if ev { left } else { ends[r] }) / dtf).round() as usize;
            let mut total = 0.0;
            let mut prev: Option<f64> = None;
            for k in k0..=k1.min(p.frames - 1) {
                let q = p.centre_at(r, k, 0);
                if !q[0].is_finite() {
                    break;
                }
                let ang = (q[1] - c[1]).atan2(q[0] - c[0]);
                if let Some(pa) = prev {
                    let mut da = ang - pa;
                    while da > std::f64::consts::PI {
                        da -= 2.0 * std::f64::consts::PI;
                    }
                    while da < -std::f64::consts::PI {
                        da += 2.0 * std::f64::consts::PI;
                    }
                    total += da;
                }
                prev = Some(ang);
            }
            let arc = total.abs() * (rad + d / 2.0);
            if ev {
                arcs.push(arc);
            }
            runs[r].extend([
                f("leave_time_s", if ev { dur } else { f64::NAN }),
                f("arc_length_cm", arc),
            ]);
        }
        survival(out, p.index, "leave_surface", &obs);
        mean_cols(&mut out.point, "arc_length_before_leaving_cm", &arcs);
    }

    if g.channel
        && let Some((t, _)) = g.gait_wall
    {
        let dtf = p.frame_dt();
        let k0 = (o.gait.transient / dtf).ceil() as usize;
        let mut speeds = Vec::new();
        for r in 0..p.runs {
            let last = (0..p.frames)
                .rev()
                .find(|&k| p.centre_at(r, k, 0)[0].is_finite())
                .unwrap_or(0);
            let v = if last > k0 && p.status[r] == 0 {
                let (a, b) = (p.centre_at(r, k0, 0), p.centre_at(r, last, 0));
                ((b[0] - a[0]) * t[0] + (b[1] - a[1]) * t[1]) / ((last - k0) as f64 * dtf)
            } else {
                f64::NAN
            };
            if v.is_finite() {
                speeds.push(v.abs());
            }
            runs[r].push(f("channel_speed", v));
        }
        mean_cols(&mut out.point, "channel_speed", &speeds);
    }
}

/// End-state classes at a barrier, from the last valid frame (the eye labels a run by how it
/// ends; `passage_time_s` is the first time the whole chain was through, which a chain that
/// comes back also has):
/// - `ended_through` (chain 0) and `ended_through_chain<c>`: 1 when at the end every bot of
///   the chain is past every straight wall (the runner's `chain_last_crossed_wall` is the last
///   frame), else 0;
/// - `gap_outcome` (scenes with a gap): `passed` (ended through), `blocked` (not through, and
///   some bot over the gap's opening within a bot diameter of the wall's line: at the gap,
///   pressed into it or straddling it) or `slid away` (neither: beside the gap or off the wall);
/// - `two_chain_outcome` (two chains): `both`, `chain 0 only`, `chain 1 only` or `neither`
///   ended through.
pub(super) fn end_states(p: &PointData, g: &Geometry, nw: usize, ends: &[f64], runs: &mut [Row]) {
    let half_frame = 0.5 * p.frame_dt();
    let through = |r: usize, c: usize| -> bool {
        let mut walls = g.segments.iter().filter(|(w, _, _)| *w < nw).peekable();
        walls.peek().is_some()
            && walls.all(|(w, _, _)| {
                p.chain_last_crossed[(r * p.chains + c) * nw + w] >= ends[r] - half_frame
            })
    };
    let d = p.param("physics.d");
    let openings: Vec<([f64; 2], [f64; 2], f64)> = p
        .walls
        .iter()
        .filter_map(|w| match w {
            Wall::Segment { a, b, gap, gap_at } if *gap > 0.0 => {
                let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                let l = dx.hypot(dy);
                let u = [dx / l, dy / l];
                Some(([a[0] + gap_at * dx, a[1] + gap_at * dy], u, *gap))
            }
            _ => None,
        })
        .collect();
    for r in 0..p.runs {
        let t: Vec<bool> = (0..p.chains).map(|c| through(r, c)).collect();
        if p.status[r] != 0 {
            runs[r].push(i("ended_through", -1));
            for c in 1..p.chains {
                runs[r].push(i(&format!("ended_through_chain{c}"), -1));
            }
            if !openings.is_empty() {
                runs[r].push(s("gap_outcome", "failed"));
                runs[r].push(f("gap_offset_cm", f64::NAN));
                runs[r].push(f("gap_aligned", f64::NAN));
            }
            if p.chains == 2 {
                runs[r].push(s("two_chain_outcome", "failed"));
            }
            continue;
        }
        runs[r].push(i("ended_through", t[0] as i64));
        for (c, &tc) in t.iter().enumerate().skip(1) {
            runs[r].push(i(&format!("ended_through_chain{c}"), tc as i64));
        }
        if !openings.is_empty() {
            let (n, pos) = &p.final_pos[0];
            let over = (0..*n).any(|k| {
                let q = [pos[(r * n + k) * 2], pos[(r * n + k) * 2 + 1]];
                openings.iter().any(|(m, u, gap)| {
                    let (rx, ry) = (q[0] - m[0], q[1] - m[1]);
                    let along = rx * u[0] + ry * u[1];
                    let across = rx * u[1] - ry * u[0];
                    along.abs() <= gap / 2.0 && across.abs() <= d
                })
            });
            let outcome = match (t[0], over) {
                (true, _) => "passed",
                (false, true) => "blocked",
                (false, false) => "slid away",
            };
            runs[r].push(s("gap_outcome", outcome));
            let offset = approach_offset(p, r, &openings, d);
            runs[r].push(f("gap_offset_cm", offset.map_or(f64::NAN, |(o, _)| o)));
            let aligned = offset.map_or(f64::NAN, |(o, gap)| f64::from(o.abs() <= (gap - d) / 2.0));
            runs[r].push(f("gap_aligned", aligned));
        }
        if p.chains == 2 {
            let outcome = match (t[0], t[1]) {
                (true, true) => "both",
                (true, false) => "chain 0 only",
                (false, true) => "chain 1 only",
                (false, false) => "neither",
            };
            runs[r].push(s("two_chain_outcome", outcome));
        }
    }
}

/// Where the centre bot of chain 0 meets a wall with a gap (Fig 3A: "the alignment ... or
/// misalignment of the center bot with the gap"): at the first frame its centre is within a
/// bot diameter of a gapped wall's line, its signed distance along the wall from the middle of
/// that wall's opening, with the opening's width. `None` when it never comes that close.
fn approach_offset(
    p: &PointData,
    r: usize,
    openings: &[([f64; 2], [f64; 2], f64)],
    d: f64,
) -> Option<(f64, f64)> {
    (0..p.frames).find_map(|k| {
        let q = p.centre_at(r, k, 0);
        if !q[0].is_finite() {
            return None;
        }
        openings.iter().find_map(|(m, u, gap)| {
            let (rx, ry) = (q[0] - m[0], q[1] - m[1]);
            let across = rx * u[1] - ry * u[0];
            (across.abs() <= d).then(|| (rx * u[0] + ry * u[1], *gap))
        })
    })
}

/// `barrier_outcome` at walls without a gap (broken walls, Fig 3C): `passed` (a passage time),
/// `trapped` (no passage and a stationary gait: pushing into a wall), `moving` (no passage, but
/// translating or oscillating along a wall when the run ended), `unclassified` (no gait, e.g. a
/// failed run). Read from the row's own `passage_time_s` and `gait`.
pub(super) fn barrier_outcomes(runs: &mut [Row]) {
    for row in runs.iter_mut() {
        let cell = |name: &str| row.iter().find(|(k, _)| k == name).map(|(_, v)| v);
        let passed = matches!(cell("passage_time_s"), Some(V::F(t)) if t.is_finite());
        let outcome = match (passed, cell("gait")) {
            (true, _) => "passed",
            (false, Some(V::S(g))) if g == "stationary" => "trapped",
            (false, Some(V::S(g))) if g == "translation" || g == "oscillation" => "moving",
            _ => "unclassified",
        };
        row.push(s("barrier_outcome", outcome));
    }
}
