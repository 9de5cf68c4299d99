//! Every paper scene in `pipelines/scenes/` loads, runs 20 s without NaN, and keeps link lengths
//! and overlaps within the stated tolerances (docs/model.md, "Tolerances").
#![allow(clippy::unwrap_used)]

use linkbots_sim::{Plan, run_batch};
use std::path::PathBuf;

/// Largest allowed relative link-length error |r - L| / L. Links are rigid (projected every
/// step); before that they were penalty springs that stretched up to 16 % in jammed scenes.
const LINK_TOL: f64 = 0.02;
/// Largest allowed overlap of two bots, as a fraction of d.
const OVERLAP_TOL: f64 = 0.2;
/// Largest allowed penetration of a bot into a wall, as a fraction of d.
const WALL_TOL: f64 = 1e-9;

fn scene_files() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../pipelines/scenes");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn the_paper_scenes_are_all_there() {
    let names: Vec<String> = scene_files()
        .iter()
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    for want in [
        "free-bot",
        "free-linkbot",
        "wall",
        "gap",
        "channel",
        "broken-walls",
        "broken-walls-open",
        "curved-r3.5",
        "curved-r2.8",
        "curved-r2",
        "curved-three",
        "mobile-disc",
        "two-linkbots-gap",
    ] {
        assert!(names.iter().any(|n| n == want), "missing scene {want}");
    }
}

#[test]
fn every_scene_runs_20_s_within_tolerances() {
    for path in scene_files() {
        let loaded = linkbots_scene::load(&path).unwrap();
        let mut scene = loaded.scene;
        scene.integrator.duration = 20.0;
        let plan = Plan::compile(&scene);
        let d = plan.d;
        let tracks = run_batch(&plan, 2024, &[0, 1, 2, 3], 20).unwrap();
        let (mut link_err, mut overlap, mut wall_pen): (f64, f64, f64) = (0.0, 0.0, 0.0);
        for t in &tracks {
            let name = path.display();
            assert!(t.failure.is_none(), "{name}: {:?}", t.failure);
            assert_eq!(t.frames(), 1001, "{name}");
            assert!(t.x.iter().chain(&t.y).chain(&t.phi).all(|v| v.is_finite()));
            let nb = plan.topo.bots;
            for f in 0..t.frames() {
                let p = |b: usize| [t.x[f * nb + b], t.y[f * nb + b]];
                for l in &plan.topo.links {
                    let r = linkbots_sim::geometry::dist2(p(l.inner), p(l.outer)).sqrt();
                    link_err = link_err.max((r - l.rest).abs() / l.rest);
                }
                for i in 0..nb {
                    for j in i + 1..nb {
                        let r = linkbots_sim::geometry::dist2(p(i), p(j)).sqrt();
                        overlap = overlap.max((d - r) / d);
                    }
                    for w in &plan.walls {
                        let q = linkbots_sim::geometry::nearest_on_wall(p(i), w);
                        let r = linkbots_sim::geometry::dist2(p(i), q).sqrt();
                        wall_pen = wall_pen.max((plan.radius - r) / d);
                    }
                }
            }
        }
        eprintln!(
            "{}: max link error {:.3}, max overlap {:.3} d, max wall penetration {:.2e} d",
            path.display(),
            link_err,
            overlap,
            wall_pen
        );
        assert!(
            link_err < LINK_TOL,
            "{}: link error {link_err}",
            path.display()
        );
        assert!(
            overlap < OVERLAP_TOL,
            "{}: overlap {overlap} d",
            path.display()
        );
        assert!(
            wall_pen < WALL_TOL,
            "{}: wall penetration {wall_pen} d",
            path.display()
        );
    }
}
