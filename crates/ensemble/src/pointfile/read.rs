//! Reading block and point files back through the schema's dataset table: blocks of a sweep
//! being resumed or merged ([`read_records`], which knows the sizes from the sweep), and any
//! finished point file on its own ([`read_point`], which reads the sizes from the file and
//! checks every dataset against them). Errors name the file and the dataset.

use super::layout::{Dims, Field, Kind, Records, datasets};
use crate::Error;
use linkbots_h5::{Attr, H5Reader};
use std::path::{Path, PathBuf};

/// Every dataset of the table for `d`, `runs` and `full`, read into [`Records`]; a dataset of
/// another shape than the table's is an error naming it.
fn read_datasets(
    r: &H5Reader,
    d: &Dims,
    runs: usize,
    full: usize,
    bad: &dyn Fn(String) -> Error,
) -> Result<Records, Error> {
    let mut rec = Records::empty(d.chain_len.len());
    rec.full_runs = full;
    for spec in datasets(d, runs, full) {
        let p = spec.path.as_str();
        let wrong = |got: &[usize]| {
            bad(format!(
                "dataset /{p} has shape {got:?}, expected {:?} (truncated or inconsistent file)",
                spec.shape
            ))
        };
        match spec.kind {
            Kind::I64 => {
                let (shape, v) = r.i64s(p).map_err(|e| bad(format!("dataset /{p}: {e}")))?;
                if shape != spec.shape {
                    return Err(wrong(&shape));
                }
                if let Some(Field::I64(slot)) = rec.field(p) {
                    *slot = v;
                }
            }
            Kind::F64 => {
                let (shape, v) = r.f64s(p).map_err(|e| bad(format!("dataset /{p}: {e}")))?;
                if shape != spec.shape {
                    return Err(wrong(&shape));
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
    let shown = path.display();
    let bad = |m: String| Error::new(format!("{shown}: {m}"));
    let r = H5Reader::open(path).map_err(|e| bad(format!("cannot open ({e})")))?;
    match r.attr("", "sweep_fingerprint") {
        Ok(Attr::Str(f)) if f == fingerprint => {}
        Ok(Attr::Str(f)) => {
            return Err(bad(format!(
                "written by a different sweep (fingerprint {f}, this sweep {fingerprint})"
            )));
        }
        _ => {
            return Err(bad(
                "no sweep_fingerprint attribute: not an ensemble file".into()
            ));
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
    let shown = path.display().to_string();
    let bad = |m: String| Error::new(format!("{shown}: {m}"));
    let r = H5Reader::open(path).map_err(|e| bad(format!("cannot read as HDF5 ({e})")))?;
    let text = |name: &str| -> Result<String, Error> {
        match r.attr("", name) {
            Ok(Attr::Str(s)) => Ok(s),
            _ => Err(bad(format!(
                "no `{name}` attribute: not an ensemble point file (written by `linkbots ensemble`)"
            ))),
        }
    };
    let kind = text("kind")?;
    if kind != "point" {
        return Err(bad(format!(
            "kind = {kind:?}: expected a merged point file (\"point\")"
        )));
    }
    let int = |name: &str| match r.attr("", name) {
        Ok(Attr::I64(i)) => Some(i),
        Ok(Attr::F64(f)) => Some(f as i64),
        _ => None,
    };
    let shape = |p: &str| -> Result<Vec<usize>, Error> {
        r.f64s(p)
            .map(|(s, _)| s)
            .map_err(|e| bad(format!("dataset /{p}: {e}")))
    };
    let ts = shape("time")?;
    let cs = shape("centre/value")?;
    if cs.len() != 4 || cs[3] != 3 || ts != [cs[1]] {
        return Err(bad(format!(
            "dataset /centre/value has shape {cs:?} with {} frames in /time; expected [runs, frames, chains, 3]",
            ts.first().copied().unwrap_or(0)
        )));
    }
    let (runs, frames, chains) = (cs[0], cs[1], cs[2]);
    if chains == 0 {
        return Err(bad(
            "dataset /centre/value has no chains: nothing to analyse".into(),
        ));
    }
    let cw = shape("events/centre_crossed_wall")?;
    if cw.len() != 3 || cw[..2] != [runs, chains] {
        return Err(bad(format!(
            "dataset /events/centre_crossed_wall has shape {cw:?}, expected [{runs}, {chains}, walls]"
        )));
    }
    let objects = if r.has("objects/value") {
        let os = shape("objects/value")?;
        if os.len() != 4 || os[..2] != [runs, frames] || os[3] != 3 {
            return Err(bad(format!(
                "dataset /objects/value has shape {os:?}, expected [{runs}, {frames}, objects, 3]"
            )));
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
            return Err(bad(format!(
                "dataset /{p} has shape {fs:?}, expected [{runs}, n, 2]"
            )));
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
    let (_, time) = r
        .f64s("time")
        .map_err(|e| bad(format!("dataset /time: {e}")))?;
    Ok(PointFile {
        path: path.to_path_buf(),
        index: int("point").unwrap_or(-1),
        name: match r.attr("", "point_name") {
            Ok(Attr::Str(s)) => s,
            _ => String::new(),
        },
        sweep_text: text("sweep_text")?,
        scene_text: text("scene_text")?,
        time,
        dims,
        runs,
        records,
        reader: r,
    })
}
