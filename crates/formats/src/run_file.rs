//! One run's trajectory as an HDF5 file in H5MD 1.1 layout (see `docs/data-format.md`).
//!
//! Besides the project's own groups (one per chain, in cm, 2-D), the file has `/particles/all`:
//! every bot and object as a 3-D point in nm. That group exists for the field's readers, whose
//! code sets its shape: MDAnalysis's H5MDReader opens only the first group under `/particles` in
//! name order (`all` sorts before `linkbot0` and `objects`), refuses a box whose `dimension` is
//! not 3, reads positions into an (atoms, 3) array, and knows only Angstrom, nm, pm and fm as
//! length units (not cm). The cm groups are kept unchanged for everyone else.

use linkbots_h5::{Attr, Data, Dataset, FileSpec};
use linkbots_scene::{Overrides, load, with_overrides};
use linkbots_sim::scene::Resolved;
use linkbots_sim::scene::Scene;
use linkbots_sim::{Plan, Track, run_one};
use std::path::Path;

/// The layout version written to every file (bump on any change of `docs/data-format.md`).
/// 2: H5MD 1.1 boxes, `/particles/all` (nm, 3-D), the `units` module.
pub const FORMAT_VERSION: i64 = 2;

/// Nanometres per centimetre: the scale of `/particles/all/position` (unit `nm`, the largest
/// length unit MDAnalysis's H5MD reader accepts).
pub const NM_PER_CM: f64 = 1e7;

/// H5MD species of a bot in `/particles/all`; objects are numbered after it by kind (the same
/// numbering as the GSD export's `typeid`).
const BOT_SPECIES: &str = "bot";

/// Identity of a run, recorded as root attributes.
pub struct RunInfo<'a> {
    /// The scene file's path as given.
    pub scene_file: &'a str,
    /// The scene file's text, verbatim.
    pub scene_text: &'a str,
    /// Seed.
    pub seed: u64,
    /// Replica id within the seed.
    pub replica: u64,
}

fn s(v: &str) -> Attr {
    Attr::Str(v.to_string())
}

/// Every resolved parameter of the scene (the engine's one list), as attributes.
pub fn parameter_attrs(scene: &Scene) -> Vec<(String, Attr)> {
    linkbots_sim::scene::resolved(scene)
        .into_iter()
        .map(|(k, v)| match v {
            Resolved::Num(x) => (k, Attr::F64(x)),
            Resolved::Text(t) => (k, s(t)),
        })
        .collect()
}

/// Builds the file for one replica's track.
pub fn run_file(plan: &Plan, track: &Track, info: &RunInfo) -> FileSpec {
    let scene = &plan.scene;
    let frames = track.frames();
    let nb = plan.topo.bots;
    let dt = plan.dt;
    let steps: Vec<i64> = track.steps.iter().map(|&k| k as i64).collect();
    let times: Vec<f64> = track.steps.iter().map(|&k| k as f64 * dt).collect();
    let (status, fail_kind, fail_step, fail_bot) = match track.failure {
        None => ("ok", "", -1, -1),
        Some(f) => ("failed", f.kind.name(), f.step as i64, f.bot as i64),
    };
    let mut spec = FileSpec {
        root_attrs: vec![
            ("linkbots_version".into(), s(linkbots_sim::VERSION)),
            ("format_version".into(), Attr::I64(FORMAT_VERSION)),
            ("created".into(), s(&linkbots_h5::now_iso8601())),
            ("scene_file".into(), s(info.scene_file)),
            ("scene_name".into(), s(&scene.name)),
            ("scene_text".into(), s(info.scene_text)),
            ("seed".into(), Attr::I64(info.seed as i64)),
            ("replica".into(), Attr::I64(info.replica as i64)),
            ("steps".into(), Attr::I64(plan.steps as i64)),
            ("kernels".into(), s(&plan.kernel_names())),
            ("status".into(), s(status)),
            ("failure_kind".into(), s(fail_kind)),
            ("failure_step".into(), Attr::I64(fail_step)),
            ("failure_bot".into(), Attr::I64(fail_bot)),
        ],
        groups: vec![
            (
                "h5md".into(),
                vec![("version".into(), Attr::I64s(vec![1, 1]))],
            ),
            ("h5md/author".into(), vec![("name".into(), s("linkbots"))]),
            (
                "h5md/creator".into(),
                vec![
                    ("name".into(), s("linkbots")),
                    ("version".into(), s(linkbots_sim::VERSION)),
                ],
            ),
            // The H5MD units module: every `unit` attribute below is an SI unit string.
            (
                "h5md/modules/units".into(),
                vec![
                    ("version".into(), Attr::I64s(vec![1, 0])),
                    ("system".into(), s("SI")),
                ],
            ),
            ("parameters".into(), parameter_attrs(scene)),
            box_group("particles/all", 3),
        ],
        datasets: Vec::new(),
    };
    let chunk_t = frames.clamp(1, 1024);
    let series =
        |spec: &mut FileSpec, base: &str, shape: Vec<usize>, data: Vec<f64>, unit: &str| {
            let mut chunk = shape.clone();
            chunk[0] = chunk_t;
            spec.datasets.push(Dataset {
                path: format!("{base}/step"),
                shape: vec![frames],
                data: Data::I64(steps.clone()),
                chunk: Some(vec![chunk_t]),
                compress: true,
                attrs: vec![],
            });
            spec.datasets.push(Dataset {
                path: format!("{base}/time"),
                shape: vec![frames],
                data: Data::F64(times.clone()),
                chunk: Some(vec![chunk_t]),
                compress: true,
                attrs: vec![("unit".into(), s("s"))],
            });
            spec.datasets.push(Dataset {
                path: format!("{base}/value"),
                shape,
                data: Data::F64(data),
                chunk: Some(chunk),
                compress: true,
                attrs: vec![("unit".into(), s(unit))],
            });
        };
    let no = plan.objects.len();
    let (names, species) = species(scene);
    let mut all = Vec::with_capacity(frames * (nb + no) * 3);
    for f in 0..frames {
        for b in 0..nb {
            all.extend([
                track.x[f * nb + b] * NM_PER_CM,
                track.y[f * nb + b] * NM_PER_CM,
                0.0,
            ]);
        }
        for o in 0..no {
            let k = (f * no + o) * 3;
            all.extend([
                track.objects[k] * NM_PER_CM,
                track.objects[k + 1] * NM_PER_CM,
                0.0,
            ]);
        }
    }
    series(
        &mut spec,
        "particles/all/position",
        vec![frames, nb + no, 3],
        all,
        "nm",
    );
    spec.datasets.push(Dataset {
        path: "particles/all/species".into(),
        shape: vec![nb + no],
        data: Data::I64(species),
        chunk: None,
        compress: false,
        attrs: vec![("names".into(), Attr::Strs(names))],
    });
    for (ci, ch) in scene.linkbots.iter().enumerate() {
        let (start, n) = (plan.topo.chain_start[ci], ch.n);
        let group = format!("particles/linkbot{ci}");
        let mut pos = Vec::with_capacity(frames * n * 2);
        let mut head = Vec::with_capacity(frames * n);
        for f in 0..frames {
            for b in start..start + n {
                pos.push(track.x[f * nb + b]);
                pos.push(track.y[f * nb + b]);
                head.push(track.phi[f * nb + b]);
            }
        }
        spec.groups.push((
            group.clone(),
            vec![
                ("n".into(), Attr::I64(n as i64)),
                ("l".into(), Attr::F64(ch.l)),
                ("theta_c".into(), Attr::F64(ch.theta_c.to_degrees())),
                ("theta_s".into(), Attr::F64(ch.theta_s.to_degrees())),
                ("alpha_s".into(), Attr::F64(ch.alpha_s.to_degrees())),
                (
                    "alpha_c".into(),
                    Attr::F64(ch.alpha_c(scene.physics.d).to_degrees()),
                ),
                (
                    "inverted_links".into(),
                    Attr::I64s(ch.inverted.iter().map(|&k| k as i64).collect()),
                ),
                ("centre_bot".into(), Attr::I64(((n - 1) / 2) as i64)),
            ],
        ));
        spec.groups.push(box_group(&group, 2));
        series(
            &mut spec,
            &format!("{group}/position"),
            vec![frames, n, 2],
            pos,
            "cm",
        );
        series(
            &mut spec,
            &format!("{group}/heading"),
            vec![frames, n],
            head,
            "rad",
        );
    }
    if no > 0 {
        let mut pos = Vec::with_capacity(frames * no * 2);
        let mut ang = Vec::with_capacity(frames * no);
        for f in 0..frames {
            for o in 0..no {
                let k = (f * no + o) * 3;
                pos.extend([track.objects[k], track.objects[k + 1]]);
                ang.push(track.objects[k + 2]);
            }
        }
        let kinds: Vec<&str> = plan.objects.iter().map(|o| o.spec.kind.as_str()).collect();
        spec.groups.push((
            "particles/objects".into(),
            vec![("kinds".into(), s(&kinds.join(",")))],
        ));
        spec.groups.push(box_group("particles/objects", 2));
        series(
            &mut spec,
            "particles/objects/position",
            vec![frames, no, 2],
            pos,
            "cm",
        );
        series(
            &mut spec,
            "particles/objects/angle",
            vec![frames, no],
            ang,
            "rad",
        );
    }
    spec
}

/// The H5MD `box` of a particles group: `dimension` and `boundary`. The plane is open (walls are
/// scene geometry, not periodic images), so every boundary is `none`, for which H5MD lets
/// `edges` be left out; MDAnalysis then reports no unit cell (`dimensions` is `None`).
fn box_group(group: &str, dimension: usize) -> (String, Vec<(String, Attr)>) {
    (
        format!("{group}/box"),
        vec![
            ("dimension".into(), Attr::I64(dimension as i64)),
            (
                "boundary".into(),
                Attr::Strs(vec!["none".to_string(); dimension]),
            ),
        ],
    )
}

/// Species names and each particle's species in `/particles/all` (bots, then objects): `bot` is
/// 0, object kinds follow in order of first appearance.
pub fn species(scene: &Scene) -> (Vec<String>, Vec<i64>) {
    let mut names = vec![BOT_SPECIES.to_string()];
    let mut of = vec![0; scene.bot_count()];
    for o in &scene.objects {
        let kind = o.kind.as_str();
        let id = match names.iter().position(|n| n == kind) {
            Some(i) => i,
            None => {
                names.push(kind.to_string());
                names.len() - 1
            }
        };
        of.push(id as i64);
    }
    (names, of)
}

/// What [`simulate`] wrote.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Simulated {
    /// Frames in the file.
    pub frames: usize,
    /// Bots of the scene.
    pub bots: usize,
    /// Steps of the run.
    pub steps: u64,
}

/// Runs `scene` (its overrides applied; `shown` names it in messages) with `seed` and
/// `replica`: the plan and the track `linkbots simulate` writes. A run that goes unstable
/// returns its frames up to the failure, with `track.failure` set.
pub fn run_scene(
    scene: &Scene,
    shown: &str,
    seed: u64,
    replica: u64,
) -> Result<(Plan, Track), String> {
    let plan = Plan::compile(scene);
    let every = scene.integrator.record_every;
    let track = run_one(&plan, seed, replica, every).map_err(|e| format!("{shown}: {e}"))?;
    Ok((plan, track))
}

/// `linkbots simulate`: runs scene file `scene` with `seed` and `replica` (after `overrides`)
/// and writes its run file to `out`, atomically. A run that goes unstable still writes the
/// frames before its failure (status "failed") and then returns the error that says where.
pub fn simulate(
    scene: &Path,
    overrides: &Overrides,
    seed: u64,
    replica: u64,
    out: &Path,
) -> Result<Simulated, String> {
    let loaded = load(scene).map_err(|e| e.to_string())?;
    let sc = with_overrides(loaded.scene, overrides).map_err(|e| e.to_string())?;
    let shown = scene.display().to_string();
    let (plan, track) = run_scene(&sc, &shown, seed, replica)?;
    let info = RunInfo {
        scene_file: &shown,
        scene_text: &loaded.text,
        seed,
        replica,
    };
    let written = write_run(&plan, &track, &info, out)?;
    if let Some(f) = track.failure {
        return Err(format!(
            "run went unstable ({}): scene {shown}, seed {seed}, replica {replica}, step {}, first offending bot {} (the {} frames before it were written to {} with status = \"failed\")",
            f.kind.name(),
            f.step,
            f.bot,
            track.frames(),
            out.display()
        ));
    }
    Ok(written)
}

/// Writes the run file of `track` to `out`, atomically (a failed run's with status "failed");
/// the error is the write's.
pub fn write_run(
    plan: &Plan,
    track: &Track,
    info: &RunInfo,
    out: &Path,
) -> Result<Simulated, String> {
    linkbots_h5::write_atomic(out, &run_file(plan, track, info)).map_err(|e| e.to_string())?;
    Ok(Simulated {
        frames: track.frames(),
        bots: plan.topo.bots,
        steps: plan.steps,
    })
}
