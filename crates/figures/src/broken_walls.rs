//! Fig 3C: getting past two staggered broken walls.

use crate::caption::*;
use crate::error::Error;
use crate::inputs::*;
use crate::parts::*;
use crate::scene_draw::clip_walls;
use crate::{Figure, Inputs};
use linkbots_analysis::labels::read_labels;
use linkbots_analysis::stats::wilson;
use linkbots_report::{Axis, Condition, Plot, StackedProbabilities, Trajectories};

/// Inputs: `[runs/broken-walls-open, tables/broken-walls-open, data/labels/labels.csv]`: the
/// variant with open far ends, because the labelled broken-wall runs are from it.
pub fn broken_walls_trajectories(c: &Inputs) -> Result<Figure, Error> {
    let pts = load_all(c.input(0)?)?;
    let t = Tables::read(c.input(1)?)?;
    t.runs.need("passage_time_s")?;
    let labels = read_labels(c.input(2)?).map_err(Error::Analysis)?;
    // A run that gets past both walls and one that stays trapped, each a labelled run that the
    // eye and the passage classifier (`passage_time_s`) agree on; the earliest labelled seed.
    let mut tracks = Vec::new();
    let mut notes = Vec::new();
    let mut snapshots = Vec::new();
    for (class, passed) in [("passed", true), ("trapped", false)] {
        let agreed = agreed_runs(&labels, &t, "broken-walls-open", class, |r| {
            t.runs.num(r, "passage_time_s").is_finite() == passed
        });
        let Some((point, seed, id)) = agreed.iter().min_by_key(|a| (a.1, a.0)).cloned() else {
            notes.push(format!(
                "no labelled run {class} that the classifier agrees with"
            ));
            continue;
        };
        let p = pts
            .iter()
            .find(|p| p.data.index == point)
            .ok_or_else(|| Error::Data(format!("broken walls: no point file for point {point}")))?;
        let r = p
            .run_of_seed(seed)
            .ok_or_else(|| Error::Data(format!("{}: no seed {seed}", p.data.path.display())))?;
        let label = format!(
            "θc = {}, αs = {}, seed {seed}: {class} (labelled run {id})",
            deg(p.data.param("linkbot0.theta_c")),
            deg(p.data.param("linkbot0.alpha_s")),
        );
        notes.push(label.clone());
        // The first 10 s: the escape round the walls, not the run away from them.
        tracks.push(p.centre_track(r, 0, 10.0, label));
        if snapshots.is_empty()
            && let Some(s) = p.snapshot(0, 0.0, "chain at t = 0 (seed 0)".into())
        {
            snapshots.push(s);
        }
    }
    let first = pts
        .first()
        .ok_or_else(|| Error::Data("broken walls: no point files".into()))?;
    let bx = extent(&tracks, &snapshots, 3.0);
    let z = first.wall_span_y();
    let fig = Trajectories {
        title: format!(
            "Broken walls z = {}d, open far ends: passing and trapped",
            fmt_num(z / first.d())
        ),
        tracks,
        walls: clip_walls(first.walls(), bx),
        snapshots,
        ..plane()
    };
    Ok(Figure::new(
        Plot::Trajectories(fig),
        format!(
            "Centre-bot tracks (first 10 s) of two link-bots meeting staggered walls z = {}d = {} \
         cm apart with open far ends (pipelines/scenes/broken-walls-open.toml; paper Fig 3C): one \
         that gets past both walls (a passage time in the runs \
         table) and one that stays trapped, each a run of the labelled set \
         (data/labels/labels.csv) that the eye and the classifier agree on ({}). The \
         probabilities of this variant are in figure broken-walls-open, from the {} runs per \
         design; the default, closed maze is figure broken-walls.",
            fmt_num(z / first.d()),
            fmt_num(z),
            notes.join("; "),
            first.data.runs
        ),
    ))
}

/// Inputs: `[tables/broken-walls, runs/broken-walls]` (the ensemble gives the walls' spacing):
/// the default scene, whose far ends meet the arena, so the only way past is the paper's maze
/// route.
pub fn broken_walls(c: &Inputs) -> Result<Figure, Error> {
    broken_walls_of(c, true)
}

/// The same with the walls' far ends open (`broken-walls-open`), where a chain can also walk
/// round a far end. Inputs as [`broken_walls`], of that sweep.
pub fn broken_walls_open(c: &Inputs) -> Result<Figure, Error> {
    broken_walls_of(c, false)
}

fn broken_walls_of(c: &Inputs, closed: bool) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    t.runs.need("barrier_outcome")?;
    let outcomes = ["passed", "trapped (stationary)", "moving, not passed"];
    let mut conditions = Vec::new();
    let mut order: Vec<usize> = (0..t.points.height()).collect();
    order.sort_by(|&a, &b| {
        let key = |r: usize| {
            (
                t.points.num(r, "linkbot0.theta_c"),
                t.points.num(r, "linkbot0.alpha_s"),
            )
        };
        let (ka, kb) = (key(a), key(b));
        ka.0.total_cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
    });
    for row in order {
        let point = t.points.num(row, "point");
        let mut k = [0usize; 3];
        let mut n = 0;
        for r in 0..t.runs.height() {
            if t.runs.num(r, "point") != point || t.runs.num(r, "status") != 0.0 {
                continue;
            }
            n += 1;
            // The runs table's `barrier_outcome`; a run without a gait counts as not passed
            // and not trapped.
            let i = match t.runs.text(r, "barrier_outcome") {
                "passed" => 0,
                "trapped" => 1,
                _ => 2,
            };
            k[i] += 1;
        }
        let w: Vec<(f64, f64, f64)> = k.iter().map(|&k| wilson(k, n)).collect();
        conditions.push(Condition {
            label: format!(
                "θc{} αs{}",
                fmt_num(t.points.num(row, "linkbot0.theta_c")),
                fmt_num(t.points.num(row, "linkbot0.alpha_s"))
            ),
            probabilities: w.iter().map(|x| x.0).collect(),
            lower: w.iter().map(|x| x.1).collect(),
            upper: w.iter().map(|x| x.2).collect(),
            n: Some(n),
        });
    }
    bottom_whiskers(&mut conditions);
    let runs = t.runs_per_point();
    let p = load_index(c.input(1)?, 0)?;
    let fig = StackedProbabilities {
        title: format!(
            "Broken walls (offset z = {}d{}): outcome per design ({runs} runs each)",
            fmt_num(p.wall_span_y() / p.d()),
            if closed {
                ", far ends closed"
            } else {
                ", far ends open"
            }
        ),
        x: Axis::dimensionless("design (θc, αs in degrees)"),
        y: prob_axis(),
        outcomes: outcomes.iter().map(|s| s.to_string()).collect(),
        conditions,
    };
    Ok(Figure::new(
        Plot::StackedProbabilities(fig),
        format!(
            "Outcomes at two overlapping broken walls{} for every (θc, αs): passed both walls within \
                  {} s, trapped (no passage, stationary gait) or still moving without passing, counted \
         from the runs table; whiskers: Wilson 95 % interval of passing. {}",
            if closed {
                " whose far ends meet the 45 cm arena (pipelines/scenes/broken-walls.toml: \
                 the only way past is round the lower wall's inner end, along the offset between \
                 the walls and out past the upper wall's inner end)"
            } else {
                " with open far ends (pipelines/scenes/broken-walls-open.toml: a chain can also walk \
                 round a far end, docs/claims.md)"
            },
            fmt_num(t.points.num(0, "duration_s")),
            size_note(runs, t.points.height(), true)
        ),
    ))
}

/// Inputs: `[tables/broken-walls-z]`: passage against the spacing z of the broken walls, one
/// series per design (the sweep varies theta_c with one alpha_s each). The lower wall lies on
/// y = 0, so the upper wall's y is the spacing z.
pub fn broken_walls_z(c: &Inputs) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    let design = |t: &Tables, tc: f64| {
        let alpha = (0..t.points.height())
            .find(|&r| t.points.num(r, "linkbot0.theta_c") == tc)
            .map_or(f64::NAN, |r| t.points.num(r, "linkbot0.alpha_s"));
        format!("({}°, {}°)", fmt_num(tc), fmt_num(alpha))
    };
    passage_against_length(
        &t,
        ("linkbot0.theta_c", &design),
        "wall.1.segment.0.1",
        "Broken walls: passage against spacing",
        "wall spacing z / d",
        LegendAt::Auto,
        "Probability that the whole link-bot gets past both broken walls",
        "against the spacing z between the walls in bot diameters",
        "for designs (theta_c, alpha_s)",
    )
}
