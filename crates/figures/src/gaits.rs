//! Fig 2C: the three gaits at a wall (example traces) and their probabilities over the design
//! parameters.

use crate::caption::*;
use crate::error::Error;
use crate::inputs::*;
use crate::parts::{extent, plane};
use crate::scene_draw::clip_walls;
use crate::{Figure, Inputs};
use linkbots_analysis::labels::{Label, read_labels};
use linkbots_analysis::series::wall_velocity;
use linkbots_report::{
    Axis, Corner, Panel, PhaseCell, PhaseDiagram, Plot, Series, TimeSeries, Trajectories,
};

const GAITS: [&str; 3] = ["translation", "oscillation", "stationary"];

/// One example run per gait, as (gait, point, seed, label id): a labelled run that the eye and
/// the classifier both put in that gait, at the point where the gait is most frequent; an
/// oscillation must show three periods in the run. Gaits without such a run are left out.
fn gait_examples(t: &Tables, labels: &[Label]) -> Vec<(&'static str, i64, i64, String)> {
    let duration = t.points.num(0, "duration_s");
    GAITS
        .iter()
        .filter_map(|&g| {
            let p_of = |point: i64| {
                (0..t.points.height())
                    .find(|&r| t.points.num(r, "point") == point as f64)
                    .map_or(0.0, |r| t.points.num(r, &format!("p_{g}")))
            };
            let agreed = agreed_runs(labels, t, "gaits-phase", g, |r| {
                t.runs.text(r, "gait") == g
                    && (g != "oscillation" || 3.0 * t.runs.num(r, "osc_period_s") <= duration)
            });
            agreed
                .iter()
                .max_by(|a, b| p_of(a.0).total_cmp(&p_of(b.0)).then(b.1.cmp(&a.1)))
                .map(|(point, seed, id)| (g, *point, *seed, id.clone()))
        })
        .collect()
}

/// Inputs: `[tables/gaits-phase, runs/gaits-phase, data/labels/labels.csv]`.
pub fn gait_traces(c: &Inputs) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    t.runs.need("gait")?;
    t.runs.need("osc_period_s")?;
    let duration = t.points.num(0, "duration_s");
    let labels = read_labels(c.input(2)?).map_err(Error::Analysis)?;
    let mut panels = Vec::new();
    let mut picked = Vec::new();
    for (g, point, seed, id) in gait_examples(&t, &labels) {
        let p = load_index(c.input(1)?, point as usize)?;
        let r = p
            .run_of_seed(seed)
            .ok_or_else(|| Error::Data(format!("{}: no seed {seed}", p.data.path.display())))?;
        let (tt, v) = wall_velocity(&p.data, r, 0.5);
        let title = format!(
            "{g}: θc = {}, αs = {}, seed {seed} (labelled run {id})",
            deg(p.data.param("linkbot0.theta_c")),
            deg(p.data.param("linkbot0.alpha_s"))
        );
        picked.push(title.clone());
        panels.push(Panel {
            title,
            y: Axis::new("v along wall", "cm/s"),
            lines: vec![Series::new("", tt, v)],
            legend: Corner::Auto,
        });
    }
    if panels.is_empty() {
        return Err(Error::Data(
            "gaits: no classified run in the runs table".into(),
        ));
    }
    let n = panels.len();
    let fig = TimeSeries {
        title: "Three gaits at a wall: centre-bot velocity along the wall".into(),
        x: Axis::new("time t", "s"),
        panels,
    };
    let plot = Plot::TimeSeries(fig);
    let missing = if n < 3 {
        format!(
            " Only {n} of the three gaits have a labelled run the classifier agrees with in this \
             ensemble ({} runs per point).",
            t.runs_per_point()
        )
    } else {
        String::new()
    };
    Ok(Figure::new(
        plot,
        format!(
            "Velocity of the centre bot along the wall (position smoothed over 0.5 s, then \
         differentiated) for one run of each gait ({}): a run of the labelled set \
         (data/labels/labels.csv) that the eye and the classifier both put in that gait, at the \
         (θc, αs) where the gait is most frequent; the oscillation example has a period of at \
         most a third of the {} s run. Translation: a steady drift; oscillation: reversals; \
         stationary: the chain pushes into the wall and stays put.{missing}",
            picked.join("; "),
            fmt_num(duration)
        ),
    ))
}

/// Fig 2C(i): the three gaits as chain snapshots at a wall, one row per gait (the runs of
/// [`gait_traces`]). Each row is its run moved down by a fixed offset with its own copy of the
/// wall; snapshots are ordered by time across the rows, so one shade is one time in every row.
/// Inputs: `[tables/gaits-phase, runs/gaits-phase, data/labels/labels.csv]`.
pub fn gait_snapshots(c: &Inputs) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    t.runs.need("gait")?;
    t.runs.need("osc_period_s")?;
    let labels = read_labels(c.input(2)?).map_err(Error::Analysis)?;
    let examples = gait_examples(&t, &labels);
    if examples.is_empty() {
        return Err(Error::Data(
            "gait-snapshots: no labelled run the classifier agrees with".into(),
        ));
    }
    // One period of the oscillation example (8-30 s), so that row shows a reversal and back;
    // six snapshots evenly over it.
    let period = examples
        .iter()
        .find(|e| e.0 == "oscillation")
        .and_then(|e| run_row(&t, e.1, e.2))
        .map_or(20.0, |r| t.runs.num(r, "osc_period_s"));
    let span = if period.is_finite() {
        period.clamp(8.0, 30.0).ceil()
    } else {
        20.0
    };
    let times: Vec<f64> = (0..6).map(|i| span * i as f64 / 5.0).collect();
    const ROW: f64 = 16.0;
    let mut rows = Vec::new();
    let mut tracks = Vec::new();
    let mut walls = Vec::new();
    let mut picked = Vec::new();
    for (k, (g, point, seed, id)) in examples.iter().enumerate() {
        let p = load_index(c.input(1)?, *point as usize)?;
        let r = p
            .run_of_seed(*seed)
            .ok_or_else(|| Error::Data(format!("{}: no seed {seed}", p.data.path.display())))?;
        let dy = -ROW * k as f64;
        let down = |v: &[f64]| v.iter().map(|y| y + dy).collect::<Vec<f64>>();
        let snaps = chain_snapshots(&p, *seed, &times)?;
        rows.push(
            snaps
                .into_iter()
                .map(|mut s| {
                    s.y = down(&s.y);
                    if k > 0 {
                        s.label.clear();
                    }
                    s
                })
                .collect::<Vec<_>>(),
        );
        let mut track = p.centre_track(r, 0, span, format!("{g} (centre bot)"));
        track.y = down(&track.y);
        tracks.push(track);
        walls.extend(
            p.walls()
                .into_iter()
                .map(|w| w.into_iter().map(|(x, y)| (x, y + dy)).collect::<Vec<_>>()),
        );
        picked.push(format!(
            "{g}: θc = {}, αs = {}, seed {seed} (labelled run {id}), row {}",
            deg(p.data.param("linkbot0.theta_c")),
            deg(p.data.param("linkbot0.alpha_s")),
            k + 1
        ));
    }
    let mut snapshots = Vec::new();
    for i in 0..times.len() {
        for row in &rows {
            if let Some(s) = row.get(i) {
                snapshots.push(s.clone());
            }
        }
    }
    let bx = extent(&tracks, &snapshots, 3.0);
    let fig = Trajectories {
        title: format!(
            "Three gaits at a wall: chain snapshots every {} s",
            fmt_num(span / 5.0)
        ),
        tracks,
        walls: clip_walls(walls, bx),
        snapshots,
        ..plane()
    };
    Ok(Figure::new(
        Plot::Trajectories(fig),
        format!(
            "Chain snapshots every {} s over the first {} s (light to dark; one period \
             of the oscillation example) and the centre bot's track of one run of each gait at a \
             straight wall, the runs of the velocity traces (Fig 2C ii): {}. Row k is drawn {} \
             cm below its true place per row above it, each with its own copy of the wall at y = \
             0. Translation: the V slides along the wall; oscillation: it reverses; stationary: \
             it stays pressed against the wall.",
            fmt_num(span / 5.0),
            fmt_num(span),
            picked.join("; "),
            fmt_num(ROW)
        ),
    ))
}

/// A gait phase diagram: one stacked bar of the three gait probabilities per cell.
fn phase_plot(title: String, x: Axis, y: Axis, cells: Vec<PhaseCell>) -> Plot {
    Plot::PhaseDiagram(PhaseDiagram {
        title,
        x,
        y,
        classes: GAITS.iter().map(|s| s.to_string()).collect(),
        cells,
    })
}

/// Gait probabilities over (theta_c, alpha_s). Inputs: `[tables/gaits-phase]`.
pub fn gait_phase(c: &Inputs) -> Result<Figure, Error> {
    let dir = c.input(0)?;
    let ph = Csv::read(&dir.join("phase.csv"))?;
    let t = Tables::read(dir)?;
    ph.need("linkbot0.theta_c")?;
    let cells: Vec<PhaseCell> = (0..ph.height())
        .map(|r| PhaseCell {
            x: ph.num(r, "linkbot0.theta_c"),
            y: ph.num(r, "linkbot0.alpha_s"),
            probabilities: GAITS.iter().map(|g| ph.num(r, &format!("p_{g}"))).collect(),
        })
        .collect();
    let runs = (0..ph.height())
        .map(|r| ph.num(r, "runs"))
        .fold(f64::INFINITY, f64::min) as usize;
    let (n, ts) = (
        t.points.num(0, "linkbot0.n"),
        t.points.num(0, "linkbot0.theta_s"),
    );
    let plot = phase_plot(
        format!(
            "Gait probabilities, N = {}, θs = {} ({runs} runs per cell)",
            fmt_num(n),
            deg(ts)
        ),
        Axis::new("centre notch angle θc", "deg"),
        Axis::new("side spread αs", "deg"),
        cells,
    );
    Ok(Figure::new(
        plot,
        format!(
            "Phase diagram of the gaits at a wall over (θc, αs) at θs = {}, N = {}: each cell is a \
         stacked bar of the probabilities of translation, oscillation and stationary (classified \
         runs only), not only the dominant gait. {}",
            deg(ts),
            fmt_num(n),
            size_note(runs, ph.height(), true)
        ),
    ))
}

/// Inputs: `[tables/gaits-n-l]`.
pub fn gait_n_l(c: &Inputs) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    t.points.need("linkbot0.n")?;
    t.points.need("linkbot0.l")?;
    let cells: Vec<PhaseCell> = (0..t.points.height())
        .map(|r| PhaseCell {
            x: t.points.num(r, "linkbot0.n"),
            y: t.points.num(r, "linkbot0.l"),
            probabilities: GAITS
                .iter()
                .map(|g| t.points.num(r, &format!("p_{g}")))
                .collect(),
        })
        .collect();
    let runs = t.runs_per_point();
    // The design every cell shares.
    let [tc, a] = ["linkbot0.theta_c", "linkbot0.alpha_s"].map(|k| t.points.num(0, k));
    let plot = phase_plot(
        format!(
            "Gait probabilities vs N and L, θc = {}, αs = {} ({runs} runs per cell)",
            deg(tc),
            deg(a)
        ),
        Axis::dimensionless("bots per chain N"),
        Axis::new("link length L", "cm"),
        cells,
    );
    Ok(Figure::new(
        plot,
        format!(
            "Gait probabilities at a wall over the chain length N and the link length L (θc = {}, \
         θs = {}, αs = {}; runs of {} s). {}",
            deg(tc),
            deg(t.points.num(0, "linkbot0.theta_s")),
            deg(a),
            fmt_num(t.points.num(0, "duration_s")),
            size_note(runs, t.points.height(), true)
        ),
    ))
}

/// Gait probabilities over two point columns of one table, as phase-diagram cells.
fn gait_cells(t: &Tables, x: &str, y: &str) -> Result<Vec<PhaseCell>, Error> {
    t.points.need(x)?;
    t.points.need(y)?;
    Ok((0..t.points.height())
        .map(|r| PhaseCell {
            x: t.points.num(r, x),
            y: t.points.num(r, y),
            probabilities: GAITS
                .iter()
                .map(|g| t.points.num(r, &format!("p_{g}")))
                .collect(),
        })
        .collect())
}

/// Fig S6: the side notch angle theta_s acting like alpha_s. Inputs: `[tables/gaits-theta-s]`.
pub fn gait_theta_s(c: &Inputs) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    let cells = gait_cells(&t, "linkbot0.theta_s", "linkbot0.alpha_s")?;
    let runs = t.runs_per_point();
    let tc = t.points.num(0, "linkbot0.theta_c");
    let plot = phase_plot(
        format!(
            "Gait probabilities vs θs, θc = {} ({runs} runs per cell)",
            deg(tc)
        ),
        Axis::new("side notch angle θs", "deg"),
        Axis::new("side spread αs", "deg"),
        cells,
    );
    Ok(Figure::new(
        plot,
        format!(
            "θs acts like αs: gait probabilities at a wall along the side notch angle θs \
             at θc = {}, N = {}: a larger θs frees the side bots' rotation as a larger αs does \
             (Fig 2C iii). {}",
            deg(tc),
            fmt_num(t.points.num(0, "linkbot0.n")),
            size_note(runs, t.points.height(), true)
        ),
    ))
}

/// Fig S5 over Table 1's whole range of N. Inputs: `[tables/gaits-n]`.
pub fn gait_n(c: &Inputs) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    let cells = gait_cells(&t, "linkbot0.n", "linkbot0.alpha_s")?;
    let runs = t.runs_per_point();
    let [tc, a] = ["linkbot0.theta_c", "linkbot0.alpha_s"].map(|k| t.points.num(0, k));
    let plot = phase_plot(
        format!(
            "Gait probabilities vs N = 3-31, θc = {}, αs = {} ({runs} runs per cell)",
            deg(tc),
            deg(a)
        ),
        Axis::dimensionless("bots per chain N"),
        Axis::new("side spread αs", "deg"),
        cells,
    );
    Ok(Figure::new(
        plot,
        format!(
            "A weak effect of N: gait probabilities at a wall over Table 1's range of \
             chain lengths N = 3-31 (θc = {}, θs = {}, αs = {}, the wall scene's link length). {}",
            deg(tc),
            deg(t.points.num(0, "linkbot0.theta_s")),
            deg(a),
            size_note(runs, t.points.height(), true)
        ),
    ))
}

/// Fig S2: links at 180 deg against a constrained design. Inputs: `[tables/no-constraint]`.
pub fn no_constraint(c: &Inputs) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    let cells = gait_cells(&t, "linkbot0.theta_c", "linkbot0.theta_s")?;
    let runs = t.runs_per_point();
    let plot = phase_plot(
        format!("Gaits with and without angular constraints ({runs} runs per cell)"),
        Axis::new("centre notch angle θc", "deg"),
        Axis::new("side notch angle θs", "deg"),
        cells,
    );
    Ok(Figure::new(
        plot,
        format!(
            "No angular constraint: gait probabilities at a wall of the chain whose links \
             impose no angular constraint (θc = θs = 180°) beside a constrained design (θc = {}, \
             θs = {}), N = {}, αs = {}. {}",
            deg(t.points.num(1, "linkbot0.theta_c")),
            deg(t.points.num(1, "linkbot0.theta_s")),
            fmt_num(t.points.num(0, "linkbot0.n")),
            deg(t.points.num(0, "linkbot0.alpha_s")),
            size_note(runs, t.points.height(), true)
        ),
    ))
}
