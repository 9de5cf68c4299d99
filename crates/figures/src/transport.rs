//! Fig 4A: transporting a mobile object, and enclosing it.

use crate::caption::*;
use crate::error::Error;
use crate::inputs::*;
use crate::parts::*;
use crate::{Figure, Inputs};
use linkbots_analysis::labels::read_labels;
use linkbots_report::{
    Axis, ChainSnapshot, Corner, Plot, Series, StackedProbabilities, Trajectories,
};

/// Inputs: `[tables/transport]`.
pub fn transport(c: &Inputs) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    transport_of(&t, "Transport of a disc", "", None)
}

/// The disc's mobility as a fourth axis (a model decision). Inputs: `[tables/transport-mobility]`.
pub fn transport_mobility(c: &Inputs) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    transport_of(
        &t,
        "Transport against the disc's mobility",
        "Against the disc's mobility μ (a fraction of a bot's; the model's default is 0.5, \
         docs/model.md), with the scene's disc d_obj = 2.67d = 4 cm throughout: ",
        Some(("object.0.mobility", "μ", "mobility μ")),
    )
}

/// A start offset to the side of the disc's centre line. Inputs: `[tables/transport-offset]`.
pub fn transport_offset(c: &Inputs) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    transport_of(
        &t,
        "Transport with an offset start",
        "With the chain starting x0 cm to the side of the disc's centre line (an off-centre \
         meeting, as in the paper's snapshots, instead of head-on): ",
        Some(("linkbot0.position.0", "x", "start offset x0 (cm)")),
    )
}

/// Table 1's object sizes, 1.5-15 cm. Inputs: `[tables/transport-size]`.
pub fn transport_size(c: &Inputs) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    transport_of(
        &t,
        "Transport of discs of 1.5-15 cm",
        "Over Table 1's object diameters d_obj = 1.5-15 cm: ",
        None,
    )
}

/// The transport classes of every point of a table as stacked bars; `extra` is a fourth swept
/// column (points.csv name, bar-label prefix, axis words), varying fastest.
fn transport_of(
    t: &Tables,
    title: &str,
    lead: &str,
    extra: Option<(&str, &str, &str)>,
) -> Result<Figure, Error> {
    t.points.need("p_push")?;
    if let Some((col, _, _)) = extra {
        t.points.need(col)?;
    }
    let classes = ["push", "pull", "pass", "wrap", "none"];
    let d = t.points.num(0, "physics.d");
    // The disc's size is a label part only where the sweep varies it.
    let sized = t.points.col("object.0.size").is_some();
    let mut conds = class_conditions(t, &classes, |r| {
        let mut label = format!(
            "N{} α{}",
            fmt_num(t.points.num(r, "linkbot0.n")),
            fmt_num(t.points.num(r, "linkbot0.alpha_s")),
        );
        if sized {
            label.push_str(&format!(
                " d{}",
                fmt_num(t.points.num(r, "object.0.size") / d)
            ));
        }
        if let Some((col, short, _)) = extra {
            label.push_str(&format!(" {short}{}", fmt_num(t.points.num(r, col))));
        }
        label
    });
    // Order by N, then alpha_s, then object size (then the extra column), so neighbouring bars
    // differ in one parameter.
    let mut idx: Vec<usize> = (0..conds.len()).collect();
    let key = |r: usize| {
        [
            t.points.num(r, "linkbot0.n"),
            t.points.num(r, "linkbot0.alpha_s"),
            if sized {
                t.points.num(r, "object.0.size")
            } else {
                0.0
            },
            extra.map_or(0.0, |(col, _, _)| t.points.num(r, col)),
        ]
    };
    idx.sort_by(|&a, &b| {
        let (ka, kb) = (key(a), key(b));
        ka.iter()
            .zip(&kb)
            .map(|(x, y)| x.total_cmp(y))
            .fold(std::cmp::Ordering::Equal, std::cmp::Ordering::then)
    });
    let mut sorted = Vec::new();
    for i in idx {
        // 27 bars: the ensemble size goes in the title, not above every bar.
        let mut c = std::mem::take(&mut conds[i]);
        c.n = None;
        sorted.push(c);
    }
    bottom_whiskers(&mut sorted);
    let runs = t.runs_per_point();
    let fig = StackedProbabilities {
        title: format!("{title} ({runs} runs per condition)"),
        x: Axis::dimensionless(
            ["chain N", "side spread αs (deg)"]
                .into_iter()
                .chain(sized.then_some("disc diameter d_obj / d"))
                .chain(extra.map(|(_, _, words)| words))
                .collect::<Vec<_>>()
                .join(", "),
        ),
        y: prob_axis(),
        outcomes: classes.iter().map(|s| s.to_string()).collect(),
        conditions: sorted,
    };
    Ok(Figure::new(
        Plot::StackedProbabilities(fig),
        format!(
            "{lead}Transport class of a mobile disc (push, pull, pass, wrap, or no contact) over the chain \
         length N, the side spread αs and the disc diameter d_obj (in bot diameters d = {} cm), \
                  θc = {}; whiskers: Wilson 95 % interval of push. Classes use the centre bot only \
         (`docs/analysis.md`, Transport). {}",
            fmt_num(d),
            deg(t.points.num(0, "linkbot0.theta_c")),
            size_note(runs, t.points.height(), true)
        ),
    ))
}

/// Fig 4A, push: chain snapshots and the disc's outline of a run both the eye and the
/// classifier call push. Inputs: `[tables/transport, runs/transport, data/labels/labels.csv]`.
pub fn transport_snapshots(c: &Inputs) -> Result<Figure, Error> {
    transport_snapshots_of(c, "push")
}

/// Fig 4A, pull (the disc carried backwards). Inputs as [`transport_snapshots`].
pub fn transport_snapshots_pull(c: &Inputs) -> Result<Figure, Error> {
    transport_snapshots_of(c, "pull")
}

/// Fig 4A, pass (the chain goes round the disc and on). Inputs as [`transport_snapshots`].
pub fn transport_snapshots_pass(c: &Inputs) -> Result<Figure, Error> {
    transport_snapshots_of(c, "pass")
}

/// Fig 4A, wrap (the chain stays wrapped round the disc). Inputs as [`transport_snapshots`].
pub fn transport_snapshots_wrap(c: &Inputs) -> Result<Figure, Error> {
    transport_snapshots_of(c, "wrap")
}

/// Snapshots of one run of transport class `class`: a labelled run that the eye and the
/// classifier both put in that class, so the picture shows what the label means. Of those, the
/// most telling: for push the disc carried farthest along the approach, for pull the farthest
/// backwards, for pass and wrap the earliest labelled seed.
fn transport_snapshots_of(c: &Inputs, class: &str) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    t.runs.need("transport")?;
    let labels = read_labels(c.input(2)?).map_err(Error::Analysis)?;
    let agreed = agreed_runs(&labels, &t, "transport", class, |r| {
        t.runs.text(r, "transport") == class
    });
    let shift = |point: i64, seed: i64| {
        run_row(&t, point, seed).map_or(f64::NAN, |r| t.runs.num(r, "object_displacement_cm"))
    };
    let score = |a: &(i64, i64, String)| match class {
        "push" => shift(a.0, a.1),
        "pull" => -shift(a.0, a.1),
        _ => -(a.1 as f64) - a.0 as f64 * 1e-6,
    };
    let (point, seed, id) = agreed
        .iter()
        .filter(|a| score(a).is_finite())
        .max_by(|a, b| score(a).total_cmp(&score(b)))
        .cloned()
        .ok_or_else(|| {
            Error::Data(format!(
                "transport-snapshots: no labelled run that the eye and the classifier both call {class}"
            ))
        })?;
    let pick = match class {
        "push" => "the one carried farthest along the approach",
        "pull" => "the one carried farthest backwards",
        _ => "the earliest seed",
    };
    let row = (0..t.points.height())
        .find(|&r| t.points.num(r, "point") == point as f64)
        .ok_or_else(|| {
            Error::Data(format!(
                "transport-snapshots: no point {point} in the points table"
            ))
        })?;
    let p = load_index(c.input(1)?, point as usize)?;
    let r = p
        .run_of_seed(seed)
        .ok_or_else(|| Error::Data(format!("{}: no seed {seed}", p.data.path.display())))?;
    let t_end = 9.0;
    let times = [0.0, 3.0, 6.0, 9.0];
    let snapshots = chain_snapshots(&p, seed, &times)?;
    let objects = times
        .iter()
        .filter_map(|&tt| p.object_outline(r, p.frame_at(tt), 0))
        .collect();
    let n = p.frame_at(t_end) + 1;
    let (ox, oy) = (0..n)
        .map(|f| {
            let o = p.data.object_at(r, f, 0);
            (o[0], o[1])
        })
        .unzip();
    let tracks = vec![
        p.centre_track(r, 0, t_end, "centre bot".into()),
        Series::new("disc centre", ox, oy),
    ];
    let fig = Trajectories {
        title: format!(
            "Transport: N = {}, αs = {}, d_obj = {} cm (seed {seed}, {class})",
            fmt_num(p.data.param("linkbot0.n")),
            deg(p.data.param("linkbot0.alpha_s")),
            fmt_num(t.points.num(row, "object.0.size")),
        ),
        tracks,
        objects,
        snapshots,
        ..plane()
    };
    Ok(Figure::new(
        Plot::Trajectories(fig),
        format!(
            "Transport class {class}: snapshots every 3 s (light to dark) of a link-bot (N = {}, θc = {}, \
         αs = {}) meeting a mobile disc of diameter {} cm, with the disc outline at the same \
         times and the tracks of the centre bot and the disc over {} s. The run is labelled \
         {class} by the classifier (disc displaced {:.1} cm along the approach) and by eye \
         (labelled run {id}, data/labels/labels.csv): of the {} labelled runs both call \
         {class}, {pick}.",
            fmt_num(p.data.param("linkbot0.n")),
            deg(p.data.param("linkbot0.theta_c")),
            deg(p.data.param("linkbot0.alpha_s")),
            fmt_num(t.points.num(row, "object.0.size")),
            fmt_num(t_end),
            shift(point, seed),
            agreed.len()
        ),
    ))
}

/// Inputs: `[tables/enclosure]`.
pub fn enclosure(c: &Inputs) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    t.points.need("object_shape")?;
    let classes = ["enclosure", "push", "pull", "pass", "none"];
    let mut conds = class_conditions(&t, &classes, |r| {
        t.points.text(r, "object_shape").to_string()
    });
    bottom_whiskers(&mut conds);
    let runs = t.runs_per_point();
    let fig = StackedProbabilities {
        title: format!(
            "Enclosure of shapes, N = {}, αs = {} ({runs} runs each)",
            fmt_num(t.points.num(0, "linkbot0.n")),
            deg(t.points.num(0, "linkbot0.alpha_s"))
        ),
        x: Axis::dimensionless("object shape"),
        y: prob_axis(),
        outcomes: classes.iter().map(|s| s.to_string()).collect(),
        conditions: conds,
    };
    Ok(Figure::new(
        Plot::StackedProbabilities(fig),
        format!(
            "Outcome when a long link-bot (N = {}, θc = {}, αs = {}) meets a mobile ellipse, square, \
         triangle, L or cross: enclosure (held between the arms for at least 80 % of the frames \
                  after contact), push, pull, pass or no contact; whiskers: Wilson 95 % interval of \
         enclosure. {}",
            fmt_num(t.points.num(0, "linkbot0.n")),
            deg(t.points.num(0, "linkbot0.theta_c")),
            deg(t.points.num(0, "linkbot0.alpha_s")),
            size_note(runs, t.points.height(), true)
        ),
    ))
}

/// Inputs: `[tables/enclosure, runs/enclosure]`.
pub fn enclosure_snapshots(c: &Inputs) -> Result<Figure, Error> {
    let t = Tables::read(c.input(0)?)?;
    let pts = load_all(c.input(1)?)?;
    let mut snapshots = Vec::new();
    let mut objects = Vec::new();
    let mut what = Vec::new();
    // A 3-column grid fits the 4:3 canvas at equal aspect far better than one row of five.
    let spacing = 16.0;
    for (k, p) in pts.iter().enumerate() {
        let shape = p
            .data
            .scene
            .objects
            .first()
            .map_or("object".to_string(), |o| o.kind.clone());
        // Prefer a full-track run classified as enclosure, so the picture shows the outcome.
        let point = p.data.index as f64;
        let class_of = |seed: i64| {
            (0..t.runs.height())
                .find(|&r| {
                    t.runs.num(r, "point") == point && t.runs.num(r, "seed_index") == seed as f64
                })
                .map(|r| t.runs.text(r, "transport").to_string())
                .unwrap_or_default()
        };
        let r = (0..p.full_runs())
            .find(|&r| class_of(p.data.seed_index[r]) == "enclosure")
            .unwrap_or(0);
        // The frame (after the 2 s approach) where the chain is closest around the object:
        // mean distance of its bots from the object's centroid.
        let closeness = |f: usize| {
            let o = p.data.object_at(r, f, 0);
            p.chain_at(r, f).map_or(f64::INFINITY, |(x, y)| {
                x.iter()
                    .zip(&y)
                    .map(|(a, b)| (a - o[0]).hypot(b - o[1]))
                    .sum::<f64>()
                    / x.len().max(1) as f64
            })
        };
        let from = p.frame_at(2.0);
        let f = (from..p.data.frames)
            .min_by(|&a, &b| closeness(a).total_cmp(&closeness(b)))
            .unwrap_or(from);
        let Some((x, y)) = p.chain_at(r, f) else {
            continue;
        };
        let Some(outline) = p.object_outline(r, f, 0) else {
            continue;
        };
        let o = p.data.object_at(r, f, 0);
        let (col, line) = ((k % 3) as f64, (k / 3) as f64);
        let (dx, dy) = (col * spacing - o[0], -line * spacing - o[1]);
        snapshots.push(ChainSnapshot {
            label: shape.clone(),
            x: x.iter().map(|v| v + dx).collect(),
            y: y.iter().map(|v| v + dy).collect(),
            diameter: p.d(),
        });
        objects.push(outline.iter().map(|(a, b)| (a + dx, b + dy)).collect());
        what.push(format!(
            "{shape}: seed {} ({}) at t = {} s",
            p.data.seed_index[r],
            class_of(p.data.seed_index[r]),
            fmt_num(p.data.time[f])
        ));
    }
    if snapshots.is_empty() {
        return Err(Error::Data(
            "enclosure: no full-chain tracks to draw".into(),
        ));
    }
    let first = &pts[0];
    let fig = Trajectories {
        title: "Enclosure: the chain closest around each shape".into(),
        x: cm("x (shapes side by side)"),
        y: cm("y (shapes side by side)"),
        objects,
        snapshots,
        legend: Corner::LowerRight,
        ..Default::default()
    };
    Ok(Figure::new(
        Plot::Trajectories(fig),
        format!(
            "The link-bot (N = {}, αs = {}) and each object at the frame after 2 s where the chain's \
         bots are on average closest to the object's centroid, each panel centred on its object \
         and laid out on a grid ({spacing} cm apart); a full-track run classified as enclosure \
         where there is one: {}. Full-chain tracks: {} of the {} runs per shape.",
            fmt_num(first.data.param("linkbot0.n")),
            deg(first.data.param("linkbot0.alpha_s")),
            what.join("; "),
            first.full_runs(),
            first.data.runs
        ),
    ))
}
