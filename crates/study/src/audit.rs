//! `linkbots audit DIR`: solid bodies checked from an ensemble's recorded full-chain tracks.
//!
//! For every point file of the directory it reads the resolved scene (the `scene_text`
//! attribute), every chain's full tracks (`/full/linkbot<i>/position`, the first `full_tracks`
//! seeds) and the object poses, and counts the frames in which a link crosses a wall, enters an
//! object or crosses another link, and the worst link stretch |l - L| / L
//! (`linkbots_analysis::solid`, geometry only). It reads the datasets by name, so it also audits
//! ensembles written by older versions of linkbots.

use linkbots_analysis::solid::{Audit, audit_frame, scene_links};
use linkbots_h5::{Attr, H5Reader};
use std::path::{Path, PathBuf};

/// Every point file of ensemble directory `dir`, audited: (file, runs, counts).
pub fn audit_dir(dir: &Path) -> Result<Vec<(PathBuf, usize, Audit)>, String> {
    let files = linkbots_analysis::point::point_files(dir).map_err(|e| e.to_string())?;
    files
        .into_iter()
        .map(|f| audit_file(&f).map(|(runs, au)| (f, runs, au)))
        .collect()
}

/// Audits one point file: its runs with full tracks, and the counts over their frames (no full
/// tracks: zero runs).
pub fn audit_file(path: &Path) -> Result<(usize, Audit), String> {
    let shown = path.display().to_string();
    let bad = |m: String| format!("{shown}: {m}");
    let r = H5Reader::open(path).map_err(|e| bad(format!("cannot read as HDF5 ({e})")))?;
    let Ok(Attr::Str(text)) = r.attr("", "scene_text") else {
        return Err(bad(
            "no scene_text attribute: not an ensemble point file".into()
        ));
    };
    let scene = linkbots_scene::parse(&text, &shown, "audit").map_err(|e| bad(e.to_string()))?;
    let links = scene_links(&scene);
    let mut tracks = Vec::new();
    for (i, ch) in scene.linkbots.iter().enumerate() {
        let p = format!("full/linkbot{i}/position");
        if !r.has(&p) {
            return Ok((0, Audit::default()));
        }
        let (shape, v) = r.f64s(&p).map_err(|e| bad(format!("dataset /{p}: {e}")))?;
        if shape.len() != 4 || shape[2] != ch.n || shape[3] != 2 {
            return Err(bad(format!(
                "dataset /{p} has shape {shape:?}, expected [runs, frames, {}, 2]",
                ch.n
            )));
        }
        tracks.push((shape, v));
    }
    let (runs, frames) = tracks.first().map_or((0, 0), |(s, _)| (s[0], s[1]));
    let no = scene.objects.len();
    let objects = if no > 0 {
        let (shape, v) = r
            .f64s("objects/value")
            .map_err(|e| bad(format!("dataset /objects/value: {e}")))?;
        if shape.len() != 4 || shape[1] != frames || shape[2] != no {
            return Err(bad(format!("dataset /objects/value has shape {shape:?}")));
        }
        v
    } else {
        Vec::new()
    };
    let mut total = Audit::default();
    for run in 0..runs {
        for f in 0..frames {
            let mut bots = Vec::with_capacity(scene.bot_count());
            for ((_, v), ch) in tracks.iter().zip(&scene.linkbots) {
                for k in 0..ch.n {
                    let i = ((run * frames + f) * ch.n + k) * 2;
                    bots.push([v[i], v[i + 1]]);
                }
            }
            let objs: Vec<[f64; 3]> = (0..no)
                .map(|o| {
                    let i = ((run * frames + f) * no + o) * 3;
                    [objects[i], objects[i + 1], objects[i + 2]]
                })
                .collect();
            total.add(&audit_frame(&scene, &links, &bots, &objs));
        }
    }
    Ok((runs, total))
}
