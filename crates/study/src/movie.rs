//! `linkbots movie` and `linkbots view`: runs shown in time, as an MP4/GIF movie or as a
//! self-contained HTML viewer. Both read runs through `linkbots_formats::replay` (recorded
//! full-chain tracks, or the run simulated again bit-identically for seeds beyond a point's
//! `full_tracks`, the same code as `linkbots inspect`), turn each into a
//! [`linkbots_movie::Clip`] here, and hand the clips to `linkbots-movie`. Also the `movie` stage
//! of the manifest.

use linkbots_figures::scene_draw::{object_outline, wall_polylines};
use linkbots_formats::export::load_input;
use linkbots_formats::replay::{FullRun, Source, load_run};
use linkbots_movie::{Chain, Clip, Colour, Follow, Look, Object, Page, Timeline};
use linkbots_pipeline::Stage;
use std::io::Write;
use std::path::{Path, PathBuf};
use toml::Value;

/// Which runs to show: a run file, or seeds of a point of an ensemble directory.
#[derive(Clone, Debug)]
pub struct Runs {
    /// A run file (`linkbots simulate`) or an ensemble directory (point-NNNN.h5 files).
    pub input: PathBuf,
    /// Point index (ensemble directories).
    pub point: Option<usize>,
    /// Seed index within the point; repeat for several runs side by side (default 0).
    pub seeds: Vec<u64>,
    /// Simulate the runs again even where the file has their full tracks.
    pub resimulate: bool,
}

/// Arguments of `linkbots movie`.
#[derive(Debug)]
pub struct MovieArgs {
    /// The runs shown.
    pub runs: Runs,
    /// Output file: `.mp4` (H.264) or `.gif`.
    pub out: PathBuf,
    /// Video frames per second.
    pub fps: u32,
    /// Simulated seconds per video second.
    pub speed: f64,
    /// First simulated second shown.
    pub start: f64,
    /// Simulated seconds shown (default: to the end).
    pub length: Option<f64>,
    /// Picture width in pixels (even).
    pub width: u32,
    /// Picture height in pixels (even; default: from the tile grid at 4:3 tiles).
    pub height: Option<u32>,
    /// Leave out the centre bots' trails.
    pub no_trails: bool,
    /// Bot colours.
    pub colour: Colour,
    /// Camera: follow the chains with a window this wide (cm); 0 shows the whole run. Default:
    /// follow only a run that wanders beyond four times its chains' size.
    pub window: Option<f64>,
}

/// The camera a `--window` value asks for.
fn follow(window: Option<f64>) -> Result<Option<Follow>, String> {
    match window {
        None => Ok(Some(Follow::Auto)),
        Some(0.0) => Ok(None),
        Some(w) if w.is_finite() && w > 0.0 && w <= 1e4 => Ok(Some(Follow::Width(w))),
        Some(w) => Err(format!(
            "--window {w}: allowed 0 (the whole run) or (0, 10000] cm"
        )),
    }
}

/// Arguments of `linkbots view`.
#[derive(Debug)]
pub struct ViewArgs {
    /// The runs shown.
    pub runs: Runs,
    /// Output HTML file.
    pub out: PathBuf,
    /// Canvas width of each run (pixels).
    pub width: u32,
    /// Canvas height of each run (pixels).
    pub height: u32,
    /// Most frames kept per run (every k-th frame beyond it).
    pub max_frames: usize,
}

/// Most runs side by side (a 1000-seed point is shown a few seeds at a time).
const MAX_RUNS: usize = 16;

/// The movie or viewer's runs as clips, and a sentence on where they came from.
fn load(r: &Runs) -> Result<(Vec<Clip>, String), String> {
    let seeds = if r.seeds.is_empty() {
        vec![0]
    } else {
        r.seeds.clone()
    };
    if seeds.len() > MAX_RUNS {
        return Err(format!(
            "--seed given {} times: at most {MAX_RUNS} runs side by side",
            seeds.len()
        ));
    }
    let name = r
        .input
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    if !r.input.is_dir() {
        // A run file: `load_input` refuses --point, --seed and --resimulate for it.
        let seed = (!r.seeds.is_empty()).then_some(seeds[0]);
        let run = load_input(&r.input, r.point, seed, r.resimulate)?;
        return Ok((vec![clip(&run, name.clone())], format!("{name}: run file")));
    }
    let Some(point) = r.point else {
        return Err(format!(
            "{}: an ensemble directory needs --point P (and --seed K)",
            r.input.display()
        ));
    };
    let mut clips = Vec::new();
    let mut resim = Vec::new();
    for &s in &seeds {
        let run = load_input(&r.input, Some(point), Some(s), r.resimulate)?;
        if run.source == Source::Resimulated {
            resim.push(s.to_string());
        }
        clips.push(clip(&run, format!("{name} point {point}, seed {s}")));
    }
    let note = if resim.is_empty() {
        format!("{name} point {point}: recorded full-chain tracks")
    } else {
        format!(
            "{name} point {point}: seeds {} simulated again (beyond the point's full tracks, bit-identical)",
            resim.join(", ")
        )
    };
    Ok((clips, note))
}

/// A run as a clip: chains from the scene, walls as polylines, object outlines about their
/// centroids.
pub fn clip(run: &FullRun, label: String) -> Clip {
    let mut chains = Vec::new();
    let mut first = 0;
    for spec in &run.scene.linkbots {
        chains.push(Chain {
            first,
            n: spec.n,
            centre: spec.n / 2,
        });
        first += spec.n;
    }
    let objects = run
        .scene
        .objects
        .iter()
        .enumerate()
        .map(|(k, o)| Object {
            outline: object_outline(&o.shape, [0.0, 0.0, 0.0])
                .unwrap_or_default()
                .into_iter()
                .map(|(x, y)| [x, y])
                .collect(),
            pose: run.objects.iter().map(|f| f[k]).collect(),
        })
        .collect();
    Clip {
        label,
        d: run.scene.physics.d,
        chains,
        walls: wall_polylines(&run.scene)
            .into_iter()
            .map(|w| w.into_iter().map(|(x, y)| [x, y]).collect())
            .collect(),
        objects,
        time: run.time.clone(),
        bots: run.bots.clone(),
        heading: run.heading.clone(),
    }
}

/// The picture height for `tiles` tiles of aspect 4:3 across `width` pixels, rounded to even.
fn default_height(width: u32, tiles: usize) -> u32 {
    let (rows, cols) = linkbots_movie::raster::grid(tiles);
    let tile_w = width / cols;
    let h = rows * (tile_w * 3 / 4 + linkbots_movie::raster::HEADER);
    h + h % 2
}

/// A terminal progress bar on stderr, drawn only when stderr is a terminal (logs stay clean).
fn progress_bar(what: &str) -> impl FnMut(usize, usize) + '_ {
    use std::io::IsTerminal;
    let tty = std::io::stderr().is_terminal();
    move |done, total| {
        if !tty {
            return;
        }
        let width = 30;
        let filled = done * width / total.max(1);
        eprint!(
            "\r{what} [{}{}] {done}/{total} frames",
            "#".repeat(filled),
            " ".repeat(width - filled)
        );
        if done == total {
            eprintln!();
        }
        let _ = std::io::stderr().flush();
    }
}

/// Runs `linkbots movie`.
pub fn movie(a: &MovieArgs) -> Result<(), String> {
    let (clips, note) = load(&a.runs)?;
    let height = a
        .height
        .unwrap_or_else(|| default_height(a.width, clips.len()));
    let look = Look {
        width: a.width,
        height,
        trails: !a.no_trails,
        colour: a.colour,
        follow: follow(a.window)?,
    };
    let timeline = Timeline {
        fps: a.fps,
        speed: a.speed,
        start: a.start,
        length: a.length,
    };
    let t0 = std::time::Instant::now();
    let w = linkbots_movie::movie::write(
        &clips,
        &look,
        &timeline,
        &a.out,
        progress_bar(&a.out.display().to_string()),
    )?;
    println!(
        "{}: {} frames, {:.1} s at {} fps, {}x{}, {:.2} MB, rendered in {:.1} s ({note})",
        a.out.display(),
        w.frames,
        w.duration,
        a.fps,
        a.width,
        height,
        w.bytes as f64 / 1e6,
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Runs `linkbots view`.
pub fn view(a: &ViewArgs) -> Result<(), String> {
    if !(64..=4096).contains(&a.width) || !(64..=4096).contains(&a.height) {
        return Err(format!(
            "--width {} --height {}: allowed 64 to 4096 pixels each",
            a.width, a.height
        ));
    }
    let (clips, note) = load(&a.runs)?;
    let title = format!("linkbots: {}", a.runs.input.display());
    let page = Page {
        title,
        width: a.width,
        height: a.height,
        max_frames: a.max_frames,
        note,
    };
    let (html, said) = linkbots_movie::viewer::html(&clips, &page)?;
    write_atomic(&a.out, &html)?;
    println!(
        "{}: {} runs, {:.2} MB ({said})",
        a.out.display(),
        clips.len(),
        html.len() as f64 / 1e6
    );
    Ok(())
}

/// Writes a text output atomically (`linkbots_formats::write_atomic`), creating its directory.
fn write_atomic(path: &Path, text: &str) -> Result<(), String> {
    if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
    }
    linkbots_formats::write_atomic(path, text.as_bytes())
}

fn num(st: &Stage, key: &str, default: f64) -> Result<f64, String> {
    match st.params.get(key) {
        None => Ok(default),
        Some(Value::Float(f)) => Ok(*f),
        Some(Value::Integer(i)) => Ok(*i as f64),
        Some(_) => Err(format!("stage \"{}\": `{key}` must be a number", st.name)),
    }
}

/// The `movie` stage: `tiles = [{input = K, point = P, seed = S}, ...]` (K: 1-based index into the
/// stage's inputs, ensemble directories), `fps`, `speed`, `start`, `length`, `width`,
/// `caption`; outputs: the movie (`.mp4` or `.gif`) and its caption (`.md`).
pub fn stage(st: &Stage, ins: &[PathBuf], outs: &[PathBuf]) -> Result<(), String> {
    let bad = |m: String| format!("stage \"{}\" (movie): {m}", st.name);
    let [movie, caption] = outs else {
        return Err(bad("outputs: the movie file, then its caption (.md)".into()));
    };
    let Some(Value::Array(tiles)) = st.params.get("tiles") else {
        return Err(bad(
            "needs `tiles = [{input = 1, point = 0, seed = 0}, ...]`".into(),
        ));
    };
    let mut clips = Vec::new();
    let mut shown = Vec::new();
    for (k, t) in tiles.iter().enumerate() {
        let field = |name: &str| -> Result<u64, String> {
            match t.get(name) {
                Some(Value::Integer(i)) if *i >= 0 => Ok(*i as u64),
                None if name == "seed" => Ok(0),
                _ => Err(bad(format!(
                    "tiles[{k}].{name}: a whole number 0 or more (input: 1 to {})",
                    ins.len()
                ))),
            }
        };
        let input = field("input")? as usize;
        let dir = ins.get(input.wrapping_sub(1)).ok_or_else(|| {
            bad(format!(
                "tiles[{k}].input = {input}: allowed 1 to {}",
                ins.len()
            ))
        })?;
        let (point, seed) = (field("point")? as usize, field("seed")?);
        let file = dir.join(format!("point-{point:04}.h5"));
        let run = load_run(&file, seed, false).map_err(|e| bad(e.to_string()))?;
        let label = match t.get("label") {
            Some(Value::String(s)) => s.clone(),
            _ => format!("point {point}, seed {seed}"),
        };
        let name = dir
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        shown.push(format!(
            "{label}: `{name}` point {point}, seed {seed} ({})",
            match run.source {
                Source::Recorded => "recorded",
                _ => "re-simulated",
            }
        ));
        clips.push(clip(&run, label));
    }
    let width = num(st, "width", 960.0)? as u32;
    let look = Look {
        width,
        height: default_height(width, clips.len()),
        trails: true,
        colour: Colour::ByChain,
        follow: follow(match st.params.get("window") {
            None => None,
            Some(_) => Some(num(st, "window", 0.0)?),
        })
        .map_err(bad)?,
    };
    let length = match st.params.get("length") {
        None => None,
        Some(_) => Some(num(st, "length", 0.0)?),
    };
    let timeline = Timeline {
        fps: num(st, "fps", 25.0)? as u32,
        speed: num(st, "speed", 2.0)?,
        start: num(st, "start", 0.0)?,
        length,
    };
    let t0 = std::time::Instant::now();
    let w =
        linkbots_movie::movie::write(&clips, &look, &timeline, movie, |_, _| {}).map_err(bad)?;
    let text = match st.params.get("caption") {
        Some(Value::String(s)) => s.clone(),
        _ => {
            return Err(bad(
                "needs `caption = \"...\"` (the paper video it stands for)".into(),
            ));
        }
    };
    let file = movie
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let body = format!(
        "<!-- generated by stage {} -->\n{text} Simulated; {} frames at {} fps ({:.1} s of video, {}x speed), {}x{} pixels, {:.2} MB. Runs shown: {}. File: `{file}`.\n",
        st.name,
        w.frames,
        timeline.fps,
        w.duration,
        timeline.speed,
        look.width,
        look.height,
        w.bytes as f64 / 1e6,
        shown.join("; ")
    );
    write_atomic(caption, &body)?;
    eprintln!(
        "{}: {} frames in {:.1} s",
        movie.display(),
        w.frames,
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}
