//! Reading block and point files back through the schema's dataset table: blocks of a sweep
//! being resumed or merged ([`read_records`], which knows the sizes from the sweep), and any
//! finished point file on its own ([`read_point`], which reads the sizes from the file and
//! checks every dataset against them). Errors name the file and the dataset.

use super::layout::{Dims, Field, Kind, Records, datasets};
use crate::{Error, FileProblem};
use linkbots_h5::{Attr, H5Reader};
use std::path::{Path, PathBuf};

/// Dataset `p` could not be read.
fn dataset_err(p: &str, e: linkbots_h5::H5Error) -> FileProblem {
    FileProblem::Dataset {
        dataset: p.to_string(),
        source: Box::new(e),
    }
}

/// Every dataset of the table for `d`, `runs` and `full`, read into [`Records`]; a dataset of
/// another shape than the table's is an error naming it.
fn read_datasets(
    r: &H5Reader,
    d: &Dims,
    runs: usize,
    full: usize,
    bad: &dyn Fn(FileProblem) -> Error,
) -> Result<Records, Error> {
    let mut rec = Records::empty(d.chain_len.len());
    rec.full_runs = full;
    for spec in datasets(d, runs, full) {
        let p = spec.path.as_str();
        let wrong = |got: Vec<usize>| {
            bad(FileProblem::Shape {
                dataset: p.to_string(),
                found: got,
                expected: spec.shape.clone(),
            })
        };
        match spec.kind {
            Kind::I64 => {
                let (shape, v) = r.i64s(p).map_err(|e| bad(dataset_err(p, e)))?;
                if shape != spec.shape {
                    return Err(wrong(shape));
                }
                if let Some(Field::I64(slot)) = rec.field(p) {
                    *slot = v;
                }
            }
            Kind::F64 => {
                let (shape, v) = r.f64s(p).map_err(|e| bad(dataset_err(p, e)))?;
                if shape != spec.shape {
                    return Err(wrong(shape));
                }
                if let Some(Field::F64(slot)) = rec.field(p) {
                    *slot = v;
                }
            }
        }
    }
    Ok(rec)
}

/// Reads records of `runs` runs back, checking that the file belongs to this sweep and that
/// every dataset has the expected shape. Errors name the file and the dataset.
pub fn read_records(
    path: &Path,
    fingerprint: &str,
    d: &Dims,
    runs: usize,
    full: usize,
) -> Result<Records, Error> {
    let bad = |problem: FileProblem| Error::File {
        path: path.to_path_buf(),
        problem: Box::new(problem),
    };
    let r = H5Reader::open(path).map_err(|e| bad(FileProblem::Open(Box::new(e))))?;
    match r.attr("", "sweep_fingerprint") {
        Ok(Attr::Str(f)) if f == fingerprint => {}
        Ok(Attr::Str(f)) => {
            return Err(bad(FileProblem::OtherSweep {
                found: f,
                expected: fingerprint.to_string(),
            }));
        }
        _ => {
            return Err(bad(FileProblem::NoFingerprint));
        }
    }
    read_datasets(&r, d, runs, full, &bad)
}

/// A finished point file: what it says about itself, its sizes and its records.
pub struct PointFile {
    /// The file.
    pub path: PathBuf,
    /// Point index in its sweep (-1 when the file does not say).
    pub index: i64,
    /// The point's name in its sweep (`[[point]] name = "..."`), empty when unnamed.
    pub name: String,
    /// The sweep file's text.
    pub sweep_text: String,
    /// The point's swept values: the `point` group, one attribute per dotted key of the sweep
    /// that this point sets (`linkbot.0.alpha_s`, `wall.0.gap`), in TOML's key order (by key,
    /// segment by segment, as the sweep's `[grid]` lists them). What the sweep varies is
    /// recorded here, so no reader parses the sweep's text again.
    pub swept: Vec<(String, Attr)>,
    /// The point's resolved scene document (TOML).
    pub scene_text: String,
    /// Frame times (s).
    pub time: Vec<f64>,
    /// Sizes read from the file.
    pub dims: Dims,
    /// Runs in the file.
    pub runs: usize,
    /// Every dataset.
    pub records: Records,
    reader: H5Reader,
}

impl PointFile {
    /// An attribute of the root (`""`), `parameters` or `point` group.
    pub fn attr(&self, group: &str, key: &str) -> Option<Attr> {
        self.reader.attr(group, key).ok()
    }
}

/// Reads one merged point file, taking its sizes from the file itself (the caller has only the
/// path, not the sweep) and checking every dataset of the schema against them.
pub fn read_point(path: &Path) -> Result<PointFile, Error> {
    let bad = |problem: FileProblem| Error::File {
        path: path.to_path_buf(),
        problem: Box::new(problem),
    };
    let r = H5Reader::open(path).map_err(|e| bad(FileProblem::NotHdf5(Box::new(e))))?;
    let text = |name: &str| -> Result<String, Error> {
        match r.attr("", name) {
            Ok(Attr::Str(s)) => Ok(s),
            _ => Err(bad(FileProblem::NoAttribute { name: name.into() })),
        }
    };
    let kind = text("kind")?;
    if kind != "point" {
        return Err(bad(FileProblem::Kind { found: kind }));
    }
    let int = |name: &str| match r.attr("", name) {
        Ok(Attr::I64(i)) => Some(i),
        Ok(Attr::F64(f)) => Some(f as i64),
        _ => None,
    };
    let shape = |p: &str| -> Result<Vec<usize>, Error> {
        // Sizes only: the values are read once, below, through the dataset table.
        r.shape(p).map_err(|e| bad(dataset_err(p, e)))
    };
    let ts = shape("time")?;
    let cs = shape("centre/value")?;
    if cs.len() != 4 || cs[3] != 3 || ts != [cs[1]] {
        return Err(bad(FileProblem::CentreShape {
            frames: ts.first().copied().unwrap_or(0),
            found: cs,
        }));
    }
    let (runs, frames, chains) = (cs[0], cs[1], cs[2]);
    if chains == 0 {
        return Err(bad(FileProblem::NoChains));
    }
    let cw = shape("events/centre_crossed_wall")?;
    if cw.len() != 3 || cw[..2] != [runs, chains] {
        return Err(bad(FileProblem::Layout {
            dataset: "events/centre_crossed_wall".into(),
            found: cw,
            expected: format!("[{runs}, {chains}, walls]"),
        }));
    }
    let objects = if r.has("objects/value") {
        let os = shape("objects/value")?;
        if os.len() != 4 || os[..2] != [runs, frames] || os[3] != 3 {
            return Err(bad(FileProblem::Layout {
                dataset: "objects/value".into(),
                found: os,
                expected: format!("[{runs}, {frames}, objects, 3]"),
            }));
        }
        os[2]
    } else {
        0
    };
    let mut chain_len = Vec::new();
    for c in 0..chains {
        let p = format!("final/linkbot{c}/position");
        let fs = shape(&p)?;
        if fs.len() != 3 || fs[0] != runs || fs[2] != 2 {
            return Err(bad(FileProblem::Layout {
                dataset: p,
                found: fs,
                expected: format!("[{runs}, n, 2]"),
            }));
        }
        chain_len.push(fs[1]);
    }
    let full = if r.has("full/linkbot0/position") {
        shape("full/linkbot0/position")?
            .first()
            .copied()
            .unwrap_or(0)
    } else {
        0
    };
    let dt = match r.attr("", "dt") {
        Ok(Attr::F64(v)) => v,
        _ => f64::NAN,
    };
    let dims = Dims {
        frames,
        chains,
        chain_len,
        objects,
        walls: cw[2],
        steps: int("steps").unwrap_or(0).max(0) as u64,
        every: int("record_every").unwrap_or(1).max(1) as u64,
        dt,
    };
    let records = read_datasets(&r, &dims, runs, full, &bad)?;
    let swept = swept_values(&r).map_err(|e| bad(FileProblem::Swept(Box::new(e))))?;
    let (_, time) = r.f64s("time").map_err(|e| bad(dataset_err("time", e)))?;
    Ok(PointFile {
        path: path.to_path_buf(),
        index: int("point").unwrap_or(-1),
        name: match r.attr("", "point_name") {
            Ok(Attr::Str(s)) => s,
            _ => String::new(),
        },
        sweep_text: text("sweep_text")?,
        swept,
        scene_text: text("scene_text")?,
        time,
        dims,
        runs,
        records,
        reader: r,
    })
}

/// The `point` group's attributes, ordered by their dotted keys segment by segment (`a.b`
/// before `a_c`, `linkbot.10` before `linkbot.2`, as TOML orders a table's keys).
fn swept_values(r: &H5Reader) -> Result<Vec<(String, Attr)>, linkbots_h5::H5Error> {
    let mut names = r.attr_names("point")?;
    names.sort_by(|a, b| a.split('.').cmp(b.split('.')));
    names
        .into_iter()
        .map(|k| Ok((k.clone(), r.attr("point", &k)?)))
        .collect()
}
