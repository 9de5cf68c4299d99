//! Run files and exports read by the field's own tools, and by ours: a `linkbots simulate` run
//! file reads back into the same `FullRun` as the ensemble run it repeats
//! (`linkbots_formats::replay`).
#![allow(clippy::unwrap_used)]

mod common;

use common::{bin, fails_with, ok, repo};
use linkbots_formats::replay::{Source, load_run, load_run_file};
use std::path::{Path, PathBuf};
use std::process::Command;

fn tmp(name: &str) -> PathBuf {
    common::scratch("interop", name)
}

/// `simulate --seed B --replica K` with the sweep's overrides is run (point, K) of an ensemble
/// with base seed B: read through `load_run_file` and `load_run` (K beyond the point's full
/// tracks, so re-simulated), the two are bit-identical, with the same resolved integrator (the
/// overrides come back from `/parameters`), and `export` writes the same bytes from either in
/// every format. A point file is refused by `load_run_file` with a message naming the file and
/// the missing attribute, and by `export` with the command to type instead.
#[test]
fn run_file_reads_back_as_the_ensemble_run_it_repeats() {
    let scene = repo("pipelines/scenes/mobile-disc.toml");
    let dir = common::fresh_dir("interop", "replay");
    let sweep = dir.join("sweep.toml");
    std::fs::write(
        &sweep,
        format!(
            "scene = {:?}\nseeds = 3\nbase_seed = 5\nduration = 2.0\nrecord_every = 20\nfull_tracks = 2\n[[point]]\n",
            scene.display().to_string()
        ),
    )
    .unwrap();
    let ens = dir.join("ens");
    ok(bin()
        .args(["ensemble", "run"])
        .arg(&sweep)
        .arg("--out")
        .arg(&ens)
        .args(["--threads", "1"]));
    let run = tmp("replica2.h5");
    ok(bin()
        .arg("simulate")
        .arg(&scene)
        .args([
            "--seed",
            "5",
            "--replica",
            "2",
            "--duration",
            "2",
            "--record-every",
            "20",
            "--out",
        ])
        .arg(&run));
    let point = ens.join("point-0000.h5");
    let from_file = load_run_file(&run).unwrap();
    let from_point = load_run(&point, 2, false).unwrap();
    assert_eq!(
        from_file.source,
        Source::RunFile {
            seed: 5,
            replica: 2
        }
    );
    assert_eq!(from_file.seed, 2);
    assert_eq!(from_file.frames(), 101);
    assert_eq!(from_file.objects[0].len(), 1);
    assert_eq!(common::run_bits(&from_file), common::run_bits(&from_point));
    assert_eq!(from_file.scene.integrator, from_point.scene.integrator);
    assert_eq!(from_file.scene.integrator.duration, 2.0);
    assert_eq!(from_point.source, Source::Resimulated);
    for format in ["gsd", "xyz", "csv"] {
        let export = |input: &Path, extra: &[&str], name: &str| {
            let out = tmp(&format!("{name}.{format}"));
            ok(bin()
                .arg("export")
                .arg(input)
                .args(extra)
                .args(["--format", format, "--out"])
                .arg(&out));
            std::fs::read(out).unwrap()
        };
        assert!(
            export(&run, &[], "from-file")
                == export(&ens, &["--point", "0", "--seed", "2"], "from-dir"),
            "{format}: export of the run file differs from export of DIR --point 0 --seed 2"
        );
    }
    let o = bin()
        .arg("export")
        .arg(&point)
        .args(["--format", "csv", "--out"])
        .arg(tmp("x.csv"))
        .output()
        .unwrap();
    fails_with(
        &o,
        &["point-0000.h5", "ensemble point file", "--point P --seed K"],
    );

    let e = load_run_file(&point).unwrap_err().to_string();
    assert!(
        e.contains("point-0000.h5")
            && e.contains("seed")
            && e.contains("not a `linkbots simulate` run file"),
        "{e}"
    );
}

/// The scene every reader test runs: a V of three bots, a free bot at a known start and a disc,
/// no jitter, 0.5 s recorded every 25 steps (21 frames), in a few cm of the origin so float32
/// readers (MDAnalysis, GSD) keep positions to 1e-6 cm.
const SCENE: &str = r#"
description = "interop readers"

[integrator]
dt = 1e-3
duration = 0.5
record_every = 25

[[linkbot]]
n = 3
theta_c = 90
position = [0, -3]
heading = 90

[[bot]]
position = [3.5, 1.25]
heading = 0

[[object]]
shape = "disc"
size = 2.0
position = [-3, 2]
mobility = 0.5
"#;

/// Frames, bots and objects of `SCENE`.
const FRAMES: usize = 21;
const BOTS: usize = 4;
const OBJECTS: usize = 1;

/// Writes `SCENE` and simulates it into `RUN.h5` (seed 11); returns the run file.
fn simulate_test_scene(name: &str) -> PathBuf {
    let scene = tmp(&format!("{name}.toml"));
    std::fs::write(&scene, SCENE).unwrap();
    let run = tmp(&format!("{name}.h5"));
    ok(bin()
        .arg("simulate")
        .arg(&scene)
        .args(["--seed", "11", "--out"])
        .arg(&run));
    run
}

/// Whether `python3` imports every one of `modules`; under CI (env `CI` set) a missing one is a
/// failure, otherwise the test prints SKIP and passes, as the h5py/h5dump checks do.
fn python_has(modules: &[&str]) -> bool {
    let ci = std::env::var_os("CI").is_some();
    for m in modules {
        let found = Command::new("python3")
            .args(["-c", &format!("import {m}")])
            .output()
            .map(|o| o.status.success())
            .unwrap_or(false);
        if !found {
            assert!(
                !ci,
                "python module {m} missing under CI: bash scripts/setup-test-tools.sh"
            );
            eprintln!(
                "SKIP: python module {m} not installed (pip install -r requirements-test.txt)"
            );
            return false;
        }
    }
    true
}

/// Runs a Python script with arguments; asserts it exits 0 and prints `ok`.
fn python(script: &str, args: &[&Path]) {
    let o = Command::new("python3")
        .arg("-c")
        .arg(script)
        .args(args)
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success() && out.contains("ok"),
        "{out}{}",
        common::stderr(&o)
    );
    print!("{out}");
}

/// h5py's view of the run file, the reference every reader is compared with: the cm groups
/// concatenated in scene order, then the objects.
const H5PY_REFERENCE: &str = r#"
import sys, h5py, numpy as np
def reference(path):
    f = h5py.File(path, "r")
    chains = sorted((k for k in f["particles"] if k.startswith("linkbot")), key=lambda k: int(k[7:]))
    xy = np.concatenate([f[f"particles/{k}/position/value"][...] for k in chains]
                        + ([f["particles/objects/position/value"][...]] if "objects" in f["particles"] else []), axis=1)
    ang = np.concatenate([f[f"particles/{k}/heading/value"][...] for k in chains]
                         + ([f["particles/objects/angle/value"][...]] if "objects" in f["particles"] else []), axis=1)
    p = f["particles/linkbot0/position"]
    return f, xy, ang, p["step"][...], p["time"][...]
"#;

/// MDAnalysis's H5MDReader and pyh5md open a run file with the calls `docs/data-format.md`
/// gives; MDAnalysis sees every bot and object (atom count), in the first particles group
/// (`all`), with positions equal to h5py's cm values after its unit conversion (nm in the file,
/// Angstrom in MDAnalysis) to 1e-6 cm, times in ps, no unit cell, no warning; pyh5md reads the
/// H5MD elements (time-dependent position with explicit step and time, fixed species) of `all`
/// and of the per-chain groups. h5py checks the layout itself: boxes, units module, species
/// names, z = 0, nm = cm x 1e7, and the free bot's known start.
#[test]
fn run_file_opens_in_mdanalysis_and_pyh5md() {
    let run = simulate_test_scene("readers");
    if !python_has(&["h5py", "MDAnalysis", "pyh5md"]) {
        return;
    }
    let script = format!(
        "{H5PY_REFERENCE}{}",
        r#"
import warnings
import MDAnalysis as mda, pyh5md
path = sys.argv[1]
f, xy, ang, step, time = reference(path)
T, N = xy.shape[:2]
assert (T, N) == (21, 5), xy.shape
assert list(f["particles"])[0] == "all", list(f["particles"])
assert f.attrs["format_version"] == 2
assert list(f["h5md"].attrs["version"]) == [1, 1]
u_ = f["h5md/modules/units"].attrs
assert list(u_["version"]) == [1, 0] and u_["system"] == "SI"
for g, d in [("all", 3), ("linkbot0", 2), ("linkbot1", 2), ("objects", 2)]:
    b = f[f"particles/{g}/box"].attrs
    assert b["dimension"] == d and list(b["boundary"]) == ["none"] * d, (g, dict(b))
    assert "edges" not in f[f"particles/{g}/box"]
allv = f["particles/all/position/value"]
assert allv.attrs["unit"] == "nm" and allv.shape == (T, N, 3)
a = allv[...]
assert (a[:, :, 2] == 0).all()
assert np.allclose(a[:, :, :2] / 1e7, xy, rtol=1e-15, atol=0)
assert (f["particles/all/position/step"][...] == step).all() and (f["particles/all/position/time"][...] == time).all()
assert list(f["particles/all/species"][...]) == [0, 0, 0, 0, 1]
assert list(f["particles/all/species"].attrs["names"]) == ["bot", "disc"]
assert tuple(xy[0, 3]) == (3.5, 1.25), xy[0, 3]          # the free bot's start, from the scene
assert tuple(xy[0, 4]) == (-3.0, 2.0), xy[0, 4]          # the disc's start

with warnings.catch_warnings():
    warnings.simplefilter("error")
    n = h5py.File(path, "r")["particles/all/position/value"].shape[1]
    u = mda.Universe(path, format="H5MD", topology_format="MINIMAL", n_atoms=n, to_guess=())
assert u.atoms.n_atoms == N and u.trajectory.n_frames == T
assert u.trajectory.units["length"] == "nm" and u.trajectory.units["time"] == "s", u.trajectory.units
worst = 0.0
for k, ts in enumerate(u.trajectory):
    assert ts.dimensions is None
    p = u.atoms.positions.astype(np.float64)           # Angstrom
    worst = max(worst, np.abs(p[:, :2] / 1e8 - xy[k]).max())
    assert (p[:, 2] == 0).all()
    assert np.isclose(ts.time, time[k] * 1e12, rtol=1e-12, atol=0), (ts.time, time[k])
    assert ts.data["step"] == step[k]
assert worst <= 1e-6, worst

with pyh5md.File(path, "r") as g:
    e = pyh5md.element(g.particles_group("all"), "position")
    assert e.element_type == "TimeElement" and e.value.shape == (T, N, 3)
    assert (e.step[...] == step).all() and (e.time[...] == time).all()
    s = pyh5md.element(g.particles_group("all"), "species")
    assert s.element_type == "FixedElement" and list(s.value[...]) == [0, 0, 0, 0, 1]
    c = pyh5md.element(g.particles_group("linkbot0"), "position")
    assert c.element_type == "TimeElement" and c.value.shape == (T, 3, 2)
    assert (c.value[...] == xy[:, :3]).all() and c.value.attrs["unit"] == "cm"
print(f"ok: MDAnalysis {mda.__version__} {N} atoms x {T} frames, worst |dx| {worst:.2e} cm; pyh5md")
"#
    );
    python(&script, &[&run]);
}

/// The three exports of the test run, read by their own tools and compared with h5py's view of
/// the run file: GSD by the `gsd` package (HOOMD schema: N, types, typeid, 2-D box holding every
/// particle, step, positions to 1e-6 cm, orientation quaternions giving back the heading, time in
/// the log) and by MDAnalysis (atoms, types, positions); extended XYZ by ASE (Time, Step, no
/// periodicity, positions, heading, kind) and as text; CSV as text. XYZ and CSV equal the run's
/// f64 values exactly (shortest round-trip form). Exporting twice gives the same bytes.
#[test]
fn exports_are_read_by_gsd_and_equal_the_run_file() {
    let run = simulate_test_scene("exports");
    let out = |ext: &str| tmp(&format!("exports.{ext}"));
    for ext in ["gsd", "xyz", "csv"] {
        let o = ok(bin()
            .arg("export")
            .arg(&run)
            .args(["--format", ext, "--out"])
            .arg(out(ext)));
        let said = String::from_utf8_lossy(&o.stdout);
        assert!(
            said.contains(&format!("{FRAMES} frames, {BOTS} bots, {OBJECTS} objects")),
            "{said}"
        );
    }
    let again = tmp("exports-again.gsd");
    ok(bin()
        .arg("export")
        .arg(&run)
        .args(["--format", "gsd", "--out"])
        .arg(&again));
    assert_eq!(
        std::fs::read(out("gsd")).unwrap(),
        std::fs::read(&again).unwrap()
    );
    if !python_has(&["h5py", "gsd.hoomd", "ase.io", "MDAnalysis"]) {
        return;
    }
    let script = format!(
        "{H5PY_REFERENCE}{}",
        r#"
import gsd.hoomd, csv, warnings
import ase.io, MDAnalysis as mda
run, gsd_path, xyz_path, csv_path = sys.argv[1:5]
f, xy, ang, step, time = reference(run)
T, N = xy.shape[:2]
with gsd.hoomd.open(gsd_path, "r") as t:
    assert len(t) == T, len(t)
    worst = 0.0
    for k, fr in enumerate(t):
        assert fr.configuration.step == step[k]
        assert fr.configuration.dimensions == 2
        assert fr.particles.N == N and fr.particles.types == ["bot", "disc"]
        assert list(fr.particles.typeid) == [0, 0, 0, 0, 1]
        p = fr.particles.position.astype(np.float64)
        assert (p[:, 2] == 0).all()
        worst = max(worst, np.abs(p[:, :2] - xy[k]).max())
        L = fr.configuration.box
        assert L[2] == 0 and (np.abs(xy[k]) <= L[:2] / 2).all(), L
        q = fr.particles.orientation.astype(np.float64)
        assert np.allclose(np.linalg.norm(q, axis=1), 1, atol=1e-6) and (q[:, 1:3] == 0).all()
        back = 2 * np.arctan2(q[:, 3], q[:, 0])
        assert np.allclose(np.angle(np.exp(1j * (back - ang[k]))), 0, atol=1e-6)
        assert fr.log["linkbots/time_s"][0] == time[k]
    assert worst <= 1e-6, worst
    d = t[0].particles.diameter
    assert np.allclose(d, [1.5, 1.5, 1.5, 1.5, 2.0]), d
with warnings.catch_warnings():
    warnings.simplefilter("ignore")                    # MDAnalysis guesses masses from types
    u = mda.Universe(gsd_path)
assert u.atoms.n_atoms == N and u.trajectory.n_frames == T
assert list(u.atoms.types) == ["bot"] * 4 + ["disc"]
assert np.abs(u.trajectory[T - 1].positions[:, :2] - xy[T - 1]).max() <= 1e-6

frames = ase.io.read(xyz_path, index=":")
assert len(frames) == T
for k, a in enumerate(frames):
    assert a.info["Time"] == time[k] and a.info["Step"] == step[k] and not a.pbc.any()
    assert (a.positions[:, :2] == xy[k]).all() and (a.positions[:, 2] == 0).all()
    assert (a.arrays["heading"] == ang[k]).all()
    assert list(a.arrays["kind"]) == ["bot"] * 4 + ["disc"]

lines = open(xyz_path).read().splitlines()
assert len(lines) == T * (N + 2), len(lines)
for k in range(T):
    head = lines[k * (N + 2)]
    comment = lines[k * (N + 2) + 1]
    assert int(head) == N
    assert 'Properties=species:S:1:pos:R:3:heading:R:1:kind:S:1' in comment and 'pbc="F F F"' in comment, comment
    kv = dict(w.split("=", 1) for w in comment.replace('"', '').split() if "=" in w)
    assert float(kv["Time"]) == time[k] and int(kv["Step"]) == step[k]
    for i in range(N):
        species, x, y, z, h, kind = lines[k * (N + 2) + 2 + i].split()
        assert species == "X" and kind == ("bot" if i < 4 else "disc")
        assert (float(x), float(y), float(z), float(h)) == (xy[k, i, 0], xy[k, i, 1], 0.0, ang[k, i])

rows = list(csv.reader(open(csv_path)))
assert rows[0] == ["frame", "time_s", "bot", "chain", "x_cm", "y_cm", "heading_rad"], rows[0]
assert len(rows) == 1 + T * N
chain = [0, 0, 0, 1, -1]
for r in rows[1:]:
    k, t_, i, c, x, y, h = r
    k, i = int(k), int(i)
    assert float(t_) == time[k] and int(c) == chain[i]
    assert (float(x), float(y), float(h)) == (xy[k, i, 0], xy[k, i, 1], ang[k, i])
print(f"ok: gsd (gsd, MDAnalysis) {T} frames worst |dx| {worst:.2e} cm; xyz (ASE, text) and csv exact")
"#
    );
    python(&script, &[&run, &out("gsd"), &out("xyz"), &out("csv")]);
}

/// Bad input to `export` fails with one line naming the path and what is allowed, never a panic.
#[test]
fn export_bad_input_fails_clearly() {
    let run = simulate_test_scene("bad");
    let x = tmp("bad.gsd");
    let export = |args: &[&std::ffi::OsStr]| {
        let mut c = bin();
        c.arg("export").args(args);
        c.output().unwrap()
    };
    let os = |s: &str| std::ffi::OsString::from(s);
    let (run_s, x_s) = (run.clone().into_os_string(), x.clone().into_os_string());
    let o = export(&[&run_s, &os("--format"), &os("pdb"), &os("--out"), &x_s]);
    fails_with(&o, &["pdb", "gsd", "xyz", "csv"]);
    let o = export(&[
        &os("/no/such/run.h5"),
        &os("--format"),
        &os("gsd"),
        &os("--out"),
        &x_s,
    ]);
    fails_with(&o, &["/no/such/run.h5", "no such file"]);
    let o = export(&[
        &run_s,
        &os("--seed"),
        &os("1"),
        &os("--format"),
        &os("gsd"),
        &os("--out"),
        &x_s,
    ]);
    fails_with(&o, &["bad.h5", "--seed", "ensemble directory"]);
    let dir = run.parent().unwrap().as_os_str().to_owned();
    let o = export(&[&dir, &os("--format"), &os("gsd"), &os("--out"), &x_s]);
    fails_with(&o, &["--point P --seed K"]);
    let o = export(&[
        &dir,
        &os("--point"),
        &os("3"),
        &os("--seed"),
        &os("0"),
        &os("--format"),
        &os("gsd"),
        &os("--out"),
        &x_s,
    ]);
    fails_with(&o, &["point-0003.h5", "no such point file"]);
    let scene = tmp("bad.toml").into_os_string();
    let o = export(&[&scene, &os("--format"), &os("gsd"), &os("--out"), &x_s]);
    fails_with(&o, &["bad.toml", "HDF5"]);
    let o = export(&[
        &run_s,
        &os("--format"),
        &os("gsd"),
        &os("--out"),
        &os("/proc/forbidden/x.gsd"),
    ]);
    fails_with(&o, &["/proc/forbidden/x.gsd", "cannot write"]);
    assert!(!x.exists());
}
