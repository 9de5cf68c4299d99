//! The probe version is reproducible, covers every kernel, and moves with a one-ulp change of
//! what any kernel reads.
#![allow(clippy::unwrap_used)]

use super::*;
use linkbots_sim::params::{Section, spec};
use toml::{Table, Value};

fn probe(name: &str) -> Probe {
    probes().into_iter().find(|p| p.name == name).unwrap()
}

#[test]
fn every_kernel_runs_in_some_probe() {
    let got = kernels(&probes()).unwrap();
    for k in Kernel::ALL {
        assert!(got.contains(&k), "no probe runs {}", k.name());
    }
}

#[test]
fn the_version_is_reproducible() {
    let a = code_version().unwrap();
    assert!(
        a.starts_with("engine-") && a.len() == "engine-".len() + 16,
        "{a}"
    );
    assert_eq!(fingerprint(&probes()).unwrap(), a["engine-".len()..]);
    // Recomputed from scratch in this process, not only the cached value.
    assert_eq!(
        fingerprint(&probes()).unwrap(),
        fingerprint(&probes()).unwrap()
    );
}

/// The value at `path` (dotted keys, array indices as numbers) of a scene document.
fn slot<'a>(doc: &'a mut Table, path: &[&str]) -> &'a mut Value {
    let (first, rest) = path.split_first().unwrap();
    let mut v = doc
        .entry(first.to_string())
        .or_insert_with(|| Value::Table(Table::new()));
    for key in rest {
        v = match (v, key.parse::<usize>()) {
            (Value::Array(a), Ok(i)) => &mut a[i],
            (Value::Table(t), _) => t
                .entry(key.to_string())
                .or_insert_with(|| Value::Float(f64::NAN)),
            (other, _) => panic!("{path:?}: cannot index {other:?} with {key}"),
        };
    }
    v
}

/// Probe `name` with the number at `path` moved up by one ulp (a parameter the file leaves out
/// starts from its default).
fn nudged(name: &str, path: &[&str]) -> Probe {
    let mut pr = probe(name);
    let mut doc: Table = pr.scene.parse().unwrap();
    let v = slot(&mut doc, path);
    let old = match v {
        Value::Float(f) if f.is_nan() => {
            let section = match path[0] {
                "physics" => Section::Physics,
                "linkbot" => Section::Linkbot,
                s => panic!("no defaults for {s}"),
            };
            spec(section, path[path.len() - 1]).unwrap().default
        }
        Value::Float(f) => *f,
        Value::Integer(i) => *i as f64,
        other => panic!("{path:?} is {other:?}"),
    };
    *v = Value::Float(old.next_up());
    pr.scene = toml::to_string(&doc).unwrap();
    pr
}

/// One input of each kernel moved by one ulp changes the probe's bytes: a kernel whose result
/// changes by a bit on these runs cannot leave the version (and so the study) as it was.
#[test]
fn one_ulp_in_what_any_kernel_reads_changes_the_version() {
    let cases: &[(&str, &[&str], &str)] = &[
        ("wall", &["physics", "v0"], "propulsion"),
        ("wall", &["physics", "d_t"], "translational noise"),
        ("wall", &["physics", "d_r"], "rotational noise"),
        ("wall", &["physics", "notch_rate"], "notch"),
        ("wall", &["linkbot", "0", "alpha_s"], "crest"),
        ("wall", &["linkbot", "0", "l"], "rigid links"),
        ("springs-two", &["physics", "link_rate"], "spring links"),
        ("springs-two", &["physics", "steric_rate"], "sterics"),
        ("substep-disc", &["wall", "0", "segment", "0", "1"], "walls"),
        ("substep-disc", &["object", "0", "mobility"], "objects"),
        ("arena-shapes", &["wall", "0", "arc", "radius"], "arc walls"),
        (
            "arena-shapes",
            &["object", "0", "size"],
            "bars against objects",
        ),
        (
            "gap-objects",
            &["object", "1", "position", "0"],
            "object-object",
        ),
        (
            "gap-objects",
            &["wall", "0", "gap"],
            "bars against wall ends",
        ),
        (
            "narrow-corner",
            &["wall", "3", "segment", "1", "0"],
            "several walls",
        ),
        (
            "maze",
            &["wall", "1", "segment", "0", "1"],
            "the arena maze",
        ),
        ("paper-wall", &["physics", "v0"], "the paper's map"),
        ("free-bots", &["physics", "d"], "free-bot sterics"),
        (
            "inverted",
            &["linkbot", "0", "theta_c"],
            "inverted end links",
        ),
    ];
    for &(name, path, what) in cases {
        let base = fingerprint(&[probe(name)]).unwrap();
        let moved = fingerprint(&[nudged(name, path)]).unwrap();
        assert_ne!(
            base, moved,
            "{what}: one ulp of {path:?} in probe {name} left its bytes"
        );
    }
}

/// The probe's files record its fixed names, not the scratch directory it writes them in, and
/// no clock: the bytes it hashes are the same wherever and whenever the process runs.
#[test]
fn probe_files_name_fixed_paths_only() {
    let pr = probe("wall");
    let files = point_files(&pr).unwrap();
    assert_eq!(files.len(), 2, "the wall probe's grid has two points");
    let text = String::from_utf8_lossy(&files[0]);
    assert!(text.contains("probe/wall.sweep.toml") && text.contains("probe/wall.toml"));
    assert!(
        !text.contains("linkbots-probe-"),
        "the scratch directory leaked into a file"
    );
    assert_eq!(
        files,
        point_files(&pr).unwrap(),
        "a second run wrote other bytes"
    );
}
