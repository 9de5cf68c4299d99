//! Solid bodies over every shipped sweep (issue 12): no recorded frame may have a link through a
//! wall, inside an object or across another link, and no link may be more than 2 % off its
//! length.
//!
//! Every sweep in `pipelines/sweeps/` and `pipelines/check/` whose scene has walls, objects or
//! several chains runs `LINKBOTS_SOLID_SEEDS` seeds (default 32) at each of its points, or at
//! `LINKBOTS_SOLID_POINTS` of them (default 64) spread evenly through a larger sweep (every k-th
//! point; `all` for every point), with the sweep's own duration, time step and record interval.
//! Every recorded frame of every bot is checked by `linkbots_analysis::solid`, which works from
//! the recorded positions alone (not the engine's contact code). The per-scene counts are
//! printed (`--nocapture`).
//!
//! Why a cap: the 306-cell `phase-diagram-full` alone was half of this test's time (about 250 s
//! of CI on 2 cores), and its cells are the straight-wall scene of `gaits-phase` and the theta_s
//! panels at other angles; 62 of them (every 5th: all 18 theta_c and all 17 alpha_s values
//! occur, 5 being coprime to both) keep every angle in the audit. The hand-run 1000-seed audit
//! covers every point (`docs/scenes.md`).
//!
//! Why 32 seeds, not 64 (issue 31): this test was 600 s of a 2-core CI machine without
//! AVX-512 and 199 s here, the largest single test; halving its seeds pays for the fuzzing and
//! fault-injection phases added to CI (`docs/reliability.md`). No shipped sweep has ever shown a
//! violation at any seed count, including the 1000-seed hand audit.
//!
//! Run: `cargo test --release -p linkbots --test solid_bodies -- --nocapture`; at 1000 seeds for
//! some sweeps: `LINKBOTS_SOLID_SEEDS=1000 LINKBOTS_SOLID_POINTS=all
//! LINKBOTS_SOLID_ONLY=gap-width.toml,two-linkbots.toml ...`.
#![allow(clippy::unwrap_used)]

mod common;

use linkbots_analysis::solid::{Audit, audit_frame, scene_links};
use linkbots_sim::{Plan, run_batch};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Worst relative link-length error allowed in a shipped sweep.
const STRETCH_TOL: f64 = 0.02;

fn sweep_files() -> Vec<PathBuf> {
    let mut files = Vec::new();
    for dir in ["pipelines/sweeps", "pipelines/check"] {
        for e in std::fs::read_dir(common::repo(dir)).unwrap() {
            let p = e.unwrap().path();
            let is_sweep = std::fs::read_to_string(&p)
                .is_ok_and(|t| t.lines().any(|l| l.trim_start().starts_with("scene")));
            if p.extension().is_some_and(|x| x == "toml") && is_sweep {
                files.push(p);
            }
        }
    }
    files.sort();
    files
}

/// Audits one point: `seeds` runs, every recorded frame.
fn audit_point(scene: &linkbots_sim::Scene, base_seed: u64, seeds: u64) -> Audit {
    let plan = Plan::compile(scene);
    let links = scene_links(scene);
    let replicas: Vec<u64> = (0..seeds).collect();
    let tracks = run_batch(&plan, base_seed, &replicas, scene.integrator.record_every).unwrap();
    let nb = scene.bot_count();
    let no = scene.objects.len();
    let mut total = Audit::default();
    for t in &tracks {
        assert!(
            t.failure.is_none(),
            "{}: replica {} failed: {:?}",
            scene.name,
            t.replica,
            t.failure
        );
        for f in 0..t.frames() {
            let bots: Vec<[f64; 2]> = (0..nb)
                .map(|b| [t.x[f * nb + b], t.y[f * nb + b]])
                .collect();
            let objs: Vec<[f64; 3]> = (0..no)
                .map(|o| {
                    let k = (f * no + o) * 3;
                    [t.objects[k], t.objects[k + 1], t.objects[k + 2]]
                })
                .collect();
            total.add(&audit_frame(scene, &links, &bots, &objs));
        }
    }
    total
}

#[test]
fn no_link_crosses_a_wall_an_object_or_another_link_in_any_shipped_sweep() {
    let seeds: u64 = std::env::var("LINKBOTS_SOLID_SEEDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(32);
    // LINKBOTS_SOLID_ONLY=a.toml,b.toml restricts the run to those sweeps (for the long
    // 1000-seed audit by hand); CI runs them all.
    let only: Option<Vec<String>> = std::env::var("LINKBOTS_SOLID_ONLY")
        .ok()
        .map(|s| s.split(',').map(|x| x.trim().to_string()).collect());
    let max_points: usize = match std::env::var("LINKBOTS_SOLID_POINTS").ok().as_deref() {
        Some("all") => usize::MAX,
        Some(s) => s.parse().expect("LINKBOTS_SOLID_POINTS: a count or `all`"),
        None => 64,
    };
    let mut jobs = Vec::new();
    for file in sweep_files() {
        let fname = file.file_name().unwrap().to_string_lossy().into_owned();
        if only.as_ref().is_some_and(|o| !o.contains(&fname)) {
            continue;
        }
        let sweep = linkbots_ensemble::sweep::load(&file, Some(seeds)).unwrap();
        let stride = sweep.points.len().div_ceil(max_points.max(1));
        for p in sweep.points.iter().step_by(stride) {
            let s = &p.scene;
            if s.walls.is_empty()
                && s.objects.is_empty()
                && s.linkbots.iter().filter(|c| c.n > 1).count() < 2
            {
                continue;
            }
            let name = file.file_name().unwrap().to_string_lossy().into_owned();
            jobs.push((name, p.index, s.clone(), sweep.base_seed));
        }
    }
    assert!(
        only.is_some() || jobs.len() > 50,
        "only {} points found",
        jobs.len()
    );
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|sc| {
        for _ in 0..threads {
            sc.spawn(|| {
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some((name, point, scene, base)) = jobs.get(k) else {
                        break;
                    };
                    let a = audit_point(scene, *base, seeds);
                    results.lock().unwrap().push((name.clone(), *point, a));
                }
            });
        }
    });
    let results = results.into_inner().unwrap();
    let mut per_sweep: BTreeMap<String, Audit> = BTreeMap::new();
    let mut bad = Vec::new();
    for (name, point, a) in &results {
        per_sweep.entry(name.clone()).or_default().add(a);
        if a.violations() > 0 || a.worst_stretch > STRETCH_TOL {
            bad.push(format!("{name} point {point}: {a:?}"));
        }
    }
    println!("sweep | frames | link-wall | link-object | link-link | worst stretch");
    for (name, a) in &per_sweep {
        println!(
            "{name} | {} | {} | {} | {} | {:.4}",
            a.frames, a.wall_frames, a.object_frames, a.link_frames, a.worst_stretch
        );
    }
    assert!(
        bad.is_empty(),
        "{} points violate solid bodies:\n{}",
        bad.len(),
        bad.join("\n")
    );
}

/// The settle rounds that unjam a replica (`Engine::settle` in the engine's `step.rs`) run per lane and restore the others
/// bit for bit, so a jammed replica's run must not depend on the replicas beside it in its
/// batch: the z = 3 cm broken-wall corridor (where chains jam and settle rounds run), each replica
/// alone and in a batch of 16, bit-identical.
#[test]
fn a_jammed_replica_runs_the_same_alone_and_in_a_batch() {
    let file = common::repo("pipelines/sweeps/broken-walls-z.toml");
    let sweep = linkbots_ensemble::sweep::load(&file, Some(16)).unwrap();
    let p = sweep
        .points
        .iter()
        .find(|p| p.scene.walls.len() == 2 && p.scene.linkbots[0].theta_c > 0.6)
        .unwrap();
    let mut scene = p.scene.clone();
    scene.integrator.duration = 15.0;
    let plan = Plan::compile(&scene);
    assert!(plan.settles());
    let replicas: Vec<u64> = (0..16).collect();
    let batch = run_batch(&plan, sweep.base_seed, &replicas, 50).unwrap();
    for t in &batch {
        let alone = linkbots_sim::run_one(&plan, sweep.base_seed, t.replica, 50).unwrap();
        assert_eq!(&alone, t, "replica {} differs alone", t.replica);
    }
}
