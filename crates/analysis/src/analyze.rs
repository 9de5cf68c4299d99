//! Per-point analysis: turns one [`PointData`] into run rows, one point row and the long tables
//! (MSD curve, Kaplan-Meier steps, shape modes). Which analyses apply follows from the scene:
//!
//! | scene has | analysis |
//! |---|---|
//! | anything | MSD of chain 0's centre bot; ABP fit (D_t, D_r, v0) when there are no walls and no objects |
//! | a straight first `[[wall]]` | gaits along it |
//! | a wall with a gap, or several straight walls that are not a channel | passage (all straight walls crossed), Kaplan-Meier |
//! | two parallel straight walls with the chain starting between them | channel: speed along the axis |
//! | an arc wall the chain starts outside of | leaving the curved surface (KM) and the arc length travelled first |
//! | objects | transport classes of object 0 |
//! | full-chain tracks | shape modes (SVD) |
//! | always | reaching the event boundary (KM) |

use crate::error::{Error, NotApplicable};
use crate::fit::{bootstrap_se, fit_abp};
use crate::gait::{Gait, GaitParams, classify as classify_gait};
use crate::msd::{log_lags, mean_se_across, per_track_msd};
use crate::point::{PointData, Swept, Wall};
use crate::shape::shape_modes;
use crate::stats::{mean_se, wilson};
use crate::transport::{CLASSES, TransportParams, classify as classify_transport};

mod escape;

use escape::{barrier_outcomes, escape};

/// Bootstrap resamples behind the ABP fit's standard errors: 200 put the error of an error at
/// about 5 % (1 / sqrt(2 x 200)), enough for an error bar.
const FIT_RESAMPLES: usize = 200;

/// A table cell.
#[derive(Debug, Clone, PartialEq)]
pub enum V {
    /// A float; non-finite becomes null in the tables ("not applicable / not estimable").
    F(f64),
    /// An integer.
    I(i64),
    /// Text.
    S(String),
}

/// One table row: `(column, value)` in column order; rows of one table may have different
/// columns (points of different sweeps), missing cells become null.
pub type Row = Vec<(String, V)>;

/// Which analyses to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Analysis {
    /// Mean squared displacement (and the ABP fit where it applies).
    Msd,
    /// Gait classification at a wall.
    Gait,
    /// Escape and passage: gaps, broken walls, curved surfaces, channels, the event boundary.
    Escape,
    /// Transport of a mobile object.
    Transport,
    /// Shape modes of full-chain tracks.
    Shape,
}

impl Analysis {
    /// Every analysis, in table order.
    pub const ALL: [Analysis; 5] = [
        Analysis::Msd,
        Analysis::Gait,
        Analysis::Escape,
        Analysis::Transport,
        Analysis::Shape,
    ];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Analysis::Msd => "msd",
            Analysis::Gait => "gait",
            Analysis::Escape => "escape",
            Analysis::Transport => "transport",
            Analysis::Shape => "shape",
        }
    }

    /// Parses a command-line name.
    pub fn parse(s: &str) -> Option<Analysis> {
        Analysis::ALL.into_iter().find(|a| a.name() == s)
    }
}

/// Options of `analyze`.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Gait thresholds (its `transient` is also skipped by the shape modes and channel speed).
    pub gait: GaitParams,
    /// Transport thresholds.
    pub transport: TransportParams,
    /// Number of log-spaced MSD lags.
    pub lags: usize,
    /// Smallest MSD lag (s); default one frame.
    pub min_lag: Option<f64>,
    /// Largest MSD lag (s); default half the run.
    pub max_lag: Option<f64>,
    /// Analyses the user asked for explicitly: one that does not apply is an error. Empty means
    /// every analysis that applies, with a note for the others.
    pub only: Vec<Analysis>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            gait: GaitParams::default(),
            transport: TransportParams::default(),
            lags: 30,
            min_lag: None,
            max_lag: None,
            only: Vec::new(),
        }
    }
}

/// Everything one point contributes to the tables.
#[derive(Debug, Clone, Default)]
pub struct PointOut {
    /// One row per run.
    pub runs: Vec<Row>,
    /// The point's row.
    pub point: Row,
    /// MSD curve rows.
    pub msd: Vec<Row>,
    /// Kaplan-Meier rows.
    pub survival: Vec<Row>,
    /// Shape mode rows.
    pub modes: Vec<Row>,
    /// Notes for the user (analyses skipped and why).
    pub notes: Vec<String>,
}

fn f(name: &str, v: f64) -> (String, V) {
    (name.to_string(), V::F(v))
}
fn i(name: &str, v: i64) -> (String, V) {
    (name.to_string(), V::I(v))
}
fn s(name: &str, v: &str) -> (String, V) {
    (name.to_string(), V::S(v.to_string()))
}

/// The scene's geometry, reduced to what decides the analyses.
struct Geometry {
    /// Unit tangent and origin of the first wall when it is straight.
    gait_wall: Option<([f64; 2], [f64; 2])>,
    /// Straight walls (index, a, b).
    segments: Vec<(usize, [f64; 2], [f64; 2])>,
    channel: bool,
    barrier: bool,
    /// Some wall has a gap.
    gap: bool,
    /// Arc the chain starts outside of: centre and radius.
    obstacle: Option<([f64; 2], f64)>,
}

fn geometry(p: &PointData) -> Geometry {
    let segments: Vec<(usize, [f64; 2], [f64; 2])> = p
        .walls
        .iter()
        .enumerate()
        .filter_map(|(k, w)| match w {
            Wall::Segment { a, b, .. } => Some((k, *a, *b)),
            Wall::Arc { .. } => None,
        })
        .collect();
    let unit = |a: [f64; 2], b: [f64; 2]| {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l = dx.hypot(dy).max(1e-300);
        [dx / l, dy / l]
    };
    let gait_wall = match p.walls.first() {
        Some(Wall::Segment { a, b, .. }) => Some((unit(*a, *b), *a)),
        _ => None,
    };
    // Start of the centre bot: the first run with a finite frame 0.
    let start = (0..p.runs)
        .map(|r| p.centre_at(r, 0, 0))
        .find(|c| c[0].is_finite())
        .map(|c| [c[0], c[1]]);
    let side = |a: [f64; 2], b: [f64; 2], q: [f64; 2]| {
        ((b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])).signum()
    };
    let channel = segments.len() >= 2 && {
        let (_, a0, b0) = segments[0];
        let (_, a1, b1) = segments[1];
        let (u0, u1) = (unit(a0, b0), unit(a1, b1));
        let parallel = (u0[0] * u1[1] - u0[1] * u1[0]).abs() < 0.02;
        // Between the walls: on opposite sides of them when both are oriented the same way.
        let dir = (u0[0] * u1[0] + u0[1] * u1[1]).signum();
        parallel && start.is_some_and(|q| side(a0, b0, q) * side(a1, b1, q) * dir < 0.0)
    };
    let has_gap = p
        .walls
        .iter()
        .any(|w| matches!(w, Wall::Segment { gap, .. } if *gap > 0.0));
    let barrier = !channel && (has_gap || segments.len() >= 2);
    let obstacle = p.walls.iter().find_map(|w| match w {
        Wall::Arc { c, r } => start
            .filter(|q| (q[0] - c[0]).hypot(q[1] - c[1]) > *r)
            .map(|_| (*c, *r)),
        Wall::Segment { .. } => None,
    });
    Geometry {
        gait_wall,
        segments,
        channel,
        barrier,
        gap: has_gap,
        obstacle,
    }
}

fn wilson_cols(row: &mut Row, name: &str, k: usize, n: usize) {
    let (p, lo, hi) = wilson(k, n);
    row.extend([
        i(&format!("n_{name}"), k as i64),
        f(&format!("p_{name}"), p),
        f(&format!("p_{name}_lo"), lo),
        f(&format!("p_{name}_hi"), hi),
    ]);
}

fn mean_cols(row: &mut Row, name: &str, v: &[f64]) {
    let (m, se) = mean_se(v);
    row.extend([f(name, m), f(&format!("{name}_se"), se)]);
}

/// The points-table column of a swept dotted path: per-chain paths `linkbot.<i>.<key>` are named
/// like the `/parameters` attributes (`linkbot<i>.<key>`); every other path is kept.
pub fn column_name(path: &str) -> String {
    let mut it = path.splitn(3, '.');
    match (it.next(), it.next(), it.next()) {
        (Some("linkbot"), Some(i), Some(rest)) if i.parse::<usize>().is_ok() => {
            format!("linkbot{i}.{rest}")
        }
        _ => path.to_string(),
    }
}

/// `v` to 12 significant digits: parameters stored in radians come back from degrees with
/// artefacts in the last bits (`59.99999999999999` for 60), which a table should not show.
fn round_sig(v: f64) -> f64 {
    if !v.is_finite() || v == 0.0 {
        return v;
    }
    format!("{v:.11e}").parse().unwrap_or(v)
}

/// Analyses one point. Errors (one line, naming the file) for an explicitly requested analysis
/// that does not apply, and for MSD lags the runs are too short for.
pub fn analyze_point(p: &PointData, o: &Options) -> Result<PointOut, Error> {
    // The point file's name within its ensemble directory, not its path: the tables must not
    // depend on where the study lives (the paper profile regenerates them bit for bit).
    let file = p.path.file_name().map_or_else(
        || p.path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let na = |why: NotApplicable| Error::NotApplicable {
        file: p.path.clone(),
        why,
    };
    let wants = |a: Analysis| o.only.is_empty() || o.only.contains(&a);
    let explicit = |a: Analysis| o.only.contains(&a);
    let g = geometry(p);
    let mut out = PointOut::default();
    let dtf = p.frame_dt();
    if dtf.is_nan() || dtf <= 0.0 || p.frames < 2 {
        return Err(Error::Frames {
            file: p.path.clone(),
            frames: p.frames,
        });
    }
    let ok: Vec<bool> = p.status.iter().map(|&s| s == 0).collect();
    let n_ok = ok.iter().filter(|&&b| b).count();
    out.point.push(i("point", p.index));
    out.point.push(s("file", &file));
    out.point.push(s("point_name", &p.name));
    // One column per value: a swept per-chain value takes the parameters' name
    // (`linkbot.0.alpha_s` -> `linkbot0.alpha_s`) and its exact swept value, and then replaces
    // the resolved parameter of that name.
    let swept: Vec<(String, &Swept)> = p.swept.iter().map(|(k, v)| (column_name(k), v)).collect();
    for (k, v) in &swept {
        out.point.push(match v {
            Swept::Num(x) => f(k, *x),
            Swept::Text(t) => s(k, t),
        });
    }
    for (k, v) in &p.params {
        if !swept.iter().any(|(s, _)| s == k) {
            out.point.push(f(k, round_sig(*v)));
        }
    }
    out.point.extend([
        i("runs", p.runs as i64),
        i("ok_runs", n_ok as i64),
        i("failed_runs", (p.runs - n_ok) as i64),
        f("duration_s", p.duration()),
        f("frame_dt_s", dtf),
    ]);
    let mut runs: Vec<Row> = (0..p.runs)
        .map(|r| {
            vec![
                i("point", p.index),
                i("seed_index", p.seed_index.get(r).copied().unwrap_or(-1)),
                i("status", p.status.get(r).copied().unwrap_or(-1)),
                f("v_angle_end_deg", end_v_angle(p, r)),
            ]
        })
        .collect();

    // MSD of chain 0's centre bot over the ok runs.
    if wants(Analysis::Msd) {
        let max_frames = p.frames - 1;
        let lo = match o.min_lag {
            Some(l) => (l / dtf).round().max(1.0) as usize,
            None => 1,
        };
        let hi = match o.max_lag {
            Some(l) => {
                let k = (l / dtf).round() as usize;
                if k > max_frames || l.is_nan() || l <= 0.0 {
                    return Err(Error::MaxLag {
                        file: p.path.clone(),
                        duration: p.duration(),
                        frames: p.frames,
                        dt: dtf,
                        lag: l,
                        longest: max_frames as f64 * dtf,
                    });
                }
                k
            }
            None => (max_frames / 2).max(1),
        };
        if lo > hi {
            return Err(Error::LagOrder {
                file: p.path.clone(),
                min: lo as f64 * dtf,
                max: hi as f64 * dtf,
            });
        }
        let lags = log_lags(lo, hi, o.lags);
        let tracks: Vec<Vec<f64>> = (0..p.runs)
            .filter(|&r| ok[r])
            .map(|r| {
                (0..p.frames)
                    .flat_map(|k| {
                        let c = p.centre_at(r, k, 0);
                        [c[0], c[1]]
                    })
                    .collect()
            })
            .collect();
        let per_run = per_track_msd(&tracks, &lags);
        let (m, se) = mean_se_across(&per_run, lags.len());
        for (k, &l) in lags.iter().enumerate() {
            out.msd.push(vec![
                i("point", p.index),
                i("lag_frames", l as i64),
                f("lag_s", l as f64 * dtf),
                f("msd", m[k]),
                f("msd_se", se[k]),
                i("runs", tracks.len() as i64),
            ]);
        }
        let free = p.walls.is_empty() && p.objects == 0;
        let t: Vec<f64> = lags.iter().map(|&l| l as f64 * dtf).collect();
        let fit = if free {
            fit_abp(&t, &m, &se).ok()
        } else {
            None
        };
        let nan = f64::NAN;
        // Errors by resampling runs (the fit's own Jacobian errors ignore that all lags come
        // from the same runs); seeded by the point index, so a table is reproducible.
        let (a, b, c, e) = fit.map_or((nan, nan, nan, [nan; 3]), |q| {
            let e = bootstrap_se(&t, &per_run, &se, FIT_RESAMPLES, p.index as u64);
            (q.d_t, q.d_r, q.v0, e)
        });
        out.point.extend([
            f("fit_d_t", a),
            f("fit_d_t_se", e[0]),
            f("fit_d_r", b),
            f("fit_d_r_se", e[1]),
            f("fit_v0", c),
            f("fit_v0_se", e[2]),
        ]);
    }

    // Gaits along the first wall.
    if wants(Analysis::Gait) {
        match g.gait_wall {
            None => {
                let e = na(if p.walls.is_empty() {
                    NotApplicable::NoWall
                } else {
                    NotApplicable::ArcWall
                });
                if explicit(Analysis::Gait) {
                    return Err(e);
                }
                out.notes.push(e.to_string());
            }
            Some((t, a)) => {
                let need = o.gait.transient + o.gait.min_window;
                if p.duration() < need {
                    let e = na(NotApplicable::GaitRuns {
                        duration: p.duration(),
                        transient: o.gait.transient,
                        window: o.gait.min_window,
                    });
                    if explicit(Analysis::Gait) {
                        return Err(e);
                    }
                    out.notes.push(e.to_string());
                } else {
                    gaits(p, o, &ok, t, a, &mut runs, &mut out);
                }
            }
        }
    }

    if wants(Analysis::Escape) {
        escape(p, o, &g, &mut runs, &mut out);
        if g.barrier && !g.gap {
            barrier_outcomes(&mut runs);
        }
    }

    if wants(Analysis::Transport) {
        if p.objects == 0 {
            if explicit(Analysis::Transport) {
                return Err(na(NotApplicable::NoObject));
            }
        } else {
            transport(p, o, &ok, &mut runs, &mut out);
        }
    }

    if wants(Analysis::Shape) {
        let mut done = false;
        if let Some((full, n, pos)) = &p.full0 {
            let skip = ((o.gait.transient / dtf).ceil() as usize).min(p.frames.saturating_sub(2));
            if let Some(m) = shape_modes(pos, *full, p.frames, *n, skip) {
                for md in &m.modes {
                    out.modes.push(vec![
                        i("point", p.index),
                        i("mode", md.index as i64),
                        s("kind", md.kind),
                        f("amplitude_cm", md.amplitude),
                        f("variance_fraction", md.variance_fraction),
                        f("symmetry", md.symmetry),
                        f("per_run_amplitude_cm", md.per_run.0),
                        f("per_run_amplitude_se", md.per_run.1),
                    ]);
                }
                for kind in ["breathing", "flapping"] {
                    let md = m.strongest(kind);
                    out.point.extend([
                        f(
                            &format!("{kind}_amplitude_cm"),
                            md.map_or(f64::NAN, |x| x.per_run.0),
                        ),
                        f(
                            &format!("{kind}_amplitude_se"),
                            md.map_or(f64::NAN, |x| x.per_run.1),
                        ),
                        f(
                            &format!("{kind}_variance_fraction"),
                            md.map_or(f64::NAN, |x| x.variance_fraction),
                        ),
                    ]);
                }
                out.point.push(i("shape_runs", m.runs as i64));
                done = true;
            }
        }
        if !done {
            let e = na(NotApplicable::NoShapeTracks);
            if explicit(Analysis::Shape) {
                return Err(e);
            }
            out.notes.push(e.to_string());
        }
    }
    out.runs = runs;
    Ok(out)
}

fn gaits(
    p: &PointData,
    o: &Options,
    ok: &[bool],
    t: [f64; 2],
    a: [f64; 2],
    runs: &mut [Row],
    out: &mut PointOut,
) {
    let dtf = p.frame_dt();
    let mut counts = [0usize; 4];
    let (mut trans_speed, mut period, mut amp, mut speed) = (vec![], vec![], vec![], vec![]);
    for r in 0..p.runs {
        let touch = p.touched[r * p.chains];
        let res = if !ok[r] || touch < 0.0 {
            crate::gait::classify(&[], dtf, 0.0, &o.gait)
        } else {
            let x: Vec<f64> = (0..p.frames)
                .map(|k| {
                    let c = p.centre_at(r, k, 0);
                    (c[0] - a[0]) * t[0] + (c[1] - a[1]) * t[1]
                })
                .collect();
            classify_gait(&x, dtf, o.gait.transient.max(touch), &o.gait)
        };
        let k = match res.gait {
            Gait::Translation => 0,
            Gait::Oscillation => 1,
            Gait::Stationary => 2,
            Gait::Unclassified => 3,
        };
        counts[k] += 1;
        match res.gait {
            Gait::Translation => trans_speed.push(res.drift_speed.abs()),
            Gait::Oscillation => {
                period.push(res.period);
                amp.push(res.amplitude);
            }
            _ => {}
        }
        if res.gait != Gait::Unclassified {
            speed.push(res.mean_speed);
        }
        runs[r].extend([
            s("gait", res.gait.name()),
            f("drift_speed", res.drift_speed),
            f("mean_speed", res.mean_speed),
            i("reversals", res.reversals as i64),
            f("osc_period_s", res.period),
            f("osc_amplitude_cm", res.amplitude),
            f("gait_range_cm", res.range),
            f("gait_window_s", res.window),
        ]);
    }
    let classified = counts[0] + counts[1] + counts[2];
    out.point.push(i("gait_classified", classified as i64));
    out.point.push(i("gait_unclassified", counts[3] as i64));
    for (k, name) in ["translation", "oscillation", "stationary"]
        .iter()
        .enumerate()
    {
        wilson_cols(&mut out.point, name, counts[k], classified);
    }
    mean_cols(&mut out.point, "translation_speed", &trans_speed);
    mean_cols(&mut out.point, "mean_speed", &speed);
    mean_cols(&mut out.point, "osc_period_s", &period);
    mean_cols(&mut out.point, "osc_amplitude_cm", &amp);
}

/// V angle of chain 0 at run `r`'s last valid frame (deg; NaN for chains of fewer than three
/// bots), from the runner's final positions.
fn end_v_angle(p: &PointData, r: usize) -> f64 {
    let Some((n, pos)) = p.final_pos.first() else {
        return f64::NAN;
    };
    let bots: Vec<[f64; 2]> = (0..*n)
        .map(|k| [pos[(r * n + k) * 2], pos[(r * n + k) * 2 + 1]])
        .collect();
    crate::series::v_angle_deg(&bots)
}

fn transport(p: &PointData, o: &Options, ok: &[bool], runs: &mut [Row], out: &mut PointOut) {
    let (shape, _) = p
        .object_shapes
        .first()
        .cloned()
        .unwrap_or(("disc".to_string(), f64::NAN));
    let circular = shape == "disc";
    let dtf = p.frame_dt();
    let mut counts = vec![0usize; CLASSES.len()];
    let mut disp = Vec::new();
    let mut n = 0;
    for r in 0..p.runs {
        if !ok[r] {
            runs[r].extend([
                s("transport", "failed"),
                f("object_displacement_cm", f64::NAN),
                f("object_net_displacement_cm", f64::NAN),
                f("object_path_cm", f64::NAN),
                f("object_held_fraction", f64::NAN),
                f("object_first_contact_s", f64::NAN),
            ]);
            continue;
        }
        let c: Vec<[f64; 3]> = (0..p.frames).map(|k| p.centre_at(r, k, 0)).collect();
        let ob: Vec<[f64; 2]> = (0..p.frames)
            .map(|k| {
                let q = p.object_at(r, k, 0);
                [q[0], q[1]]
            })
            .collect();
        let gap: Vec<f64> = (0..p.frames)
            .map(|k| p.object_gap[(r * p.frames + k) * p.objects])
            .collect();
        let t = classify_transport(&c, &ob, &gap, circular, &o.transport);
        if let Some(k) = CLASSES.iter().position(|c| *c == t.class) {
            counts[k] += 1;
        }
        n += 1;
        disp.push(t.along);
        runs[r].extend([
            s("transport", t.class),
            f("object_displacement_cm", t.along),
            f("object_net_displacement_cm", t.net),
            f("object_path_cm", t.path),
            f("object_held_fraction", t.held),
            f(
                "object_first_contact_s",
                t.first_contact.map_or(f64::NAN, |k| k as f64 * dtf),
            ),
        ]);
    }
    out.point.push(s("object_shape", &shape));
    out.point.push(i("transport_runs", n as i64));
    for (k, name) in CLASSES.iter().enumerate() {
        wilson_cols(&mut out.point, name, counts[k], n);
    }
    mean_cols(&mut out.point, "object_displacement_cm", &disp);
}

#[cfg(test)]
mod tests {
    #[test]
    fn per_chain_columns_take_the_parameter_name_and_values_lose_artefacts() {
        assert_eq!(super::column_name("linkbot.0.alpha_s"), "linkbot0.alpha_s");
        assert_eq!(super::column_name("linkbot.12.l"), "linkbot12.l");
        assert_eq!(super::column_name("wall.0.gap"), "wall.0.gap");
        assert_eq!(super::column_name("linkbot.x.l"), "linkbot.x.l");
        assert_eq!(super::round_sig(59.99999999999999), 60.0);
        assert_eq!(super::round_sig(0.1 + 0.2), 0.3);
        assert_eq!(super::round_sig(1.0e-20), 1.0e-20);
    }

    use super::*;
    use crate::point::testing::point_with_centre;

    #[test]
    fn barrier_outcome_from_passage_and_gait() {
        let row = |t: f64, g: &str| vec![f("passage_time_s", t), s("gait", g)];
        let mut runs = vec![
            row(3.0, "stationary"),
            row(f64::NAN, "stationary"),
            row(f64::NAN, "oscillation"),
            row(f64::NAN, "translation"),
            row(f64::NAN, "unclassified"),
        ];
        barrier_outcomes(&mut runs);
        let got: Vec<&str> = runs
            .iter()
            .map(|r| match r.last() {
                Some((_, V::S(t))) => t.as_str(),
                _ => "",
            })
            .collect();
        assert_eq!(
            got,
            ["passed", "trapped", "moving", "moving", "unclassified"]
        );
    }

    #[test]
    fn end_v_angle_reads_the_final_positions() {
        let mut p = point_with_centre(0.1, &[[0.0, 0.0]; 3]);
        p.final_pos = vec![(3, vec![-1.0, -1.0, 0.0, 0.0, 1.0, -1.0])];
        assert!((end_v_angle(&p, 0) - 90.0).abs() < 1e-12);
        p.final_pos = vec![(1, vec![0.0, 0.0])];
        assert!(end_v_angle(&p, 0).is_nan());
    }
}
