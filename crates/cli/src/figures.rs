//! The paper's figures: analysis tables and ensemble point files turned into `linkbots_report`
//! figure data.
//!
//! This wiring lives in the binary because it is the only crate allowed to depend on both the
//! analysis (which knows tables and point files) and the report crate (which knows only plain
//! columns). Every figure is a function from its input directories to a written PNG + SVG and a
//! caption; the caption says which paper figure it corresponds to and how many runs it shows,
//! counted from the data rather than from the manifest, so a caption cannot disagree with its
//! figure.
//!
//! Tables are read from the CSV files `linkbots analyze` writes (a small parser below) rather
//! than through polars: the figures need a handful of columns, and the CSV is the documented,
//! human-readable form of every table (`docs/analysis.md`).

use linkbots_analysis::labels::{Label, read_labels};
use linkbots_analysis::point::{PointData, load, point_files};
use linkbots_analysis::series::{v_angle_deg, wall_velocity, windowed_speed};
use linkbots_analysis::stats::wilson;
use linkbots_h5::{Attr, H5Reader};
use linkbots_report::{
    Axis, ChainSnapshot, Condition, Corner, ErrorFloor, ErrorSeries, LogLogMsd, Panel, PhaseCell,
    PhaseDiagram, Series, StackedProbabilities, Style, TimeSeries, Trajectories, WorkCurve,
    WorkPrecision,
};
use linkbots_sim::scene::{Scene, Wall};
use std::path::{Path, PathBuf};

use crate::scene_draw::{self, clip_walls};

/// Below this many runs per point a probability figure cannot resolve differences between
/// conditions (a Wilson interval at p = 0.5 is about +-0.2 wide at 16 runs), and the caption
/// says so rather than letting a reader see a trend in noise.
const FEW_RUNS: usize = 100;

/// What a figure function needs: its input directories (as declared by the stage, in order)
/// and where to write. The profile is added to the caption by [`make`].
pub struct Ctx<'a> {
    /// Input paths of the stage, absolute.
    pub inputs: &'a [PathBuf],
    /// Output directory of the PNG / SVG / caption.
    pub dir: &'a Path,
    /// File stem of the outputs.
    pub stem: &'a str,
}

impl Ctx<'_> {
    fn input(&self, k: usize) -> Result<&Path, String> {
        self.inputs.get(k).map(PathBuf::as_path).ok_or_else(|| {
            format!(
                "figure {} needs at least {} input(s), the stage declares {}",
                self.stem,
                k + 1,
                self.inputs.len()
            )
        })
    }
}

/// A figure generator: writes the figure and returns its caption (markdown, one paragraph).
type Make = fn(&Ctx) -> Result<String, String>;

/// Every figure by name, in the order of the index page. The second column is the paper figure.
const FIGURES: &[(&str, &str, Make)] = &[
    ("free-bot-trajectory", "Fig 2A", free_bot_trajectory),
    ("free-bot-speed", "Fig 2A", free_bot_speed),
    ("free-bot-msd", "Fig 2A", free_bot_msd),
    ("relaxation-snapshots", "Fig 2B", relaxation_snapshots),
    ("relaxation-angle", "Fig 2B", relaxation_angle),
    ("gait-traces", "Fig 2C ii", gait_traces),
    ("gait-phase", "Fig 2C iii", gait_phase),
    ("gait-n-l", "Fig 2C iii (N, L)", gait_n_l),
    ("gap-trajectories", "Fig 3A", gap_trajectories),
    ("gap-passage", "Fig 3A", gap_passage),
    ("channel-trajectories", "Fig 3B", channel_trajectories),
    ("channel-speed", "Fig 3B", channel_speed),
    (
        "broken-walls-trajectories",
        "Fig 3C",
        broken_walls_trajectories,
    ),
    ("broken-walls", "Fig 3C", broken_walls),
    ("broken-walls-z", "Fig 3C (spacing z)", broken_walls_z),
    ("curved-trajectories", "Fig 3D", curved_trajectories),
    (
        "curved-three-trajectories",
        "Fig 3D (three curvatures)",
        curved_trajectories,
    ),
    ("curved-leaving", "Fig 3D", curved_leaving),
    ("transport", "Fig 4A", transport),
    ("transport-snapshots", "Fig 4A", transport_snapshots),
    ("enclosure", "Fig 4A (enclosure)", enclosure),
    (
        "enclosure-snapshots",
        "Fig 4A (enclosure)",
        enclosure_snapshots,
    ),
    ("two-linkbots-competitive", "Fig 4B", two_competitive),
    ("two-linkbots-cooperative", "Fig 4B", two_cooperative),
    ("two-linkbots-outcomes", "Fig 4B", two_outcomes),
    ("accuracy-wall-speed", "accuracy", accuracy_wall_speed),
    ("accuracy-msd", "accuracy", accuracy_msd),
    ("performance", "performance", performance),
];

/// The names `figure = "..."` accepts.
pub fn names() -> Vec<&'static str> {
    FIGURES.iter().map(|f| f.0).collect()
}

/// Runs figure `name` for a `figure` stage. `outs` must be `DIR/STEM.png`, `DIR/STEM.svg` and
/// `DIR/STEM.md` (the caption, read by the `index` stage), in any order.
pub fn make(name: &str, inputs: &[PathBuf], outs: &[PathBuf], profile: &str) -> Result<(), String> {
    let Some((_, paper, f)) = FIGURES.iter().find(|f| f.0 == name) else {
        return Err(format!(
            "unknown figure \"{name}\"; known: {}",
            names().join(", ")
        ));
    };
    let png = outs
        .iter()
        .find(|o| o.extension().is_some_and(|e| e == "png"))
        .ok_or_else(|| format!("figure {name}: the stage must declare a .png output"))?;
    let dir = png.parent().unwrap_or(Path::new("."));
    let stem = png
        .file_stem()
        .and_then(|s| s.to_str())
        .ok_or_else(|| format!("figure {name}: {} has no file name", png.display()))?;
    let want: Vec<PathBuf> = ["png", "svg", "md"]
        .iter()
        .map(|e| dir.join(format!("{stem}.{e}")))
        .collect();
    let mut got = outs.to_vec();
    got.sort();
    let mut w = want.clone();
    w.sort();
    if got != w {
        return Err(format!(
            "figure {name}: outputs must be exactly {} (the figure, its SVG and its caption)",
            want.iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let ctx = Ctx { inputs, dir, stem };
    let caption = f(&ctx)?;
    let text = format!("<!-- {paper} -->\n**{paper}.** {caption} Profile `{profile}`.\n");
    write_atomic(&want[2], &text)
}

/// Writes the index page `reports/README.md` from the caption files of the figure stages: every
/// figure as a markdown image link (relative to the page) with its caption.
pub fn index(captions: &[PathBuf], out: &Path, profile: &str) -> Result<(), String> {
    let base = out.parent().unwrap_or(Path::new("."));
    let mut text = format!(
        "# Figures\n\nGenerated by `linkbots reproduce --profile {profile}` (stage `index` of \
         `pipelines/paper.toml`); do not edit by hand. Each figure is a PNG with an SVG next to \
         it; the caption gives the paper figure and the ensemble size read from the data. The \
         `paper` profile (1000 seeds per point) writes the same layout.\n\nTables behind the \
         figures: `reports/tables/<ensemble>/*.csv` (columns in `docs/analysis.md`).\n"
    );
    for c in captions {
        let body = std::fs::read_to_string(c)
            .map_err(|e| format!("{}: cannot read caption: {e}", c.display()))?;
        let stem = c
            .file_stem()
            .and_then(|s| s.to_str())
            .ok_or_else(|| format!("{}: no file name", c.display()))?;
        let png = c.with_extension("png");
        let rel = png.strip_prefix(base).unwrap_or(&png);
        let svg = c.with_extension("svg");
        let rel_svg = svg.strip_prefix(base).unwrap_or(&svg);
        let body: String = body
            .lines()
            .filter(|l| !l.starts_with("<!--"))
            .collect::<Vec<_>>()
            .join("\n");
        text.push_str(&format!(
            "\n## {stem}\n\n![{stem}]({})\n\n{} ([SVG]({}))\n",
            rel.display(),
            body.trim(),
            rel_svg.display()
        ));
    }
    write_atomic(out, &text)
}

fn write_atomic(path: &Path, text: &str) -> Result<(), String> {
    let tmp = path.with_extension("partial");
    std::fs::write(&tmp, text)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| format!("{}: cannot write: {e}", path.display()))
}

fn render(r: Result<Vec<PathBuf>, linkbots_report::ReportError>) -> Result<(), String> {
    r.map(|_| ()).map_err(|e| e.to_string())
}

// ---------------------------------------------------------------------------------------------
// Reading tables and point files
// ---------------------------------------------------------------------------------------------

/// A CSV table as written by polars: a header line, comma-separated cells, quotes around cells
/// that contain commas or quotes. An empty cell is null (read as NaN by [`Csv::num`]).
struct Csv {
    path: PathBuf,
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Csv {
    fn read(path: &Path) -> Result<Csv, String> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            format!(
                "{}: cannot read table ({e}); run the analyze stage first",
                path.display()
            )
        })?;
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header = lines
            .next()
            .map(linkbots_analysis::csv::split_line)
            .ok_or_else(|| format!("{}: empty table", path.display()))?;
        let rows = lines.map(linkbots_analysis::csv::split_line).collect();
        Ok(Csv {
            path: path.to_path_buf(),
            header,
            rows,
        })
    }

    fn col(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    fn need(&self, name: &str) -> Result<usize, String> {
        self.col(name).ok_or_else(|| {
            format!(
                "{}: no column `{name}` (does the analysis apply to this ensemble?)",
                self.path.display()
            )
        })
    }

    /// Cell as a number; NaN when null, missing or not a number.
    fn num(&self, row: usize, name: &str) -> f64 {
        self.col(name)
            .and_then(|c| self.rows.get(row)?.get(c))
            .and_then(|s| s.parse::<f64>().ok())
            .unwrap_or(f64::NAN)
    }

    fn text(&self, row: usize, name: &str) -> &str {
        self.col(name)
            .and_then(|c| self.rows.get(row)?.get(c))
            .map_or("", String::as_str)
    }
}

/// The `points` and `runs` tables of one tables directory.
struct Tables {
    points: Csv,
    runs: Csv,
}

impl Tables {
    fn read(dir: &Path) -> Result<Tables, String> {
        Ok(Tables {
            points: Csv::read(&dir.join("points.csv"))?,
            runs: Csv::read(&dir.join("runs.csv"))?,
        })
    }

    /// Runs per point (the smallest over points, which is what limits the intervals).
    fn runs_per_point(&self) -> usize {
        (0..self.points.rows.len())
            .map(|r| self.points.num(r, "runs"))
            .filter(|v| v.is_finite())
            .fold(f64::INFINITY, f64::min)
            .max(0.0) as usize
    }
}

/// One point file with the scene it ran (for walls, objects and chain parameters).
struct Point {
    data: PointData,
    scene: Scene,
    /// Centre spread alpha_c of chain 0 (deg): the neutral V is 2 alpha_c.
    alpha_c: f64,
}

fn load_point(path: &Path) -> Result<Point, String> {
    let data = load(path)?;
    let r = H5Reader::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let text = match r.attr("", "scene_text") {
        Ok(Attr::Str(s)) => s,
        _ => return Err(format!("{}: no scene_text attribute", path.display())),
    };
    let scene = linkbots_scene::parse(&text, &path.display().to_string(), "point")
        .map_err(|e| e.to_string())?;
    let alpha_c = match r.attr("parameters", "linkbot0.alpha_c") {
        Ok(Attr::F64(v)) => v,
        _ => f64::NAN,
    };
    Ok(Point {
        data,
        scene,
        alpha_c,
    })
}

fn load_all(dir: &Path) -> Result<Vec<Point>, String> {
    point_files(dir)?.iter().map(|p| load_point(p)).collect()
}

/// Point file `index` of an ensemble directory.
fn load_index(dir: &Path, index: usize) -> Result<Point, String> {
    load_point(&dir.join(format!("point-{index:04}.h5")))
}

impl Point {
    fn d(&self) -> f64 {
        self.scene.physics.d
    }

    /// Run row of a seed index.
    fn run_of_seed(&self, seed: i64) -> Option<usize> {
        self.data.seed_index.iter().position(|&s| s == seed)
    }

    /// Frame index of time t (clamped).
    fn frame_at(&self, t: f64) -> usize {
        let dt = self.data.frame_dt();
        if dt.is_nan() || dt <= 0.0 {
            return 0;
        }
        ((t / dt).round().max(0.0) as usize).min(self.data.frames.saturating_sub(1))
    }

    /// Centre track of `chain` in run `r` up to time `t_max`.
    fn centre_track(&self, r: usize, chain: usize, t_max: f64, label: String) -> Series {
        let n = self.frame_at(t_max) + 1;
        let (x, y) = (0..n.min(self.data.frames))
            .map(|f| {
                let c = self.data.centre_at(r, f, chain);
                (c[0], c[1])
            })
            .unzip();
        Series::new(label, x, y)
    }

    /// Every bot of chain 0 in full-track run `r` at frame `f`, when full tracks exist.
    fn chain_at(&self, r: usize, f: usize) -> Option<(Vec<f64>, Vec<f64>)> {
        let (full, n, v) = self.data.full0.as_ref()?;
        if r >= *full || f >= self.data.frames {
            return None;
        }
        let (x, y): (Vec<f64>, Vec<f64>) = (0..*n)
            .map(|b| {
                let i = ((r * self.data.frames + f) * n + b) * 2;
                (v[i], v[i + 1])
            })
            .unzip();
        if x.iter().chain(&y).all(|v| v.is_finite()) {
            Some((x, y))
        } else {
            None
        }
    }

    fn snapshot(&self, r: usize, t: f64, label: String) -> Option<ChainSnapshot> {
        let f = self.frame_at(t);
        let (x, y) = self.chain_at(r, f)?;
        Some(ChainSnapshot {
            label,
            x,
            y,
            diameter: self.d(),
        })
    }

    fn full_runs(&self) -> usize {
        self.data.full0.as_ref().map_or(0, |f| f.0)
    }

    /// Walls as polylines.
    fn walls(&self) -> Vec<Vec<(f64, f64)>> {
        scene_draw::wall_polylines(&self.scene)
    }

    /// Outline of object `o` at frame `f` of run `r` (body shape moved to the recorded pose).
    fn object_outline(&self, r: usize, f: usize, o: usize) -> Option<Vec<(f64, f64)>> {
        let spec = self.scene.objects.get(o)?;
        if o >= self.data.objects {
            return None;
        }
        scene_draw::object_outline(&spec.shape, self.data.object_at(r, f, o))
    }
}

/// The runs-table row of (point, seed).
fn run_row(t: &Tables, point: i64, seed: i64) -> Option<usize> {
    (0..t.runs.rows.len()).find(|&r| {
        t.runs.num(r, "point") == point as f64 && t.runs.num(r, "seed_index") == seed as f64
    })
}

/// Runs of `sweep` that the labelled set (`data/labels/labels.csv`, labelled by eye, blind to
/// the classifiers) puts in `class` and that the classifier, through the runs table, puts there
/// too: `(point, seed, label id)`. A figure that shows an example of a class shows one of these.
fn agreed_runs(
    labels: &[Label],
    tables: &Tables,
    sweep: &str,
    class: &str,
    machine: impl Fn(usize) -> bool,
) -> Vec<(i64, i64, String)> {
    labels
        .iter()
        .filter(|l| l.sweep == sweep && l.label == class)
        .filter_map(|l| {
            let row = run_row(tables, l.point, l.seed)?;
            machine(row).then(|| (l.point, l.seed, l.id.clone()))
        })
        .collect()
}

/// Every bot of chain 0 of seed `seed` of a point file at the given times: recorded full
/// tracks where the file has them, otherwise the run simulated again bit-identically
/// (`linkbots_analysis::replay`).
fn chain_snapshots(p: &Point, seed: i64, times: &[f64]) -> Result<Vec<ChainSnapshot>, String> {
    let run = linkbots_analysis::replay::load_run(&p.data.path, seed as u64, false)?;
    let n = p.scene.linkbots.first().map_or(0, |l| l.n);
    Ok(times
        .iter()
        .filter_map(|&t| {
            let f = p.frame_at(t);
            let bots = run.bots.get(f)?;
            let (x, y): (Vec<f64>, Vec<f64>) = bots[..n.min(bots.len())]
                .iter()
                .map(|q| (q[0], q[1]))
                .unzip();
            x.iter().all(|v| v.is_finite()).then(|| ChainSnapshot {
                label: format!("t = {} s", fmt_num(p.data.time[f])),
                x,
                y,
                diameter: p.d(),
            })
        })
        .collect())
}

/// Bounding box of tracks and snapshots, padded by `pad` cm.
fn extent(tracks: &[Series], snaps: &[ChainSnapshot], pad: f64) -> (f64, f64, f64, f64) {
    let mut b = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    let pts = tracks
        .iter()
        .flat_map(|t| t.x.iter().zip(&t.y))
        .chain(snaps.iter().flat_map(|s| s.x.iter().zip(&s.y)));
    for (&x, &y) in pts {
        if x.is_finite() && y.is_finite() {
            b = (b.0.min(x), b.1.max(x), b.2.min(y), b.3.max(y));
        }
    }
    (b.0 - pad, b.1 + pad, b.2 - pad, b.3 + pad)
}

fn cm(name: &str) -> Axis {
    Axis::new(name, "cm")
}

fn prob_axis() -> Axis {
    Axis::dimensionless("probability")
}

/// The caption sentence about the ensemble size, with a warning when it is too small to show a
/// trend between conditions.
fn size_note(runs: usize, points: usize, trend: bool) -> String {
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

fn deg(v: f64) -> String {
    format!("{}°", fmt_num(v))
}

fn fmt_num(v: f64) -> String {
    let r = (v * 100.0).round() / 100.0;
    if (r - r.round()).abs() < 1e-9 {
        format!("{}", r.round() as i64)
    } else {
        format!("{r}")
    }
}

// ---------------------------------------------------------------------------------------------
// Fig 2A: the single bot
// ---------------------------------------------------------------------------------------------

/// Inputs: `[tables/free-bot, runs/free-bot]`.
fn free_bot_trajectory(c: &Ctx) -> Result<String, String> {
    let p = load_index(c.input(1)?, 0)?;
    let k = p.data.runs.min(4);
    let tracks: Vec<Series> = (0..k)
        .map(|r| {
            p.centre_track(
                r,
                0,
                p.data.duration(),
                format!("seed {}", p.data.seed_index[r]),
            )
        })
        .collect();
    let fig = Trajectories {
        title: "Single bot in the 45 cm arena".into(),
        x: cm("x"),
        y: cm("y"),
        tracks,
        walls: p.walls(),
        legend: Corner::Auto,
        ..Default::default()
    };
    render(linkbots_report::trajectories(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "Trajectories of a single self-propelled bot (v0 = {} cm/s) in the circular arena of \
         radius 22.5 cm over {} s: {k} of the {} runs of the ensemble (dot = start). The bot runs \
         straight between reorientations and slides along the arena wall.",
        fmt_num(p.data.param("physics.v0")),
        fmt_num(p.data.duration()),
        p.data.runs
    ))
}

fn free_bot_speed(c: &Ctx) -> Result<String, String> {
    let p = load_index(c.input(1)?, 0)?;
    let dt = p.data.frame_dt();
    // 0.1 s windows: long enough to average the translational noise (sqrt(2 D_t / 0.1 s) ~
    // 0.6 cm/s), short against the reorientation time 1/D_r = 0.5 s.
    let w = ((0.1 / dt).round() as usize).max(1);
    let mut lines = Vec::new();
    for r in 0..p.data.runs.min(2) {
        let (t, v) = windowed_speed(&p.data, r, 0, w);
        lines.push(Series::new(format!("seed {}", p.data.seed_index[r]), t, v));
    }
    let ok: Vec<usize> = (0..p.data.runs)
        .filter(|&r| p.data.status[r] == 0)
        .collect();
    let (t0, _) = windowed_speed(&p.data, 0, 0, w);
    let mut mean = vec![0.0; t0.len()];
    for &r in &ok {
        let (_, v) = windowed_speed(&p.data, r, 0, w);
        for (m, x) in mean.iter_mut().zip(v) {
            *m += x / ok.len() as f64;
        }
    }
    lines.push(Series::new(
        format!("mean of {} runs", ok.len()),
        t0.clone(),
        mean,
    ));
    let v0 = p.data.param("physics.v0");
    lines.push(Series::new(
        "v0",
        vec![0.0, p.data.duration()],
        vec![v0, v0],
    ));
    let fig = TimeSeries {
        title: "Single bot: speed over time".into(),
        x: Axis::new("time t", "s"),
        panels: vec![Panel {
            y: Axis::new("speed |Δr|/Δt over 0.1 s", "cm/s"),
            lines,
            legend: Corner::LowerRight,
            ..Default::default()
        }],
    };
    render(linkbots_report::time_series(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "Speed of the free bot, |Δr|/Δt over 0.1 s windows, for two runs and the mean over all \
         {} ok runs, with the self-propulsion speed v0 = {} cm/s. The speed stays near v0 in the \
         open and drops when the bot slides along the arena wall; the mean sags once most bots \
         have reached the wall.",
        ok.len(),
        fmt_num(v0)
    ))
}

fn free_bot_msd(c: &Ctx) -> Result<String, String> {
    let dir = c.input(0)?;
    let msd = Csv::read(&dir.join("msd.csv"))?;
    let t = Tables::read(dir)?;
    for k in ["lag_s", "msd", "msd_se"] {
        msd.need(k)?;
    }
    let rows: Vec<usize> = (0..msd.rows.len())
        .filter(|&r| msd.num(r, "point") == 0.0)
        .collect();
    let lag: Vec<f64> = rows.iter().map(|&r| msd.num(r, "lag_s")).collect();
    let y: Vec<f64> = rows.iter().map(|&r| msd.num(r, "msd")).collect();
    let se: Vec<f64> = rows.iter().map(|&r| msd.num(r, "msd_se")).collect();
    let runs = rows.first().map_or(0.0, |&r| msd.num(r, "runs"));
    let (v0, d_t, d_r) = (
        t.points.num(0, "physics.v0"),
        t.points.num(0, "physics.d_t"),
        t.points.num(0, "physics.d_r"),
    );
    // The active-Brownian MSD of the model's parameters (not a fit: the arena wall makes the
    // analysis skip the fit, and the point of the figure is where the wall bends the curve).
    let (lo, hi) = (
        lag.iter().copied().fold(f64::INFINITY, f64::min),
        lag.iter().copied().fold(0.0, f64::max),
    );
    let ax: Vec<f64> = (0..=100)
        .map(|i| lo * (hi / lo).powf(i as f64 / 100.0))
        .collect();
    let ay: Vec<f64> = ax
        .iter()
        .map(|&t| 4.0 * d_t * t + 2.0 * v0 * v0 / (d_r * d_r) * (d_r * t + (-d_r * t).exp() - 1.0))
        .collect();
    let fig = LogLogMsd {
        title: "Single bot: mean squared displacement".into(),
        x: Axis::new("lag time τ", "s"),
        y: Axis::new("MSD ⟨Δr²⟩", "cm²"),
        series: vec![ErrorSeries::symmetric(
            format!("simulation ({} runs, ±1 SE)", runs as usize),
            lag,
            y,
            &se,
        )],
        analytic: Some(Series::new(
            format!(
                "active Brownian, v0 = {}, D_r = {}, D_t = {}",
                fmt_num(v0),
                fmt_num(d_r),
                fmt_num(d_t)
            ),
            ax,
            ay,
        )),
        guides: true,
        legend: Corner::UpperLeft,
    };
    render(linkbots_report::loglog_msd(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "Windowed MSD of the free bot's centre with ±1 standard error across {} runs, slope-2 \
         (ballistic) and slope-1 (diffusive) guides, and the analytic active-Brownian MSD of the \
         model parameters (v0 = {} cm/s, D_r = {} rad²/s, D_t = {} cm²/s). The simulation \
         follows the analytic curve through the ballistic regime and falls below it at long lags, \
         where the 22.5 cm arena confines the bot.",
        runs as usize,
        fmt_num(v0),
        fmt_num(d_r),
        fmt_num(d_t)
    ))
}

// ---------------------------------------------------------------------------------------------
// Fig 2B: relaxation to the neutral V
// ---------------------------------------------------------------------------------------------

/// Chain 0 of run `r` at frame `f` in the link-bot frame: centre bot at the origin, its heading
/// along +y, so shapes at different times overlay although the chain moves.
fn body_frame(p: &Point, r: usize, f: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    let (x, y) = p.chain_at(r, f)?;
    let c = p.data.centre_at(r, f, 0);
    let rot = std::f64::consts::FRAC_PI_2 - c[2];
    let (s, co) = rot.sin_cos();
    let k = x.len() / 2;
    let (cx, cy) = (x[k], y[k]);
    Some(
        x.iter()
            .zip(&y)
            .map(|(&a, &b)| {
                let (dx, dy) = (a - cx, b - cy);
                (co * dx - s * dy, s * dx + co * dy)
            })
            .unzip(),
    )
}

/// Bot positions as points, from their coordinate columns.
fn xy(x: &[f64], y: &[f64]) -> Vec<[f64; 2]> {
    x.iter().zip(y).map(|(&a, &b)| [a, b]).collect()
}

/// Inputs: `[runs/relaxation]`.
fn relaxation_snapshots(c: &Ctx) -> Result<String, String> {
    let p = load_index(c.input(0)?, 0)?;
    if p.full_runs() == 0 {
        return Err(format!(
            "{}: no full-chain tracks (full_tracks = 0)",
            p.data.path.display()
        ));
    }
    // The full-track run that starts farthest from the neutral V shows the relaxation best;
    // chosen from the data so a different ensemble still gets a telling picture.
    let v = 2.0 * p.alpha_c;
    let dev = |r: usize| {
        p.chain_at(r, 0)
            .map_or(0.0, |(x, y)| (v_angle_deg(&xy(&x, &y)) - v).abs())
    };
    let run = (0..p.full_runs())
        .max_by(|&a, &b| dev(a).total_cmp(&dev(b)))
        .unwrap_or(0);
    let times = [0.0, 0.1, 0.3, 1.0];
    let snapshots: Vec<ChainSnapshot> = times
        .iter()
        .filter_map(|&t| {
            let f = p.frame_at(t);
            let (x, y) = body_frame(&p, run, f)?;
            Some(ChainSnapshot {
                label: format!("t = {} s", fmt_num(p.data.time[f])),
                x,
                y,
                diameter: p.d(),
            })
        })
        .collect();
    let fig = Trajectories {
        title: "Relaxation to the neutral V (link-bot frame)".into(),
        x: cm("x across the heading"),
        y: cm("y along the heading"),
        snapshots,
        legend: Corner::Auto,
        ..Default::default()
    };
    render(linkbots_report::trajectories(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "Snapshots of one link-bot (N = {}, θc = {}, αs = {}) started from a random shape, in its \
         own frame (centre bot at the origin, heading up), light to dark in time: the chain \
         folds into the neutral V (V angle 2αc = {}) within a fraction of a second. Seed {}, the \
         one of the {} full-chain tracks of the {}-run ensemble that starts farthest from the \
         neutral V angle ({} off).",
        fmt_num(p.data.param("linkbot0.n")),
        deg(p.data.param("linkbot0.theta_c")),
        deg(p.data.param("linkbot0.alpha_s")),
        deg(v),
        p.data.seed_index[run],
        p.full_runs(),
        p.data.runs,
        deg(dev(run))
    ))
}

fn relaxation_angle(c: &Ctx) -> Result<String, String> {
    let p = load_index(c.input(0)?, 0)?;
    let full = p.full_runs();
    if full == 0 {
        return Err(format!(
            "{}: no full-chain tracks (full_tracks = 0)",
            p.data.path.display()
        ));
    }
    // The first 3 s: relaxation is over well before, and the rest is a flat line.
    let last = p.frame_at(3.0);
    let v = 2.0 * p.alpha_c;
    // The reference line first, so every run keeps its own palette colour after it.
    let mut lines = vec![Series::new(
        format!("neutral V, 2αc = {}", deg(v)),
        vec![0.0, p.data.time[last]],
        vec![v, v],
    )];
    // Seven runs: with the reference line that is the palette's eight colours, none repeated.
    for r in 0..full.min(7) {
        let (t, a): (Vec<f64>, Vec<f64>) = (0..=last)
            .filter_map(|f| {
                let (x, y) = p.chain_at(r, f)?;
                Some((p.data.time[f], v_angle_deg(&xy(&x, &y))))
            })
            .unzip();
        lines.push(Series::new(format!("seed {}", p.data.seed_index[r]), t, a));
    }
    let fig = TimeSeries {
        title: "Relaxation of the V angle from random shapes".into(),
        x: Axis::new("time t", "s"),
        panels: vec![Panel {
            y: Axis::new("V angle at the centre bot", "deg"),
            lines,
            legend: Corner::UpperRight,
            ..Default::default()
        }],
    };
    render(linkbots_report::time_series(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "V angle at the centre bot against time for {} of the {full} full-chain tracks (random initial \
         shapes, shape jitter 25°), with the neutral angle 2αc = {}: every run settles into the \
         breathing band around the neutral V within about a second.",
        full.min(7),
        deg(v)
    ))
}

// ---------------------------------------------------------------------------------------------
// Fig 2C: gaits at a wall
// ---------------------------------------------------------------------------------------------

const GAITS: [&str; 3] = ["translation", "oscillation", "stationary"];

/// Inputs: `[tables/gaits-phase, runs/gaits-phase, data/labels/labels.csv]`.
fn gait_traces(c: &Ctx) -> Result<String, String> {
    let t = Tables::read(c.input(0)?)?;
    t.runs.need("gait")?;
    t.runs.need("osc_period_s")?;
    let duration = t.points.num(0, "duration_s");
    let labels = read_labels(c.input(2)?)?;
    let mut panels = Vec::new();
    let mut picked = Vec::new();
    for g in GAITS {
        // A labelled run that the eye and the classifier both put in this gait, at the point
        // where the gait is most frequent; an oscillation must show three periods in the run.
        let p_of = |point: i64| {
            (0..t.points.rows.len())
                .find(|&r| t.points.num(r, "point") == point as f64)
                .map_or(0.0, |r| t.points.num(r, &format!("p_{g}")))
        };
        let agreed = agreed_runs(&labels, &t, "gaits-phase", g, |r| {
            t.runs.text(r, "gait") == g
                && (g != "oscillation" || 3.0 * t.runs.num(r, "osc_period_s") <= duration)
        });
        let Some((point, seed, id)) = agreed
            .iter()
            .max_by(|a, b| p_of(a.0).total_cmp(&p_of(b.0)).then(b.1.cmp(&a.1)))
            .cloned()
        else {
            continue;
        };
        let p = load_index(c.input(1)?, point as usize)?;
        let r = p
            .run_of_seed(seed)
            .ok_or_else(|| format!("{}: no seed {seed}", p.data.path.display()))?;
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
        return Err("gaits: no classified run in the runs table".into());
    }
    let n = panels.len();
    let fig = TimeSeries {
        title: "Three gaits at a wall: centre-bot velocity along the wall".into(),
        x: Axis::new("time t", "s"),
        panels,
    };
    render(linkbots_report::time_series(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    let missing = if n < 3 {
        format!(
            " Only {n} of the three gaits have a labelled run the classifier agrees with in this \
             ensemble ({} runs per point).",
            t.runs_per_point()
        )
    } else {
        String::new()
    };
    Ok(format!(
        "Velocity of the centre bot along the wall (position smoothed over 0.5 s, then \
         differentiated) for one run of each gait ({}): a run of the labelled set \
         (data/labels/labels.csv) that the eye and the classifier both put in that gait, at the \
         (θc, αs) where the gait is most frequent; the oscillation example has a period of at \
         most a third of the {} s run. Translation: a steady drift; oscillation: reversals; \
         stationary: the chain pushes into the wall and stays put.{missing}",
        picked.join("; "),
        fmt_num(duration)
    ))
}

fn phase_fig(
    c: &Ctx,
    title: String,
    x: Axis,
    y: Axis,
    cells: Vec<PhaseCell>,
) -> Result<(), String> {
    let fig = PhaseDiagram {
        title,
        x,
        y,
        classes: GAITS.iter().map(|s| s.to_string()).collect(),
        cells,
    };
    render(linkbots_report::phase_diagram(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))
}

fn gait_phase(c: &Ctx) -> Result<String, String> {
    let dir = c.input(0)?;
    let ph = Csv::read(&dir.join("phase.csv"))?;
    let t = Tables::read(dir)?;
    ph.need("linkbot0.theta_c")?;
    let cells: Vec<PhaseCell> = (0..ph.rows.len())
        .map(|r| PhaseCell {
            x: ph.num(r, "linkbot0.theta_c"),
            y: ph.num(r, "linkbot0.alpha_s"),
            probabilities: GAITS.iter().map(|g| ph.num(r, &format!("p_{g}"))).collect(),
        })
        .collect();
    let runs = (0..ph.rows.len())
        .map(|r| ph.num(r, "runs"))
        .fold(f64::INFINITY, f64::min) as usize;
    let (n, ts) = (
        t.points.num(0, "linkbot0.n"),
        t.points.num(0, "linkbot0.theta_s"),
    );
    phase_fig(
        c,
        format!(
            "Gait probabilities, N = {}, θs = {} ({runs} runs per cell)",
            fmt_num(n),
            deg(ts)
        ),
        Axis::new("centre notch angle θc", "deg"),
        Axis::new("side spread αs", "deg"),
        cells,
    )?;
    Ok(format!(
        "Phase diagram of the gaits at a wall over (θc, αs) at θs = {}, N = {}: each cell is a \
         stacked bar of the probabilities of translation, oscillation and stationary (classified \
         runs only), not only the dominant gait. {}",
        deg(ts),
        fmt_num(n),
        size_note(runs, ph.rows.len(), true)
    ))
}

/// Inputs: `[tables/gaits-n-l]`.
fn gait_n_l(c: &Ctx) -> Result<String, String> {
    let t = Tables::read(c.input(0)?)?;
    t.points.need("linkbot.0.n")?;
    t.points.need("linkbot.0.l")?;
    let cells: Vec<PhaseCell> = (0..t.points.rows.len())
        .map(|r| PhaseCell {
            x: t.points.num(r, "linkbot.0.n"),
            y: t.points.num(r, "linkbot.0.l"),
            probabilities: GAITS
                .iter()
                .map(|g| t.points.num(r, &format!("p_{g}")))
                .collect(),
        })
        .collect();
    let runs = t.runs_per_point();
    let (tc, a) = (
        t.points.num(0, "linkbot0.theta_c"),
        t.points.num(0, "linkbot0.alpha_s"),
    );
    phase_fig(
        c,
        format!(
            "Gait probabilities vs N and L, θc = {}, αs = {} ({runs} runs per cell)",
            deg(tc),
            deg(a)
        ),
        Axis::dimensionless("bots per chain N"),
        Axis::new("link length L", "cm"),
        cells,
    )?;
    Ok(format!(
        "Gait probabilities at a wall over the chain length N and the link length L (θc = {}, \
         θs = {}, αs = {}). {}",
        deg(tc),
        deg(t.points.num(0, "linkbot0.theta_s")),
        deg(a),
        size_note(runs, t.points.rows.len(), true)
    ))
}

// ---------------------------------------------------------------------------------------------
// Fig 3: navigation
// ---------------------------------------------------------------------------------------------

/// Inputs: `[tables/gap-width, runs/gap-width]`.
fn gap_trajectories(c: &Ctx) -> Result<String, String> {
    let t = Tables::read(c.input(0)?)?;
    // The point whose passage probability is nearest 1/2 shows both outcomes side by side.
    let row = (0..t.points.rows.len())
        .min_by(|&a, &b| {
            let d = |r: usize| (t.points.num(r, "passage_prob") - 0.5).abs();
            d(a).total_cmp(&d(b))
        })
        .ok_or("gap: empty points table")?;
    let point = t.points.num(row, "point") as usize;
    let p = load_index(c.input(1)?, point)?;
    let t_max = 6.0;
    // Up to three runs that passed within t_max and three that did not, in seed order.
    // Passage time from the runs table (the first time the whole chain was through).
    let crossed = |r: usize| {
        run_row(&t, point as i64, p.data.seed_index[r])
            .map_or(f64::NAN, |row| t.runs.num(row, "passage_time_s"))
    };
    let passed_in = |r: usize| crossed(r) <= t_max;
    let mut chosen: Vec<usize> = (0..p.data.runs).filter(|&r| passed_in(r)).take(3).collect();
    chosen.extend((0..p.data.runs).filter(|&r| !passed_in(r)).take(3));
    chosen.sort_unstable();
    let k = chosen.len();
    let mut passed = 0;
    let tracks: Vec<Series> = chosen
        .iter()
        .map(|&r| {
            let what = if passed_in(r) {
                passed += 1;
                format!("passed at {} s", fmt_num(crossed(r)))
            } else {
                "not through".to_string()
            };
            p.centre_track(
                r,
                0,
                t_max,
                format!("seed {}: {what}", p.data.seed_index[r]),
            )
        })
        .collect();
    let mut snapshots = Vec::new();
    if let Some(s) = p.snapshot(0, 0.0, "seed 0 at t = 0".into()) {
        snapshots.push(s);
    }
    // No snapshot at the crossing: the chain would hide the gap it is passing.
    let bx = extent(&tracks, &snapshots, 2.0);
    let gap = t.points.num(row, "wall.0.gap");
    let fig = Trajectories {
        title: format!(
            "Gap passage, b = {} cm = {}d, N = {}",
            fmt_num(gap),
            fmt_num(gap / p.d()),
            fmt_num(p.data.param("linkbot0.n"))
        ),
        x: cm("x"),
        y: cm("y"),
        tracks,
        walls: clip_walls(p.walls(), bx),
        snapshots,
        legend: Corner::Auto,
        ..Default::default()
    };
    render(linkbots_report::trajectories(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "Centre-bot tracks (first {} s) of {k} of the {} runs of a link-bot (N = {}) meeting a \
                  wall with a gap of b = {} cm (the gap width and N of the ensemble whose passage \
         probability is nearest 1/2, {}), with seed 0's chain at the start: a chain that arrives aligned with the gap goes through, one that arrives \
         off-axis slides along the wall. {passed} of these {k} runs passed within {} s, picked \
         to show both outcomes.",
        fmt_num(t_max),
        p.data.runs,
        fmt_num(p.data.param("linkbot0.n")),
        fmt_num(gap),
        fmt_num(t.points.num(row, "passage_prob")),
        fmt_num(t_max)
    ))
}

/// One error series per distinct value of `group`, x = `xcol`, y = `ycol` with bounds
/// `ycol_lo/_hi` (or `ycol_se` when `se`).
fn grouped_series(
    t: &Csv,
    group: &str,
    label: impl Fn(f64) -> String,
    xcol: &str,
    ycol: &str,
    se: bool,
) -> Vec<ErrorSeries> {
    let mut groups: Vec<f64> = (0..t.rows.len()).map(|r| t.num(r, group)).collect();
    groups.sort_by(|a, b| a.total_cmp(b));
    groups.dedup();
    groups
        .into_iter()
        .map(|g| {
            let mut rows: Vec<usize> = (0..t.rows.len())
                .filter(|&r| t.num(r, group) == g || (g.is_nan() && t.num(r, group).is_nan()))
                .collect();
            rows.sort_by(|&a, &b| t.num(a, xcol).total_cmp(&t.num(b, xcol)));
            let x = rows.iter().map(|&r| t.num(r, xcol)).collect();
            let y: Vec<f64> = rows.iter().map(|&r| t.num(r, ycol)).collect();
            if se {
                let e: Vec<f64> = rows
                    .iter()
                    .map(|&r| t.num(r, &format!("{ycol}_se")))
                    .collect();
                ErrorSeries::symmetric(label(g), x, y, &e)
            } else {
                let lo = rows
                    .iter()
                    .map(|&r| t.num(r, &format!("{ycol}_lo")))
                    .collect();
                let hi = rows
                    .iter()
                    .map(|&r| t.num(r, &format!("{ycol}_hi")))
                    .collect();
                ErrorSeries::new(label(g), x, y, lo, hi)
            }
        })
        .collect()
}

/// Shifts series k of n by a small fraction of the x range, so intervals at the same x do not
/// hide each other (the caption says so).
fn dodge(series: &mut [ErrorSeries]) {
    let xs = series.iter().flat_map(|s| s.x.iter().copied());
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let step = if hi > lo { 0.012 * (hi - lo) } else { 0.0 };
    let n = series.len() as f64;
    for (k, s) in series.iter_mut().enumerate() {
        let off = (k as f64 - (n - 1.0) / 2.0) * step;
        for x in s.x.iter_mut() {
            *x += off;
        }
    }
}

fn gap_passage(c: &Ctx) -> Result<String, String> {
    let t = Tables::read(c.input(0)?)?;
    passage_against_length(
        c,
        &t,
        ("linkbot0.n", &|_, n| format!("N = {}", fmt_num(n))),
        "wall.0.gap",
        "Gap passage within the run",
        "gap width b / d",
        LegendAt::LowerRight,
        "Probability that the link-bot passes the gap",
        "against the gap width in bot diameters",
        "for each chain length",
    )
}

/// Inputs: `[tables/broken-walls-z]`: passage against the spacing z of the broken walls, one
/// series per design (the sweep varies theta_c with one alpha_s each). The lower wall lies on
/// y = 0, so the upper wall's y is the spacing z.
fn broken_walls_z(c: &Ctx) -> Result<String, String> {
    let t = Tables::read(c.input(0)?)?;
    let design = |t: &Tables, tc: f64| {
        let alpha = (0..t.points.rows.len())
            .find(|&r| t.points.num(r, "linkbot0.theta_c") == tc)
            .map_or(f64::NAN, |r| t.points.num(r, "linkbot0.alpha_s"));
        format!("({}°, {}°)", fmt_num(tc), fmt_num(alpha))
    };
    passage_against_length(
        c,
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

/// Names a series from its group value (and the tables, for companion columns).
type GroupLabel = dyn Fn(&Tables, f64) -> String;

/// Where a passage figure puts its legend.
enum LegendAt {
    Auto,
    LowerRight,
}

/// Passage probability (Kaplan-Meier, `passage_prob` with its interval) against a swept length
/// `xcol` (cm, drawn in bot diameters), one series per value of `group.0` labelled by `group.1`.
#[allow(clippy::too_many_arguments)]
fn passage_against_length(
    c: &Ctx,
    t: &Tables,
    group: (&str, &GroupLabel),
    xcol: &str,
    title: &str,
    xlabel: &str,
    legend: LegendAt,
    what: &str,
    against: &str,
    per: &str,
) -> Result<String, String> {
    t.points.need("passage_prob")?;
    t.points.need(xcol)?;
    let d = t.points.num(0, "physics.d");
    let mut series = grouped_series(
        &t.points,
        group.0,
        |v| (group.1)(t, v),
        xcol,
        "passage_prob",
        false,
    );
    for s in &mut series {
        for v in s.x.iter_mut() {
            *v /= d;
        }
    }
    dodge(&mut series);
    let runs = t.runs_per_point();
    let fig = linkbots_report::SeriesWithErrors {
        title: format!("{title} ({runs} runs per point)"),
        x: Axis::dimensionless(xlabel),
        y: Axis::dimensionless("passage probability"),
        series,
        y_range: Some((0.0, 1.05)),
        legend: match legend {
            LegendAt::Auto => Corner::Auto,
            LegendAt::LowerRight => Corner::LowerRight,
        },
        x_whole: false,
    };
    render(linkbots_report::series_with_errors(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "{what} within {} s (Kaplan-Meier, censored runs kept) {against} (d = {} cm), {per}, with \
         95 % intervals (series shifted slightly along x so the whiskers do not overlap). {}",
        fmt_num(t.points.num(0, "duration_s")),
        fmt_num(d),
        size_note(runs, t.points.rows.len(), true)
    ))
}

/// Inputs: `[tables/channel-n7, tables/channel-n9, tables/channel-n11]`.
fn channel_speed(c: &Ctx) -> Result<String, String> {
    let mut series = Vec::new();
    let mut sizes = Vec::new();
    for dir in c.inputs {
        let t = Tables::read(dir)?;
        t.points.need("channel_speed")?;
        let mut s = grouped_series(
            &t.points,
            "linkbot0.n",
            |n| format!("N = {}", fmt_num(n)),
            "linkbot0.alpha_s",
            "channel_speed",
            true,
        );
        sizes.push(t.runs_per_point());
        series.append(&mut s);
    }
    if series.is_empty() {
        return Err("channel speed: no tables given".into());
    }
    let runs = sizes.iter().copied().min().unwrap_or(0);
    let fig = linkbots_report::SeriesWithErrors {
        title: format!("Speed through a channel of width 2d ({runs} runs per point)"),
        x: Axis::new("side spread αs", "deg"),
        y: Axis::new("speed along the channel", "cm/s"),
        series,
        y_range: None,
        legend: Corner::Auto,
        x_whole: false,
    };
    render(linkbots_report::series_with_errors(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "Mean speed along a channel of width 2d against the side spread αs for N = 7, 9 and 11, \
         ±1 standard error across runs. Ensemble: {runs} runs per point, 5 points per N. The \
         speeds vary little between runs (the channel fixes the heading), so the trend is \
         resolved even at this size."
    ))
}

/// Inputs: `[tables/broken-walls]`.
fn broken_walls(c: &Ctx) -> Result<String, String> {
    let t = Tables::read(c.input(0)?)?;
    t.runs.need("barrier_outcome")?;
    let outcomes = ["passed", "trapped (stationary)", "moving, not passed"];
    let mut conditions = Vec::new();
    let mut order: Vec<usize> = (0..t.points.rows.len()).collect();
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
        for r in 0..t.runs.rows.len() {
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
    let fig = StackedProbabilities {
        title: format!("Broken walls (offset z = 4d): outcome per design ({runs} runs each)"),
        x: Axis::dimensionless("design (θc, αs in degrees)"),
        y: prob_axis(),
        outcomes: outcomes.iter().map(|s| s.to_string()).collect(),
        conditions,
    };
    render(linkbots_report::stacked_probabilities(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "Outcomes at two overlapping broken walls for every (θc, αs): passed both walls within \
                  {} s, trapped (no passage, stationary gait) or still moving without passing, counted \
         from the runs table; whiskers: Wilson 95 % interval of passing. {}",
        fmt_num(t.points.num(0, "duration_s")),
        size_note(runs, t.points.rows.len(), true)
    ))
}

/// A design label from a curved-obstacle point's chain.
fn design(p: &Point) -> String {
    let lb = p.scene.linkbots.first();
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
    for w in &p.scene.walls {
        if let Wall::Arc { radius, .. } = w
            && !out.iter().any(|r| (r - radius).abs() < 1e-9)
        {
            out.push(*radius);
        }
    }
    out
}

fn arc_radius(p: &Point) -> f64 {
    p.scene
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
fn curved_trajectories(c: &Ctx) -> Result<String, String> {
    let dir = c
        .inputs
        .iter()
        .find(|p| !p.join("points.csv").exists())
        .ok_or("curved obstacles: no ensemble directory among the inputs")?;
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
    let first = pts.first().ok_or("curved obstacles: no points")?;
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
        x: cm("x"),
        y: cm("y"),
        tracks,
        walls: first.walls(),
        legend: Corner::Auto,
        ..Default::default()
    };
    render(linkbots_report::trajectories(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "Centre-bot tracks (first {} s, seed 0) of three link-bot designs meeting {}: {}. \
         Designs that stay on the surface follow it round, the others leave: the obstacle sorts \
         designs. One run of the {} per design.",
        fmt_num(t_max),
        caption_what,
        labels.join("; "),
        first.data.runs
    ))
}

fn curved_leaving(c: &Ctx) -> Result<String, String> {
    let mut tables = Vec::new();
    let mut ens = Vec::new();
    for p in c.inputs {
        if p.join("points.csv").exists() {
            tables.push(Tables::read(p)?);
        } else {
            ens.push(load_all(p)?);
        }
    }
    if tables.len() != ens.len() || tables.is_empty() {
        return Err(format!(
            "curved obstacles: give one tables dir and one ensemble dir per radius (got {} and {})",
            tables.len(),
            ens.len()
        ));
    }
    let designs = ens[0].len();
    let mut series = Vec::new();
    for k in 0..designs {
        let mut x = Vec::new();
        let mut y = Vec::new();
        let mut lo = Vec::new();
        let mut hi = Vec::new();
        for (t, e) in tables.iter().zip(&ens) {
            let Some(p) = e.get(k) else { continue };
            x.push(arc_radius(p) / p.d());
            y.push(t.points.num(k, "leave_surface_prob"));
            lo.push(t.points.num(k, "leave_surface_prob_lo"));
            hi.push(t.points.num(k, "leave_surface_prob_hi"));
        }
        series.push(ErrorSeries::new(design(&ens[0][k]), x, y, lo, hi));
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
    render(linkbots_report::series_with_errors(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "Probability that a link-bot that touched a circular obstacle leaves its surface within \
                  the run (Kaplan-Meier from first touch, 95 % intervals; series shifted slightly along x \
         so the whiskers do not overlap), against the obstacle radius in bot diameters, for the \
         three designs. {}",
        size_note(runs, designs * tables.len(), true)
    ))
}

// ---------------------------------------------------------------------------------------------
// Fig 4: transport, enclosure, two link-bots
// ---------------------------------------------------------------------------------------------

/// Keeps the interval of the bottom outcome only: stacked whiskers of every segment crowd a bar
/// chart with many bars, and the bottom segment's whisker reads on the absolute scale.
fn bottom_whiskers(conds: &mut [Condition]) {
    for c in conds {
        for v in c.lower.iter_mut().skip(1).chain(c.upper.iter_mut().skip(1)) {
            *v = f64::NAN;
        }
    }
}

/// Stacked outcome bars from the points table: one condition per point, `p_<class>` with its
/// Wilson bounds.
fn class_conditions(
    t: &Tables,
    classes: &[&str],
    label: impl Fn(usize) -> String,
) -> Vec<Condition> {
    (0..t.points.rows.len())
        .map(|r| Condition {
            label: label(r),
            probabilities: classes
                .iter()
                .map(|k| t.points.num(r, &format!("p_{k}")))
                .collect(),
            lower: classes
                .iter()
                .map(|k| t.points.num(r, &format!("p_{k}_lo")))
                .collect(),
            upper: classes
                .iter()
                .map(|k| t.points.num(r, &format!("p_{k}_hi")))
                .collect(),
            n: Some(t.points.num(r, "transport_runs").max(0.0) as usize),
        })
        .collect()
}

/// Inputs: `[tables/transport]`.
fn transport(c: &Ctx) -> Result<String, String> {
    let t = Tables::read(c.input(0)?)?;
    t.points.need("p_push")?;
    let classes = ["push", "pull", "pass", "wrap", "none"];
    let d = t.points.num(0, "physics.d");
    let mut conds = class_conditions(&t, &classes, |r| {
        format!(
            "N{} α{} d{}",
            fmt_num(t.points.num(r, "linkbot0.n")),
            fmt_num(t.points.num(r, "linkbot0.alpha_s")),
            fmt_num(t.points.num(r, "object.0.size") / d)
        )
    });
    // Order by N, then alpha_s, then object size, so neighbouring bars differ in one parameter.
    let mut idx: Vec<usize> = (0..conds.len()).collect();
    let key = |r: usize| {
        [
            t.points.num(r, "linkbot0.n"),
            t.points.num(r, "linkbot0.alpha_s"),
            t.points.num(r, "object.0.size"),
        ]
    };
    idx.sort_by(|&a, &b| {
        let (ka, kb) = (key(a), key(b));
        ka[0]
            .total_cmp(&kb[0])
            .then(ka[1].total_cmp(&kb[1]))
            .then(ka[2].total_cmp(&kb[2]))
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
        title: format!("Transport of a disc ({runs} runs per condition)"),
        x: Axis::dimensionless("chain N, side spread αs (deg), disc diameter d_obj / d"),
        y: prob_axis(),
        outcomes: classes.iter().map(|s| s.to_string()).collect(),
        conditions: sorted,
    };
    render(linkbots_report::stacked_probabilities(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "Transport class of a mobile disc (push, pull, pass, wrap, or no contact) over the chain \
         length N, the side spread αs and the disc diameter d_obj (in bot diameters d = {} cm), \
                  θc = {}; whiskers: Wilson 95 % interval of push. Classes use the centre bot only \
         (`docs/analysis.md`, Transport). {}",
        fmt_num(d),
        deg(t.points.num(0, "linkbot0.theta_c")),
        size_note(runs, t.points.rows.len(), true)
    ))
}

/// Chain snapshots and object outlines of full-track run `r` at `times`.
/// Inputs: `[tables/transport, runs/transport, data/labels/labels.csv]`.
fn transport_snapshots(c: &Ctx) -> Result<String, String> {
    let t = Tables::read(c.input(0)?)?;
    t.runs.need("transport")?;
    // A labelled run that the eye and the classifier both call push; of those, the one with the
    // largest displacement along the approach: the figure shows transport, not a miss.
    let labels = read_labels(c.input(2)?)?;
    let agreed = agreed_runs(&labels, &t, "transport", "push", |r| {
        t.runs.text(r, "transport") == "push"
    });
    let shift = |point: i64, seed: i64| {
        run_row(&t, point, seed).map_or(f64::NEG_INFINITY, |r| {
            t.runs.num(r, "object_displacement_cm")
        })
    };
    let (point, seed, id) = agreed
        .iter()
        .max_by(|a, b| shift(a.0, a.1).total_cmp(&shift(b.0, b.1)))
        .cloned()
        .ok_or(
            "transport-snapshots: no labelled run that the eye and the classifier both call push",
        )?;
    let row = (0..t.points.rows.len())
        .find(|&r| t.points.num(r, "point") == point as f64)
        .ok_or_else(|| format!("transport-snapshots: no point {point} in the points table"))?;
    let p = load_index(c.input(1)?, point as usize)?;
    let r = p
        .run_of_seed(seed)
        .ok_or_else(|| format!("{}: no seed {seed}", p.data.path.display()))?;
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
            "Transport: N = {}, αs = {}, d_obj = {} cm (seed {seed}, push)",
            fmt_num(p.data.param("linkbot0.n")),
            deg(p.data.param("linkbot0.alpha_s")),
            fmt_num(t.points.num(row, "object.0.size")),
        ),
        x: cm("x"),
        y: cm("y"),
        tracks,
        objects,
        snapshots,
        legend: Corner::Auto,
        ..Default::default()
    };
    render(linkbots_report::trajectories(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "Snapshots every 3 s (light to dark) of a link-bot (N = {}, θc = {}, αs = {}) meeting a \
         mobile disc of diameter {} cm, with the disc outline at the same times and the tracks \
         of the centre bot and the disc over {} s. The run is labelled push by the classifier \
         (disc carried {:.1} cm along the approach) and by eye (labelled run {id}, \
         data/labels/labels.csv): of the {} labelled runs both call push, the one carried \
         farthest.",
        fmt_num(p.data.param("linkbot0.n")),
        deg(p.data.param("linkbot0.theta_c")),
        deg(p.data.param("linkbot0.alpha_s")),
        fmt_num(t.points.num(row, "object.0.size")),
        fmt_num(t_end),
        shift(point, seed),
        agreed.len()
    ))
}

/// Inputs: `[tables/enclosure]`.
fn enclosure(c: &Ctx) -> Result<String, String> {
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
    render(linkbots_report::stacked_probabilities(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "Outcome when a long link-bot (N = {}, θc = {}, αs = {}) meets a mobile ellipse, square, \
         triangle, L or cross: enclosure (held between the arms for at least 80 % of the frames \
                  after contact), push, pull, pass or no contact; whiskers: Wilson 95 % interval of \
         enclosure. {}",
        fmt_num(t.points.num(0, "linkbot0.n")),
        deg(t.points.num(0, "linkbot0.theta_c")),
        deg(t.points.num(0, "linkbot0.alpha_s")),
        size_note(runs, t.points.rows.len(), true)
    ))
}

/// Inputs: `[tables/enclosure, runs/enclosure]`.
fn enclosure_snapshots(c: &Ctx) -> Result<String, String> {
    let t = Tables::read(c.input(0)?)?;
    let pts = load_all(c.input(1)?)?;
    let mut snapshots = Vec::new();
    let mut objects = Vec::new();
    let mut what = Vec::new();
    // A 3-column grid fits the 4:3 canvas at equal aspect far better than one row of five.
    let spacing = 16.0;
    for (k, p) in pts.iter().enumerate() {
        let shape = p
            .scene
            .objects
            .first()
            .map_or("object".to_string(), |o| o.kind.clone());
        // Prefer a full-track run classified as enclosure, so the picture shows the outcome.
        let point = p.data.index as f64;
        let class_of = |seed: i64| {
            (0..t.runs.rows.len())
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
        return Err("enclosure: no full-chain tracks to draw".into());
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
    render(linkbots_report::trajectories(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "The link-bot (N = {}, αs = {}) and each object at the frame after 2 s where the chain's \
         bots are on average closest to the object's centroid, each panel centred on its object \
         and laid out on a grid ({spacing} cm apart); a full-track run classified as enclosure \
         where there is one: {}. Full-chain tracks: {} of the {} runs per shape.",
        fmt_num(first.data.param("linkbot0.n")),
        deg(first.data.param("linkbot0.alpha_s")),
        what.join("; "),
        first.full_runs(),
        first.data.runs
    ))
}

/// The runs table's `two_chain_outcome` of (point, seed): which chains ended through the gap
/// (`both`, `chain 0 only`, `chain 1 only`, `neither`; `docs/analysis.md`).
fn two_outcome(t: &Tables, point: i64, seed: i64) -> Option<String> {
    run_row(t, point, seed).map(|r| t.runs.text(r, "two_chain_outcome").to_string())
}

fn chain_label(p: &Point, chain: usize) -> String {
    let n = p.scene.linkbots.get(chain).map_or(0, |l| l.n);
    format!("N = {n}")
}

/// One named case of the `two-linkbots` sweep: its point is found by the name the sweep gives it
/// (`[[point]] name = "cooperative"`), so the sweep file is the one place that says which is
/// which.
fn two_case(c: &Ctx, case: &str) -> Result<String, String> {
    let t = Tables::read(c.input(0)?)?;
    t.runs.need("two_chain_outcome")?;
    let dir = c.input(1)?;
    let p = load_all(dir)?
        .into_iter()
        .find(|p| p.data.name == case)
        .ok_or_else(|| format!("{}: no point named \"{case}\" in the sweep", dir.display()))?;
    let r = 0;
    let t_max = 15.0;
    let outcome = two_outcome(&t, p.data.index, p.data.seed_index[r]).unwrap_or_default();
    let mut tracks = Vec::new();
    for chain in 0..p.data.chains.min(2) {
        let passed = outcome == "both" || outcome == format!("chain {chain} only");
        tracks.push(p.centre_track(
            r,
            chain,
            t_max,
            format!(
                "{} centre ({})",
                chain_label(&p, chain),
                if passed {
                    "ends through the gap"
                } else {
                    "not through at the end"
                }
            ),
        ));
    }
    let mut snapshots = Vec::new();
    for t in [0.0, 5.0] {
        if let Some(s) = p.snapshot(
            r,
            t,
            format!("{} at t = {} s", chain_label(&p, 0), fmt_num(t)),
        ) {
            snapshots.push(s);
        }
    }
    let bx = extent(&tracks, &snapshots, 2.0);
    let fig = Trajectories {
        title: format!(
            "Two link-bots at a gap: {case} (seed {})",
            p.data.seed_index[r]
        ),
        x: cm("x"),
        y: cm("y"),
        tracks,
        walls: clip_walls(p.walls(), bx),
        snapshots,
        legend: Corner::Auto,
        ..Default::default()
    };
    render(linkbots_report::trajectories(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    let how = if case == "cooperative" {
        "the small chain comes from the other side of the wall (the paper's cooperative case)"
    } else {
        "the small chain comes from behind, on the blocker's side (the paper's competitive case)"
    };
    Ok(format!(
        "Centre tracks (first {} s, seed 0) of a large (N = {}) and a small (N = {}) link-bot at \
         a gap of {} cm, with the large chain at 0 and 5 s: {how}. One run of the {}.",
        fmt_num(t_max),
        p.scene.linkbots.first().map_or(0, |l| l.n),
        p.scene.linkbots.get(1).map_or(0, |l| l.n),
        fmt_num(4.0),
        p.data.runs
    ))
}

/// Inputs: `[tables/two-linkbots, runs/two-linkbots]`.
fn two_competitive(c: &Ctx) -> Result<String, String> {
    two_case(c, "competitive")
}

fn two_cooperative(c: &Ctx) -> Result<String, String> {
    two_case(c, "cooperative")
}

fn two_outcomes(c: &Ctx) -> Result<String, String> {
    let t = Tables::read(c.input(0)?)?;
    t.runs.need("two_chain_outcome")?;
    let pts = load_all(c.input(1)?)?;
    let mut conditions = Vec::new();
    let mut outcomes = Vec::new();
    for (k, p) in pts.iter().enumerate() {
        let (a, b) = (chain_label(p, 0), chain_label(p, 1));
        outcomes = vec![
            "both through".to_string(),
            format!("only {a} through"),
            format!("only {b} through"),
            "neither through".to_string(),
        ];
        let mut cnt = [0usize; 4];
        let mut n = 0;
        for r in 0..p.data.runs {
            if p.data.status[r] != 0 {
                continue;
            }
            let outcome = two_outcome(&t, p.data.index, p.data.seed_index[r]);
            let Some(i) = ["both", "chain 0 only", "chain 1 only", "neither"]
                .iter()
                .position(|o| outcome.as_deref() == Some(*o))
            else {
                continue;
            };
            n += 1;
            cnt[i] += 1;
        }
        let w: Vec<(f64, f64, f64)> = cnt.iter().map(|&k| wilson(k, n)).collect();
        conditions.push(Condition {
            label: if p.data.name.is_empty() {
                format!("point {k}")
            } else {
                p.data.name.clone()
            },
            probabilities: w.iter().map(|x| x.0).collect(),
            lower: w.iter().map(|x| x.1).collect(),
            upper: w.iter().map(|x| x.2).collect(),
            n: Some(n),
        });
    }
    bottom_whiskers(&mut conditions);
    let runs = pts.iter().map(|p| p.data.runs).min().unwrap_or(0);
    let fig = StackedProbabilities {
        title: format!("Two link-bots at a gap: who ends through ({runs} runs each)"),
        x: Axis::dimensionless("case"),
        y: prob_axis(),
        outcomes,
        conditions,
    };
    render(linkbots_report::stacked_probabilities(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "Which chains ended wholly through the gap (every bot on the far side of the wall at the \
         end of the run: the runs table's two_chain_outcome; a chain that got through and came \
         back, e.g. round the 200 cm wall's end, is not through), in the cases the sweep names (cooperative: the small chain from the other side; competitive: \
         from the blocker's side); whiskers: Wilson 95 % interval of \"both through\". {}",
        size_note(runs, pts.len(), true)
    ))
}

// ---------------------------------------------------------------------------------------------
// Accuracy: work-precision
// ---------------------------------------------------------------------------------------------

/// Inputs: `[reports/accuracy]` (the accuracy stage's `accuracy.csv` and `accuracy.md`).
fn work_precision(c: &Ctx, statistic: &str, what: &str, unit: &str) -> Result<String, String> {
    let dir = c.input(0)?;
    let t = Csv::read(&dir.join("accuracy.csv"))?;
    for k in ["method", "dt", "wall_s", "statistic", "error", "error_se"] {
        t.need(k)?;
    }
    let rows: Vec<usize> = (0..t.rows.len())
        .filter(|&r| t.text(r, "statistic") == statistic)
        .collect();
    let mut methods: Vec<String> = Vec::new();
    for &r in &rows {
        let m = t.text(r, "method").to_string();
        if !methods.contains(&m) {
            methods.push(m);
        }
    }
    let mut curves = Vec::new();
    let mut dropped = 0;
    for m in &methods {
        let mut time = Vec::new();
        let mut error = Vec::new();
        let mut labels = Vec::new();
        for &r in rows.iter().filter(|&&r| t.text(r, "method") == m) {
            let e = t.num(r, "error").abs();
            if e.is_nan() || e <= 0.0 {
                // An error of exactly 0 (a count statistic that matched) has no place on a log
                // axis; the caption counts such points.
                dropped += 1;
                continue;
            }
            time.push(t.num(r, "wall_s"));
            error.push(e);
            labels.push(format!("{:e}", t.num(r, "dt")));
        }
        curves.push(WorkCurve {
            label: m.clone(),
            time,
            error,
            point_labels: labels,
        });
    }
    let se: Vec<f64> = rows
        .iter()
        .map(|&r| t.num(r, "error_se"))
        .filter(|v| v.is_finite() && *v > 0.0)
        .collect();
    let replicas = std::fs::read_to_string(dir.join("accuracy.md"))
        .ok()
        .and_then(|s| {
            let i = s.find(" replicas")?;
            let head = &s[..i];
            let start = head
                .rfind(|ch: char| !ch.is_ascii_digit())
                .map_or(0, |j| j + 1);
            head[start..].parse::<usize>().ok()
        });
    let floor = if se.is_empty() {
        None
    } else {
        Some(ErrorFloor {
            label: format!(
                "Monte Carlo error (1 SE{})",
                replicas.map_or(String::new(), |n| format!(", {n} replicas"))
            ),
            lower: se.iter().copied().fold(f64::INFINITY, f64::min),
            upper: se.iter().copied().fold(0.0, f64::max),
        })
    };
    let fig = WorkPrecision {
        title: format!("Work-precision: {what}"),
        x: Axis::new("wall time per ensemble", "s"),
        y: Axis::new(format!("|error| of {what}"), unit),
        curves,
        floor,
        legend: Corner::Auto,
    };
    render(linkbots_report::work_precision(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    let drop = if dropped > 0 {
        format!(" {dropped} point(s) with an error of exactly 0 are not drawn (log axis).")
    } else {
        String::new()
    };
    Ok(format!(
        "Absolute error of the {what} against wall time for each integrator and time step \
         (labels: dt in s), relative to the finest consistent run, with the band of Monte Carlo \
         standard errors{}: points inside the band are indistinguishable from the reference at \
         this ensemble size.{drop} Data: `reports/accuracy/accuracy.csv`.",
        replicas.map_or(String::new(), |n| format!(" ({n} replicas)"))
    ))
}

fn accuracy_wall_speed(c: &Ctx) -> Result<String, String> {
    work_precision(c, "wall_speed", "speed along the wall", "cm/s")
}

fn accuracy_msd(c: &Ctx) -> Result<String, String> {
    work_precision(c, "msd_1s", "MSD at 1 s", "cm²")
}

/// Last frame of run `r` with a finite centre position.
fn last_frame(p: &Point, r: usize) -> Option<usize> {
    (0..p.data.frames)
        .rev()
        .find(|&f| p.data.centre_at(r, f, 0)[0].is_finite())
}

fn channel_trajectories(c: &Ctx) -> Result<String, String> {
    let pts = load_all(c.input(0)?)?;
    if pts.is_empty() {
        return Err("channel: no point files".into());
    }
    // Position along the channel against time (its slope is the speed), seed 0 of every alpha_s
    // (common random numbers: the curves differ by alpha_s only). A picture of the channel
    // itself would be a 400 x 3 cm strip; the distance travelled is what differs.
    let mut lines = Vec::new();
    let mut speeds = Vec::new();
    for p in &pts {
        let a = p.data.param("linkbot0.alpha_s");
        let Some(last) = last_frame(p, 0) else {
            continue;
        };
        let dt = p.data.frame_dt();
        let x0 = p.data.centre_at(0, 0, 0)[0];
        let (t, x): (Vec<f64>, Vec<f64>) = (0..=last)
            .map(|f| (f as f64 * dt, p.data.centre_at(0, f, 0)[0] - x0))
            .unzip();
        let v = x.last().copied().unwrap_or(f64::NAN) / (last as f64 * dt).max(1e-9);
        speeds.push(format!("{}: {} cm/s", deg(a), fmt_num(v)));
        lines.push(Series::new(format!("αs = {}, seed 0", deg(a)), t, x));
    }
    let first = &pts[0];
    let fig = TimeSeries {
        title: format!(
            "Channel x = 2d, N = {}: distance travelled along the channel",
            fmt_num(first.data.param("linkbot0.n"))
        ),
        x: Axis::new("time t", "s"),
        panels: vec![Panel {
            y: Axis::new("centre-bot x - x(0)", "cm"),
            lines,
            legend: Corner::UpperLeft,
            ..Default::default()
        }],
    };
    render(linkbots_report::time_series(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "Distance travelled by the centre bot of an N = {} link-bot moving vertex first along a \
         channel of width x = 2d = 3 cm (its centre bot's neighbours touch both walls), seed 0 for \
         every side spread angle of the sweep; mean speeds: {}. Larger alpha_s turns more bots \
         into the walls and slows the chain (paper Fig 3B). One run per alpha_s of the {} of each \
         point; the speeds with error bars for N = 7, 9, 11 are in the next figure.",
        fmt_num(first.data.param("linkbot0.n")),
        speeds.join("; "),
        first.data.runs
    ))
}

/// Inputs: `[runs/broken-walls, tables/broken-walls, data/labels/labels.csv]`.
fn broken_walls_trajectories(c: &Ctx) -> Result<String, String> {
    let pts = load_all(c.input(0)?)?;
    let t = Tables::read(c.input(1)?)?;
    t.runs.need("passage_time_s")?;
    let labels = read_labels(c.input(2)?)?;
    // A run that gets past both walls and one that stays trapped, each a labelled run that the
    // eye and the passage classifier (`passage_time_s`) agree on; the earliest labelled seed.
    let mut tracks = Vec::new();
    let mut notes = Vec::new();
    let mut snapshots = Vec::new();
    for (class, passed) in [("passed", true), ("trapped", false)] {
        let agreed = agreed_runs(&labels, &t, "broken-walls", class, |r| {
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
            .ok_or_else(|| format!("broken walls: no point file for point {point}"))?;
        let r = p
            .run_of_seed(seed)
            .ok_or_else(|| format!("{}: no seed {seed}", p.data.path.display()))?;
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
    let first = pts.first().ok_or("broken walls: no point files")?;
    let bx = extent(&tracks, &snapshots, 3.0);
    let fig = Trajectories {
        title: "Broken walls z = 4d: passing and trapped".into(),
        x: cm("x"),
        y: cm("y"),
        tracks,
        walls: clip_walls(first.walls(), bx),
        snapshots,
        legend: Corner::Auto,
        ..Default::default()
    };
    render(linkbots_report::trajectories(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "Centre-bot tracks (first 10 s) of two link-bots meeting staggered walls z = 4d = 6 cm \
         apart (paper Fig 3C): one that gets past both walls (a passage time in the runs table) \
         and one that stays trapped, each a run of the labelled set (data/labels/labels.csv) \
         that the eye and the classifier agree on ({}). The probabilities are in the next \
         figure, from the {} runs per design.",
        notes.join("; "),
        first.data.runs
    ))
}

fn performance(c: &Ctx) -> Result<String, String> {
    // The newest results file of benches/run-all.sh.
    let dir = c.input(0)?;
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    files.sort();
    let file = files
        .last()
        .ok_or_else(|| format!("{}: no results CSV", dir.display()))?;
    let text = std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
    // measurement,scene,threads,isa,repeat,value,unit
    let mut by: std::collections::BTreeMap<String, Vec<(f64, f64)>> = Default::default();
    for line in text.lines().skip(1) {
        let f = linkbots_analysis::csv::split_line(line);
        if f.len() < 7 || f[0] != "bench" {
            continue;
        }
        let (Ok(t), Ok(v)) = (f[2].parse::<f64>(), f[5].parse::<f64>()) else {
            continue;
        };
        by.entry(f[1].clone()).or_default().push((t, v));
    }
    if by.is_empty() {
        return Err(format!("{}: no bench rows", file.display()));
    }
    let mut series = Vec::new();
    for (scene, vals) in &by {
        let mut xs = Vec::new();
        let (mut y, mut lo, mut hi) = (Vec::new(), Vec::new(), Vec::new());
        for t in [1.0, 2.0] {
            let mut v: Vec<f64> = vals.iter().filter(|p| p.0 == t).map(|p| p.1).collect();
            if v.is_empty() {
                continue;
            }
            v.sort_by(f64::total_cmp);
            xs.push(t);
            y.push(v[v.len() / 2] / 1e6);
            lo.push(v[0] / 1e6);
            hi.push(v[v.len() - 1] / 1e6);
        }
        series.push(ErrorSeries::new(scene.clone(), xs, y, lo, hi));
    }
    let fig = linkbots_report::SeriesWithErrors {
        title: "Throughput of the standard scenes (linkbots bench)".into(),
        x: Axis::dimensionless("threads"),
        y: Axis::new("throughput", "10⁶ bot-steps/s"),
        series,
        legend: Corner::Auto,
        x_whole: true,
        ..Default::default()
    };
    render(linkbots_report::series_with_errors(
        &fig,
        &Style::default(),
        c.dir,
        c.stem,
    ))?;
    Ok(format!(
        "Bot-steps per second of the standard scenes on 1 and 2 threads (median and range of the \
         repeats in {}, measured by benches/run-all.sh on this project's 2-core AMD EPYC, AVX-512): \
         the N = 7 link-bot at a wall runs at about 6e7 per core and scales 2x on two cores; \
         cost per bot-step is flat from N = 3 to N = 31. Details in docs/performance.md.",
        file.file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_stays_in_unit_interval() {
        let (p, lo, hi) = wilson(0, 16);
        assert_eq!(p, 0.0);
        assert_eq!(lo, 0.0);
        assert!(hi > 0.15 && hi < 0.25);
    }

    #[test]
    fn walls_are_clipped_to_the_box() {
        let w = clip_walls(
            vec![vec![(-100.0, 0.0), (100.0, 0.0)]],
            (-5.0, 5.0, -1.0, 1.0),
        );
        assert_eq!(w, vec![vec![(-5.0, 0.0), (5.0, 0.0)]]);
        let none = clip_walls(
            vec![vec![(-100.0, 3.0), (100.0, 3.0)]],
            (-5.0, 5.0, -1.0, 1.0),
        );
        assert!(none.is_empty());
    }
}
