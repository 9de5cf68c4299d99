//! `linkbots audit DIR`: its argument and the table it prints; the audit is
//! `linkbots_study::audit`.

use linkbots_analysis::solid::Audit;
use linkbots_study::audit::audit_dir;
use std::path::PathBuf;

/// Arguments of `linkbots audit`.
#[derive(clap::Args)]
pub struct AuditArgs {
    /// Ensemble directory (point-NNNN.h5 files with full tracks).
    pub dir: PathBuf,
}

/// Runs the command: one line per point and a total; non-zero exit if any frame is violated.
pub fn run(a: AuditArgs) -> Result<(), String> {
    let mut total = Audit::default();
    println!("point | runs | frames | link-wall | link-object | link-link | worst stretch");
    for (f, runs, au) in audit_dir(&a.dir)? {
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
