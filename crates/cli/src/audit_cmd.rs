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

/// Arguments of `linkbots audit`.
#[derive(clap::Args)]
pub struct AuditArgs {
    /// Ensemble directory (point-NNNN.h5 files with full tracks).
    pub dir: PathBuf,
}

fn audit_file(path: &Path) -> Result<(usize, Audit), String> {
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

/// Runs the command: one line per point and a total; non-zero exit if any frame is violated.
pub fn run(a: AuditArgs) -> Result<(), String> {
    let files = linkbots_analysis::point::point_files(&a.dir).map_err(|e| e.to_string())?;
    let mut total = Audit::default();
    println!("point | runs | frames | link-wall | link-object | link-link | worst stretch");
    for f in &files {
        let (runs, au) = audit_file(f)?;
        println!(
            "{} | {runs} | {} | {} | {} | {} | {:.4}",
            f.file_name()
                .map_or_else(String::new, |s| s.to_string_lossy().into_owned()),
            au.frames,
            au.wall_frames,
            au.object_frames,
            au.link_frames,
            au.worst_stretch
        );
        total.add(&au);
    }
    let pct = |k: u64| 100.0 * k as f64 / (total.frames.max(1)) as f64;
    println!(
        "total | | {} | {} ({:.2} %) | {} ({:.2} %) | {} ({:.2} %) | {:.4}",
        total.frames,
        total.wall_frames,
        pct(total.wall_frames),
        total.object_frames,
        pct(total.object_frames),
        total.link_frames,
        pct(total.link_frames),
        total.worst_stretch
    );
    if total.violations() > 0 {
        return Err(format!(
            "{}: {} of {} recorded frames have a link through a wall, an object or another link",
            a.dir.display(),
            total.violations(),
            total.frames
        ));
    }
    Ok(())
}
