//! One ensemble point file (`DIR/point-NNNN.h5`) as the analysis sees it: plain arrays and the
//! parsed scene, read through the ensemble's point-file reader
//! (`linkbots_ensemble::pointfile::read_point`), the one place that knows the file's datasets.

use crate::error::{Error, NotEnsemble};
use linkbots_ensemble::pointfile::{PointFile, read_point};
use linkbots_h5::Attr;
use linkbots_sim::scene::Scene;
use std::path::{Path, PathBuf};
use toml::{Table, Value};

/// A `[[wall]]` entry of the scene (a gap wall is one entry): the scene crate's one reader.
pub use linkbots_scene::WallEntry as Wall;

/// A swept value of a point: a number, or the TOML text of a string or list.
#[derive(Debug, Clone, PartialEq)]
pub enum Swept {
    /// A number (integers exact below 2^53).
    Num(f64),
    /// A string or list, as written (`"cross"`, `["left_end"]`, `[0, -22]`).
    Text(String),
}

/// Everything read from one point file.
#[derive(Debug, Clone)]
pub struct PointData {
    /// The file.
    pub path: PathBuf,
    /// Point index.
    pub index: i64,
    /// The point's name in its sweep (`[[point]] name = "..."`), empty when unnamed.
    pub name: String,
    /// Swept values `(dotted path, value)`; non-numeric values are NaN here.
    pub swept: Vec<(String, Swept)>,
    /// `/parameters` values the analysis uses, by key (NaN when missing).
    pub params: Vec<(String, f64)>,
    /// Frame times (s).
    pub time: Vec<f64>,
    /// Runs, frames, chains, objects.
    pub runs: usize,
    /// Frames per run.
    pub frames: usize,
    /// Chains.
    pub chains: usize,
    /// Objects.
    pub objects: usize,
    /// Seed index per run.
    pub seed_index: Vec<i64>,
    /// Status per run (0 ok).
    pub status: Vec<i64>,
    /// Dataset `centre/value` (`[runs, frames, chains, 3]`; the meaning of every dataset is in
    /// `linkbots_ensemble::pointfile::Records`).
    pub centre: Vec<f64>,
    /// Dataset `objects/value` (empty without objects).
    pub object_track: Vec<f64>,
    /// Dataset `objects/gap` (empty without objects).
    pub object_gap: Vec<f64>,
    /// Dataset `events/touched_surface`.
    pub touched: Vec<f64>,
    /// Dataset `events/left_surface`.
    pub left_surface: Vec<f64>,
    /// Dataset `events/reached_boundary`.
    pub reached_boundary: Vec<f64>,
    /// Dataset `events/centre_crossed_wall`.
    pub centre_crossed: Vec<f64>,
    /// Dataset `events/chain_crossed_wall`: passage is measured with it.
    pub chain_crossed: Vec<f64>,
    /// Dataset `events/chain_last_crossed_wall`: end states are measured with it.
    pub chain_last_crossed: Vec<f64>,
    /// Per chain: `(n, [runs, n, 2])`, every bot's position (cm) at the run's last valid frame.
    pub final_pos: Vec<(usize, Vec<f64>)>,
    /// Full tracks of chain 0: `(full runs, n, [full, frames, n, 2])`, when present.
    pub full0: Option<(usize, usize, Vec<f64>)>,
    /// Walls of the scene in file order.
    pub walls: Vec<Wall>,
    /// Object shape names and sizes (cm), in file order.
    pub object_shapes: Vec<(String, f64)>,
    /// Centre spread alpha_c of chain 0 (deg): the neutral V is 2 alpha_c.
    pub alpha_c: f64,
    /// The point's scene, parsed and validated once.
    pub scene: Scene,
}

impl PointData {
    /// A parameter by its `/parameters` key.
    pub fn param(&self, key: &str) -> f64 {
        self.params
            .iter()
            .find(|(k, _)| k == key)
            .map_or(f64::NAN, |p| p.1)
    }

    /// Centre bot of `chain` in run `r` at frame `f`: `[x, y, heading]`.
    pub fn centre_at(&self, r: usize, f: usize, chain: usize) -> [f64; 3] {
        let b = ((r * self.frames + f) * self.chains + chain) * 3;
        [self.centre[b], self.centre[b + 1], self.centre[b + 2]]
    }

    /// Object `o` in run `r` at frame `f`: `[x, y, angle]`.
    pub fn object_at(&self, r: usize, f: usize, o: usize) -> [f64; 3] {
        let b = ((r * self.frames + f) * self.objects + o) * 3;
        [
            self.object_track[b],
            self.object_track[b + 1],
            self.object_track[b + 2],
        ]
    }

    /// Interval between frames (s).
    pub fn frame_dt(&self) -> f64 {
        if self.time.len() >= 2 {
            self.time[1] - self.time[0]
        } else {
            f64::NAN
        }
    }

    /// Duration of a run (s).
    pub fn duration(&self) -> f64 {
        self.time.last().copied().unwrap_or(0.0)
    }
}

/// The `/parameters` keys the analysis reads and the `points` table reports (`physics.v0`,
/// `linkbot0.theta_c`, ...): the specs marked `in_tables` in the one parameter table
/// ([`linkbots_sim::params::PARAMS`]), chain 0's for per-chain ones, in that table's order.
pub fn param_keys() -> Vec<String> {
    linkbots_sim::params::PARAMS
        .iter()
        .filter(|p| p.in_tables)
        .map(|p| p.resolved_key(0))
        .collect()
}

fn num(v: Option<&Value>) -> Option<f64> {
    match v? {
        Value::Float(f) => Some(*f),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// Walls and objects of a scene document.
fn scene_geometry(doc: &Table) -> (Vec<Wall>, Vec<(String, f64)>) {
    let walls = linkbots_scene::wall_entries(doc);
    let mut objects = Vec::new();
    if let Some(Value::Array(os)) = doc.get("object") {
        for o in os {
            let Value::Table(t) = o else { continue };
            let shape = match t.get("shape") {
                Some(Value::String(s)) => s.clone(),
                _ => "disc".to_string(),
            };
            objects.push((shape, num(t.get("size")).unwrap_or(f64::NAN)));
        }
    }
    (walls, objects)
}

/// Reads one point file through the ensemble's point-file reader (which checks every dataset
/// of the schema against the sizes in the file) and parses its scene once. Errors are one line
/// naming the file and the problem.
pub fn load(path: &Path) -> Result<PointData, Error> {
    let shown = path.display().to_string();
    let pf = read_point(path)?;
    let attr_f64 = |group: &str, key: &str| match pf.attr(group, key) {
        Some(Attr::F64(v)) => v,
        Some(Attr::I64(v)) => v as f64,
        _ => f64::NAN,
    };
    // Numbers as numbers; strings and lists (an object's shape, an inverted link, a position)
    // as their text; a key this point does not set is left out (a null cell).
    let swept = pf
        .swept
        .iter()
        .filter_map(|(k, v)| {
            let v = match v {
                Attr::F64(v) => Swept::Num(*v),
                Attr::I64(v) => Swept::Num(*v as f64),
                Attr::Str(t) => Swept::Text(t.clone()),
                _ => return None,
            };
            Some((k.clone(), v))
        })
        .collect();
    let params = param_keys()
        .into_iter()
        .map(|k| {
            let v = attr_f64("parameters", &k);
            (k, v)
        })
        .collect();
    let alpha_c = attr_f64("parameters", "linkbot0.alpha_c");
    let (scene, doc) =
        linkbots_scene::parse_document(&pf.scene_text, &shown, "point").map_err(|source| {
            Error::SceneAttribute {
                path: path.to_path_buf(),
                source,
            }
        })?;
    let (walls, object_shapes) = scene_geometry(&doc);
    let PointFile {
        index,
        name,
        time,
        dims,
        runs,
        records: rec,
        ..
    } = pf;
    let full0 = (rec.full_runs > 0).then(|| {
        let n = dims.chain_len.first().copied().unwrap_or(0);
        let mut pos = rec.full_pos;
        (rec.full_runs, n, std::mem::take(&mut pos[0]))
    });
    let final_pos = dims.chain_len.iter().copied().zip(rec.final_pos).collect();
    Ok(PointData {
        path: path.to_path_buf(),
        index,
        name,
        swept,
        params,
        alpha_c,
        time,
        runs,
        frames: dims.frames,
        chains: dims.chains,
        objects: dims.objects,
        seed_index: rec.seed_index,
        status: rec.status,
        centre: rec.centre,
        object_track: rec.objects,
        object_gap: rec.object_gap,
        touched: rec.touched,
        left_surface: rec.left_surface,
        reached_boundary: rec.reached_boundary,
        centre_crossed: rec.centre_crossed,
        chain_crossed: rec.chain_crossed,
        chain_last_crossed: rec.chain_last_crossed,
        final_pos,
        full0,
        walls,
        object_shapes,
        scene,
    })
}

/// The point files of an ensemble directory, in point order; an error naming the directory when
/// it is not an ensemble (no `sweep.lock`, no point files) or only has unmerged blocks.
pub fn point_files(dir: &Path) -> Result<Vec<PathBuf>, Error> {
    let rd = std::fs::read_dir(dir).map_err(|source| Error::ReadDir {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut files: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("point-") && n.ends_with(".h5"))
        })
        .collect();
    files.sort();
    if files.is_empty() {
        let has_lock = dir.join(linkbots_ensemble::store::LOCK).exists();
        let has_parts = dir.join("parts").is_dir();
        return Err(Error::NotAnEnsemble {
            dir: dir.to_path_buf(),
            why: if has_parts {
                NotEnsemble::Unmerged
            } else if has_lock {
                NotEnsemble::Unfinished
            } else {
                NotEnsemble::Nothing
            },
        });
    }
    // A killed or still-running ensemble has fewer point files than its lock says: refuse it
    // rather than analyse the points that happen to be there as if they were the sweep.
    if let Some(points) = locked_points(dir)
        && files.len() < points
    {
        return Err(Error::NotAnEnsemble {
            dir: dir.to_path_buf(),
            why: NotEnsemble::Partial {
                have: files.len(),
                points,
            },
        });
    }
    Ok(files)
}

/// Whether `dir` is an ensemble output directory (it has the ensemble's `sweep.lock`).
pub fn is_ensemble(dir: &Path) -> bool {
    dir.join(linkbots_ensemble::store::LOCK).is_file()
}

/// The `runs/status` of one point file (0 ok; the failure codes of
/// `linkbots_ensemble::pointfile`), read alone: a caller that only counts failed runs need not
/// load the tracks.
pub fn statuses(path: &Path) -> Result<Vec<i64>, Error> {
    let bad = |e| {
        Error::Point(linkbots_ensemble::Error::File {
            path: path.to_path_buf(),
            problem: Box::new(linkbots_ensemble::FileProblem::NotHdf5(Box::new(e))),
        })
    };
    let r = linkbots_h5::H5Reader::open(path).map_err(bad)?;
    r.i64s("runs/status").map(|(_, v)| v).map_err(bad)
}

/// The point count `sweep.lock` records (`None` without a readable lock: a directory of point
/// files copied without it is analysed as it is).
fn locked_points(dir: &Path) -> Option<usize> {
    let text = std::fs::read_to_string(dir.join(linkbots_ensemble::store::LOCK)).ok()?;
    let t: toml::Table = text.parse().ok()?;
    t.get("points")?.as_integer().map(|n| n as usize)
}

/// Point data built in memory for unit tests of per-run measurements.
#[cfg(test)]
pub(crate) mod testing {
    use super::*;

    /// One run of one chain whose centre bot follows `track` (heading 0), frames `dt` apart,
    /// along a wall from (-100, 0) to (100, 0).
    pub(crate) fn point_with_centre(dt: f64, track: &[[f64; 2]]) -> PointData {
        let frames = track.len();
        PointData {
            path: PathBuf::from("test.h5"),
            index: 0,
            name: String::new(),
            swept: Vec::new(),
            params: Vec::new(),
            time: (0..frames).map(|f| f as f64 * dt).collect(),
            runs: 1,
            frames,
            chains: 1,
            objects: 0,
            seed_index: vec![0],
            status: vec![0],
            centre: track.iter().flat_map(|q| [q[0], q[1], 0.0]).collect(),
            object_track: Vec::new(),
            object_gap: Vec::new(),
            touched: vec![-1.0],
            left_surface: vec![-1.0],
            reached_boundary: vec![-1.0],
            centre_crossed: Vec::new(),
            chain_crossed: Vec::new(),
            chain_last_crossed: Vec::new(),
            final_pos: vec![(1, track.last().map_or(Vec::new(), |q| q.to_vec()))],
            full0: None,
            walls: vec![Wall::Segment {
                a: [-100.0, 0.0],
                b: [100.0, 0.0],
                gap: 0.0,
                gap_at: 0.5,
            }],
            object_shapes: Vec::new(),
            alpha_c: f64::NAN,
            scene: Scene::empty("test"),
        }
    }
}
