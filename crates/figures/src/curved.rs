//! Fig 3D: the curved obstacle that sorts designs.

use crate::caption::*;
use crate::error::Error;
use crate::inputs::*;
use crate::parts::*;
use crate::{Figure, Inputs};
use linkbots_report::{Axis, Corner, ErrorSeries, Plot, Trajectories};
use linkbots_sim::scene::Wall;

/// A design label from a curved-obstacle point's chain.
fn design(p: &Point) -> String {
    let lb = p.data.scene.linkbots.first();
    let inv = lb.is_some_and(|l| !l.inverted.is_empty());
    format!(
        "{}θc = {}, αs = {}",
        if inv { "inverted end, " } else { "" },
        deg(p.data.param("linkbot0.theta_c")),
        deg(p.data.param("linkbot0.alpha_s"))
    )
}

/// The distinct arc radii of a point's walls, in wall order (cm).
fn arc_radii(p: &Point) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for w in &p.data.scene.walls {
        if let Wall::Arc { radius, .. } = w
            && !out.iter().any(|r| (r - radius).abs() < 1e-9)
        {
            out.push(*radius);
        }
    }
    out
}

fn arc_radius(p: &Point) -> f64 {
    p.data
        .scene
        .walls
        .iter()
        .find_map(|w| match w {
            Wall::Arc { radius, .. } => Some(*radius),
            Wall::Segment { .. } => None,
        })
        .unwrap_or(f64::NAN)
}

/// Inputs: `[tables/curved-r3.5, tables/curved-r2.8, tables/curved-r2, runs/curved-r3.5, ...]`:
/// the trajectories use the first ensemble given after the tables (any input without a
/// points.csv).
pub fn curved_trajectories(c: &Inputs) -> Result<Figure, Error> {
    let dir = c
        .paths
        .iter()
        .find(|p| !p.join("points.csv").exists())
        .ok_or_else(|| {
            Error::Data("curved obstacles: no ensemble directory among the inputs".into())
        })?;
    let pts = load_all(dir)?;
    let t_max = 8.0;
    let mut tracks = Vec::new();
    let mut labels = Vec::new();
    for p in &pts {
        // Seed 0 of every design: the same noise (common random numbers), so the tracks differ
        // by the design only.
        let label = design(p);
        let left = p.data.left_surface[0];
        let what = if left >= 0.0 {
            format!("left at {} s", fmt_num(left))
        } else {
            "stays".into()
        };
        tracks.push(p.centre_track(0, 0, t_max, format!("{label} ({what})")));
        labels.push(label);
    }
    let first = pts
        .first()
        .ok_or_else(|| Error::Data("curved obstacles: no points".into()))?;
    let radii = arc_radii(first);
    let rd: Vec<String> = radii.iter().map(|r| fmt_num(r / first.d())).collect();
    let (title_what, caption_what) = if radii.len() == 1 {
        (
            format!("Curved obstacle r/d = {}", rd[0]),
            format!(
                "a circular obstacle of radius {} cm (r/d = {})",
                fmt_num(radii[0]),
                rd[0]
            ),
        )
    } else {
        (
            format!(
                "Obstacle of {} curvatures r/d = {}",
                radii.len(),
                rd.join(", ")
            ),
            format!(
                "one convex obstacle made of arcs of {} radii joined smoothly (r/d = {})",
                radii.len(),
                rd.join(", ")
            ),
        )
    };
    let fig = Trajectories {
        title: format!("{title_what}: three designs, seed 0"),
        tracks,
        walls: first.walls(),
        ..plane()
    };
    Ok(Figure::new(
        Plot::Trajectories(fig),
        format!(
            "Centre-bot tracks (first {} s, seed 0) of three link-bot designs meeting {}: {}. \
         Designs that stay on the surface follow it round, the others leave: the obstacle sorts \
         designs. One run of the {} per design.",
            fmt_num(t_max),
            caption_what,
            labels.join("; "),
            first.data.runs
        ),
    ))
}

/// Probability of leaving the obstacle against its radius, per design. Inputs: one tables
/// directory and one ensemble directory per radius.
pub fn curved_leaving(c: &Inputs) -> Result<Figure, Error> {
    let mut tables = Vec::new();
    let mut ens = Vec::new();
    for p in c.paths {
        if p.join("points.csv").exists() {
            tables.push(Tables::read(p)?);
        } else {
            ens.push(load_all(p)?);
        }
    }
    if tables.len() != ens.len() || tables.is_empty() {
        return Err(Error::Data(format!(
            "curved obstacles: give one tables dir and one ensemble dir per radius (got {} and {})",
            tables.len(),
            ens.len()
        )));
    }
    // One series per design, over every (table, ensemble) pair and every point in it: a table
    // may hold one radius (curved-r2) or several (curved-radius).
    let mut by_design: Vec<(String, Vec<[f64; 4]>)> = Vec::new();
    let mut points = 0;
    for (t, e) in tables.iter().zip(&ens) {
        for (k, p) in e.iter().enumerate() {
            points += 1;
            let name = design(p);
            let row = [
                arc_radius(p) / p.d(),
                t.points.num(k, "leave_surface_prob"),
                t.points.num(k, "leave_surface_prob_lo"),
                t.points.num(k, "leave_surface_prob_hi"),
            ];
            match by_design.iter_mut().find(|(n, _)| *n == name) {
                Some((_, v)) => v.push(row),
                None => by_design.push((name, vec![row])),
            }
        }
    }
    let mut series = Vec::new();
    for (name, mut rows) in by_design {
        rows.sort_by(|a, b| a[0].total_cmp(&b[0]));
        let col = |i: usize| rows.iter().map(|r| r[i]).collect::<Vec<f64>>();
        series.push(ErrorSeries::new(name, col(0), col(1), col(2), col(3)));
    }
    dodge(&mut series);
    let runs = tables.iter().map(Tables::runs_per_point).min().unwrap_or(0);
    let fig = linkbots_report::SeriesWithErrors {
        title: format!("Leaving a curved obstacle ({runs} runs per point)"),
        x: Axis::dimensionless("obstacle radius r / d"),
        y: Axis::dimensionless("probability of leaving the surface"),
        series,
        y_range: Some((0.0, 1.05)),
        legend: Corner::Auto,
        x_whole: false,
    };
    Ok(Figure::new(
        Plot::SeriesWithErrors(fig),
        format!(
            "Probability that a link-bot that touched a circular obstacle leaves its surface within \
                  the run (Kaplan-Meier from first touch, 95 % intervals; series shifted slightly along x \
         so the whiskers do not overlap), against the obstacle radius in bot diameters, for the \
         three designs. {}",
            size_note(runs, points, true)
        ),
    ))
}

/// Fig S13E: the inverted end link in free space. A chain whose left end link is inverted
/// pushes one side inward and turns; the symmetric design goes straight. Tracks of the first
/// runs of both designs from the same start (origin, heading up), snapshots of the inverted
/// chain, and in the caption each design's mean turn between 2-6 s and 6-10 s over all runs.
/// Inputs: `[runs/inverted-free]` (point 0 symmetric, point 1 inverted).
pub fn inverted_free(c: &Inputs) -> Result<Figure, Error> {
    let sym = load_index(c.input(0)?, 0)?;
    let inv = load_index(c.input(0)?, 1)?;
    let t_end = 10.0;
    let mut tracks = Vec::new();
    for (p, name) in [(&sym, "symmetric"), (&inv, "inverted end")] {
        for r in 0..p.data.runs.min(3) {
            let seed = p.data.seed_index[r];
            tracks.push(p.centre_track(r, 0, t_end, format!("{name}, seed {seed}")));
        }
    }
    let seed0 = inv.data.seed_index[0];
    let snapshots = chain_snapshots(&inv, seed0, &[0.0, 2.5, 5.0, 7.5, 10.0])?;
    // Signed turn of the centre bot's direction of motion from [2, 6] s to [6, 10] s (deg,
    // counter-clockwise positive): mean and standard error over the point's runs.
    let turn = |p: &Point| {
        let at = |r: usize, t: f64| p.data.centre_at(r, p.frame_at(t), 0);
        let v: Vec<f64> = (0..p.data.runs)
            .filter_map(|r| {
                let [a, b, c] = [2.0, 6.0, 10.0].map(|t| at(r, t));
                let h1 = (b[1] - a[1]).atan2(b[0] - a[0]);
                let h2 = (c[1] - b[1]).atan2(c[0] - b[0]);
                let d = (h2 - h1 + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI;
                d.is_finite().then_some(d.to_degrees())
            })
            .collect();
        let n = v.len() as f64;
        let m = v.iter().sum::<f64>() / n;
        let sd = (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        (m, sd / n.sqrt(), v.len())
    };
    let (ms, ss, ns) = turn(&sym);
    let (mi, si, ni) = turn(&inv);
    let fig = Trajectories {
        title: format!("Inverted end link in free space: {}", design(&inv)),
        tracks,
        walls: Vec::new(),
        snapshots,
        ..plane()
    };
    Ok(Figure::new(
        Plot::Trajectories(fig),
        format!(
            "A link-bot ({}) with its left end link inverted, against the same design without \
             (symmetric), in free space, started at the origin heading up (shape jitter only). \
             Centre-bot tracks of three runs of each over {} s; chain snapshots of the inverted \
             one (seed {seed0}) every 2.5 s, light to dark. The paper: the inverted end \
             \"induces one-sided inward propulsion\". Measured here: the direction of motion \
             turns by {:.1} ± {:.1} deg from 2-6 s to 6-10 s for the inverted design (mean ± SE \
             over {ni} runs, counter-clockwise positive) and by {:.1} ± {:.1} deg for the \
             symmetric one ({ns} runs).",
            design(&sym),
            fmt_num(t_end),
            mi,
            si,
            ms,
            ss
        ),
    ))
}
