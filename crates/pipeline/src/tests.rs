//! Staleness, resumption and bad manifests, with a fake executor that writes files.
#![allow(clippy::unwrap_used)]

use super::*;
use std::sync::atomic::{AtomicUsize, Ordering};

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("linkbots-pipe-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("pipelines")).unwrap();
    d
}

const MANIFEST: &str = r#"
root = ".."
[profile.quick]
seeds = 4
[profile.paper]
seeds = 1000

[[stage]]
name = "fig"
kind = "figure"
inputs = ["tables/a.csv"]
outputs = ["figures/a.txt"]

[[stage]]
name = "analyze"
kind = "analyze"
inputs = ["runs/a"]
outputs = ["tables/a.csv"]

[[stage]]
name = "ens-a"
kind = "ensemble"
inputs = ["sweeps/a.toml"]
outputs = ["runs/a"]

[[stage]]
name = "ens-b"
kind = "ensemble"
inputs = ["sweeps/b.toml"]
outputs = ["runs/b"]
"#;

fn setup(tag: &str) -> (PathBuf, Manifest) {
    let d = dir(tag);
    std::fs::create_dir_all(d.join("sweeps")).unwrap();
    std::fs::write(d.join("sweeps/a.toml"), "x = 1").unwrap();
    std::fs::write(d.join("sweeps/b.toml"), "x = 2").unwrap();
    let p = d.join("pipelines/paper.toml");
    std::fs::write(&p, MANIFEST).unwrap();
    (d, load(&p).unwrap())
}

/// Concatenates the inputs into each output (directories get one file).
fn fake(
    m: &Manifest,
    count: &AtomicUsize,
    fail_on: Option<&str>,
) -> impl Fn(&Stage, &toml::Table, &[PathBuf]) -> Result<(), String> + Sync {
    let root = m.root.clone();
    move |st, prof, outs| {
        if fail_on == Some(st.name.as_str()) {
            return Err("interrupted".into());
        }
        count.fetch_add(1, Ordering::SeqCst);
        let mut text = format!("{} {:?}", st.name, prof.get("seeds"));
        for i in &st.inputs {
            text.push_str(&hash_path(&root.join(i)).unwrap().unwrap());
        }
        for o in outs {
            if o.extension().is_none() {
                std::fs::create_dir_all(o).unwrap();
                std::fs::write(o.join("data"), &text).unwrap();
            } else {
                std::fs::write(o, &text).unwrap();
            }
        }
        Ok(())
    }
}

fn ran(r: &[Report]) -> Vec<String> {
    let mut v: Vec<String> = r
        .iter()
        .filter(|x| matches!(x.action, Action::Run(_)))
        .map(|x| x.stage.clone())
        .collect();
    v.sort();
    v
}

fn opts(profile: &str) -> Options<'static> {
    Options {
        profile: if profile == "quick" { "quick" } else { "paper" },
        jobs: 2,
        dry_run: false,
        code_version: &|k: &str| format!("v1-{k}"),
    }
}

#[test]
fn second_run_does_nothing_and_one_change_reruns_only_its_descendants() {
    let (d, m) = setup("stale");
    let n = AtomicUsize::new(0);
    let r = reproduce(&m, &opts("quick"), &fake(&m, &n, None)).unwrap();
    assert_eq!(ran(&r), vec!["analyze", "ens-a", "ens-b", "fig"]);
    // Topological order: ens-a before analyze before fig.
    let pos = |s: &str| r.iter().position(|x| x.stage == s).unwrap();
    assert!(pos("ens-a") < pos("analyze") && pos("analyze") < pos("fig"));
    let r = reproduce(&m, &opts("quick"), &fake(&m, &n, None)).unwrap();
    assert!(ran(&r).is_empty(), "{r:?}");
    assert_eq!(n.load(Ordering::SeqCst), 4);
    std::fs::write(d.join("sweeps/a.toml"), "x = 3").unwrap();
    let r = reproduce(&m, &opts("quick"), &fake(&m, &n, None)).unwrap();
    assert_eq!(ran(&r), vec!["analyze", "ens-a", "fig"]);
    // A deleted output reruns that stage (and, since its output changed, what reads it).
    std::fs::remove_file(d.join("figures/a.txt")).unwrap();
    let r = reproduce(&m, &opts("quick"), &fake(&m, &n, None)).unwrap();
    assert_eq!(ran(&r), vec!["fig"]);
    // Another profile changes every stage's parameters.
    let r = reproduce(&m, &opts("paper"), &fake(&m, &n, None)).unwrap();
    assert_eq!(ran(&r).len(), 4);
}

#[test]
fn code_version_change_reruns_that_kind_only() {
    let (_d, m) = setup("code");
    let n = AtomicUsize::new(0);
    reproduce(&m, &opts("quick"), &fake(&m, &n, None)).unwrap();
    let o = Options {
        code_version: &|k: &str| {
            if k == "figure" {
                "v2".into()
            } else {
                format!("v1-{k}")
            }
        },
        ..opts("quick")
    };
    let r = reproduce(&m, &o, &fake(&m, &n, None)).unwrap();
    assert_eq!(ran(&r), vec!["fig"]);
}

#[test]
fn interrupted_run_resumes_where_it_stopped() {
    let (_d, m) = setup("resume");
    let n = AtomicUsize::new(0);
    let e = reproduce(
        &m,
        &Options {
            jobs: 1,
            ..opts("quick")
        },
        &fake(&m, &n, Some("analyze")),
    )
    .unwrap_err();
    assert!(
        matches!(&e, Error::StageFailed { stage, .. } if stage == "analyze"),
        "{e}"
    );
    assert!(e.to_string().contains("stage \"analyze\" failed"), "{e}");
    let r = reproduce(&m, &opts("quick"), &fake(&m, &n, None)).unwrap();
    let again = ran(&r);
    assert!(again.contains(&"analyze".to_string()) && again.contains(&"fig".to_string()));
    assert!(
        !again.contains(&"ens-a".to_string()),
        "finished stage rerun: {again:?}"
    );
}

#[test]
fn dry_run_reports_without_running() {
    let (_d, m) = setup("dry");
    let n = AtomicUsize::new(0);
    let r = reproduce(
        &m,
        &Options {
            dry_run: true,
            ..opts("quick")
        },
        &fake(&m, &n, None),
    )
    .unwrap();
    assert_eq!(ran(&r).len(), 4);
    assert_eq!(n.load(Ordering::SeqCst), 0);
    assert!(!m.lock_path().exists());
}

#[test]
fn bad_manifests_name_the_stage() {
    let d = dir("bad");
    let p = d.join("pipelines/paper.toml");
    std::fs::create_dir_all(d.join("sweeps")).unwrap();
    std::fs::write(d.join("sweeps/a.toml"), "").unwrap();
    std::fs::write(d.join("sweeps/b.toml"), "").unwrap();
    let cycle = MANIFEST.replace(
        "inputs = [\"sweeps/a.toml\"]",
        "inputs = [\"figures/a.txt\"]",
    );
    let e = parse(&cycle, &p).unwrap_err();
    assert!(matches!(e, Error::Cycle { .. }), "{e}");
    let e = e.to_string();
    assert!(e.contains("cycle") && e.contains("stage \""), "{e}");
    let e = parse(
        &MANIFEST.replace("sweeps/b.toml", "sweeps/missing.toml"),
        &p,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("stage \"ens-b\"") && e.contains("produced by no stage"),
        "{e}"
    );
    let e = parse(
        &MANIFEST.replace("outputs = [\"runs/b\"]", "outputs = [\"runs/a\"]"),
        &p,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("both write runs/a"), "{e}");
    let m = parse(MANIFEST, &p).unwrap();
    let n = AtomicUsize::new(0);
    let e = reproduce(
        &m,
        &Options {
            profile: "huge",
            ..opts("quick")
        },
        &fake(&m, &n, None),
    )
    .unwrap_err();
    assert!(
        matches!(&e, Error::UnknownProfile { defined, .. } if !defined.is_empty()),
        "{e}"
    );
    let e = e.to_string();
    assert!(e.contains("unknown profile \"huge\""), "{e}");
}

/// The messages are the same text the crate gave before its errors were typed (the expected
/// strings were checked against the earlier String errors).
#[test]
fn manifest_messages_keep_their_text() {
    let p = Path::new("/x/pipelines/m.toml");
    let msg = |text: &str| parse(text, p).unwrap_err().to_string();
    let f = "/x/pipelines/m.toml";
    let stage = "[profile.q]\n[[stage]]\n";
    let cases = [
        (
            "foo = 1".to_string(),
            format!(
                "{f}: unknown top-level key `foo`; allowed: root, lock, description, [profile.NAME], [[stage]]"
            ),
        ),
        (
            String::new(),
            format!("{f}: no [profile.NAME] table: define at least one profile"),
        ),
        (
            "profile = 1".into(),
            format!("{f}: [profile.NAME] must be tables"),
        ),
        (
            "[profile]\nq = 1".into(),
            format!("{f}: profile \"q\" must be a table"),
        ),
        ("[profile.q]\n".into(), format!("{f}: no [[stage]] tables")),
        (
            "stage = [1]\n[profile.q]\n".into(),
            format!("{f}: stage 0 is not a table"),
        ),
        (
            format!("{stage}kind = \"k\""),
            format!("{f}: stage 0 has no name"),
        ),
        (
            format!("{stage}name = \"a\""),
            format!("{f}: stage \"a\" has no kind"),
        ),
        (
            format!("{stage}name = \"a\"\nkind = \"k\"\noutputs = \"o\""),
            format!("{f}: stage \"a\": outputs must be a list of paths"),
        ),
        (
            format!("{stage}name = \"a\"\nkind = \"k\"\noutputs = [1]"),
            format!("{f}: stage \"a\": outputs must be a list of paths (strings)"),
        ),
        (
            format!("{stage}name = \"a\"\nkind = \"k\""),
            format!("{f}: stage \"a\" declares no outputs"),
        ),
        (
            format!(
                "{stage}name = \"a\"\nkind = \"k\"\noutputs = [\"o\"]\n[[stage]]\nname = \"a\"\nkind = \"k\"\noutputs = [\"p\"]"
            ),
            format!("{f}: two stages are named \"a\""),
        ),
        (
            format!("{stage}name = \"a\"\nkind = \"k\"\ninputs = [\"o\"]\noutputs = [\"o\"]"),
            format!("{f}: stage \"a\" is on a cycle (it depends on its own outputs)"),
        ),
    ];
    for (text, want) in cases {
        assert_eq!(msg(&text), want, "for:\n{text}");
    }
    assert!(msg("[").starts_with(&format!("{f}: not valid TOML: ")));
    let e = load(Path::new("/nonexistent/m.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("/nonexistent/m.toml: cannot read manifest: "),
        "{e}"
    );
}
