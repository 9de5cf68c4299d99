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
fn fake<'a>(
    count: &'a AtomicUsize,
    fail_on: Option<&'a str>,
) -> impl Fn(&Stage, &toml::Table, &[PathBuf], &[PathBuf]) -> Result<(), String> + Sync + 'a {
    recording(count, fail_on, None)
}

/// [`fake`], also recording the input paths each stage was given.
fn recording<'a>(
    count: &'a AtomicUsize,
    fail_on: Option<&'a str>,
    read: Option<&'a Mutex<BTreeMap<String, Vec<PathBuf>>>>,
) -> impl Fn(&Stage, &toml::Table, &[PathBuf], &[PathBuf]) -> Result<(), String> + Sync + 'a {
    move |st, prof, ins, outs| {
        if fail_on == Some(st.name.as_str()) {
            return Err("interrupted".into());
        }
        count.fetch_add(1, Ordering::SeqCst);
        if let Some(r) = read {
            r.lock().unwrap().insert(st.name.clone(), ins.to_vec());
        }
        let mut text = format!("{} {:?}", st.name, prof.get("seeds"));
        for i in ins {
            text.push_str(&hash_path(i).unwrap().unwrap());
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
        workdir: None,
        only: &[],
        code_version: &|k: &str| format!("v1-{k}"),
    }
}

#[test]
fn second_run_does_nothing_and_one_change_reruns_only_its_descendants() {
    let (d, m) = setup("stale");
    let n = AtomicUsize::new(0);
    let r = reproduce(&m, &opts("quick"), &fake(&n, None)).unwrap();
    assert_eq!(ran(&r), vec!["analyze", "ens-a", "ens-b", "fig"]);
    // Topological order: ens-a before analyze before fig.
    let pos = |s: &str| r.iter().position(|x| x.stage == s).unwrap();
    assert!(pos("ens-a") < pos("analyze") && pos("analyze") < pos("fig"));
    let r = reproduce(&m, &opts("quick"), &fake(&n, None)).unwrap();
    assert!(ran(&r).is_empty(), "{r:?}");
    assert_eq!(n.load(Ordering::SeqCst), 4);
    std::fs::write(d.join("sweeps/a.toml"), "x = 3").unwrap();
    let r = reproduce(&m, &opts("quick"), &fake(&n, None)).unwrap();
    assert_eq!(ran(&r), vec!["analyze", "ens-a", "fig"]);
    // A deleted output reruns that stage (and, since its output changed, what reads it).
    std::fs::remove_file(d.join("figures/a.txt")).unwrap();
    let r = reproduce(&m, &opts("quick"), &fake(&n, None)).unwrap();
    assert_eq!(ran(&r), vec!["fig"]);
    // Another profile changes every stage's parameters.
    let r = reproduce(&m, &opts("paper"), &fake(&n, None)).unwrap();
    assert_eq!(ran(&r).len(), 4);
}

#[test]
fn code_version_change_reruns_that_kind_only() {
    let (_d, m) = setup("code");
    let n = AtomicUsize::new(0);
    reproduce(&m, &opts("quick"), &fake(&n, None)).unwrap();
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
    let r = reproduce(&m, &o, &fake(&n, None)).unwrap();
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
        &fake(&n, Some("analyze")),
    )
    .unwrap_err();
    assert!(
        matches!(&e, Error::StageFailed { stage, .. } if stage == "analyze"),
        "{e}"
    );
    assert!(e.to_string().contains("stage \"analyze\" failed"), "{e}");
    let r = reproduce(&m, &opts("quick"), &fake(&n, None)).unwrap();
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
        &fake(&n, None),
    )
    .unwrap();
    assert_eq!(ran(&r).len(), 4);
    assert_eq!(n.load(Ordering::SeqCst), 0);
    assert!(!m.lock_path("quick", None).exists());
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
        &fake(&n, None),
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
    assert!(msg("[").starts_with(&format!("{f}:1: not valid TOML: ")));
    let e = load(Path::new("/nonexistent/m.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("/nonexistent/m.toml: cannot read manifest: "),
        "{e}"
    );
}

/// [`MANIFEST`] with the quick profile writing to `scratch/quick` beside `pipelines/`.
fn with_workdir(d: &Path) -> Manifest {
    let p = d.join("pipelines/paper.toml");
    let text = MANIFEST.replace(
        "[profile.quick]\n",
        "[profile.quick]\nworkdir = \"../scratch/quick\"\n",
    );
    std::fs::write(&p, text).unwrap();
    load(&p).unwrap()
}

#[test]
fn each_profile_keeps_its_own_lock() {
    let (d, _) = setup("locks");
    let m = with_workdir(&d);
    let n = AtomicUsize::new(0);
    assert_eq!(
        ran(&reproduce(&m, &opts("quick"), &fake(&n, None)).unwrap()).len(),
        4
    );
    assert_eq!(
        ran(&reproduce(&m, &opts("paper"), &fake(&n, None)).unwrap()).len(),
        4
    );
    let r = reproduce(&m, &opts("quick"), &fake(&n, None)).unwrap();
    assert!(ran(&r).is_empty(), "quick after paper: {r:?}");
    assert_eq!(
        m.lock_path("quick", m.workdir("quick", None).as_deref()),
        d.join("pipelines/../scratch/quick/paper.quick.lock")
    );
    assert!(d.join("scratch/quick/paper.quick.lock").is_file());
    assert!(d.join("pipelines/paper.paper.lock").is_file());
    assert!(!d.join("pipelines/paper.lock").exists());
    // The workdir is where, not what: it is not one of the profile's values.
    assert!(!m.profiles["quick"].contains_key("workdir"));

    // `lock = "PATH"` names the locks' stem and place.
    let p = d.join("pipelines/paper.toml");
    let m = parse(&format!("lock = \"state/run.lock\"\n{MANIFEST}"), &p).unwrap();
    assert_eq!(
        m.lock_path("quick", None),
        d.join("pipelines/state/run.quick.lock")
    );
    assert_eq!(
        m.lock_path("quick", Some(Path::new("/w"))),
        Path::new("/w/run.quick.lock")
    );
    let e = parse(
        &MANIFEST.replace("[profile.quick]\n", "[profile.quick]\nworkdir = 1\n"),
        &p,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("profile \"quick\": workdir must be a path"),
        "{e}"
    );
}

#[test]
fn a_workdir_takes_the_outputs_and_the_inputs_stages_make() {
    let (d, _) = setup("workdir");
    // A stage reading a file inside another stage's output directory, and a source.
    let p = d.join("pipelines/paper.toml");
    let extra = "\n[[stage]]\nname = \"peek\"\nkind = \"figure\"\n\
                 inputs = [\"runs/a/data\", \"sweeps/b.toml\"]\noutputs = [\"figures/peek.txt\"]\n";
    let text = MANIFEST.replace(
        "[profile.quick]\n",
        "[profile.quick]\nworkdir = \"../scratch/quick\"\n",
    ) + extra;
    std::fs::write(&p, &text).unwrap();
    let m = load(&p).unwrap();
    let n = AtomicUsize::new(0);
    let read = Mutex::new(BTreeMap::new());
    let r = reproduce(&m, &opts("quick"), &recording(&n, None, Some(&read))).unwrap();
    assert_eq!(ran(&r).len(), 5);
    let pos = |s: &str| r.iter().position(|x| x.stage == s).unwrap();
    assert!(pos("ens-a") < pos("peek"), "{r:?}");
    let w = d.join("pipelines/../scratch/quick");
    let root = d.join("pipelines/..");
    let read = read.into_inner().unwrap();
    assert_eq!(read["ens-a"], [root.join("sweeps/a.toml")]);
    assert_eq!(read["analyze"], [w.join("runs/a")]);
    assert_eq!(read["fig"], [w.join("tables/a.csv")]);
    assert_eq!(
        read["peek"],
        [w.join("runs/a/data"), root.join("sweeps/b.toml")]
    );
    for f in [
        "runs/a/data",
        "runs/b/data",
        "tables/a.csv",
        "figures/a.txt",
        "figures/peek.txt",
    ] {
        assert!(
            d.join("scratch/quick").join(f).is_file(),
            "{f} not in workdir"
        );
    }
    for f in ["runs", "tables", "figures"] {
        assert!(!d.join(f).exists(), "{f} written to the root");
    }
    // A changed source reruns its chain in the workdir.
    std::fs::write(d.join("sweeps/b.toml"), "x = 5").unwrap();
    let r = reproduce(&m, &opts("quick"), &fake(&n, None)).unwrap();
    assert_eq!(ran(&r), ["ens-b", "peek"]);

    // `Options::workdir` redirects a profile that writes to the root, with its lock.
    let other = d.join("elsewhere");
    let o = Options {
        workdir: Some(&other),
        ..opts("paper")
    };
    assert_eq!(ran(&reproduce(&m, &o, &fake(&n, None)).unwrap()).len(), 5);
    assert!(other.join("figures/peek.txt").is_file());
    assert!(other.join("paper.paper.lock").is_file());
    assert!(!d.join("pipelines/paper.paper.lock").exists());
    assert!(!d.join("runs").exists());

    // A missing source still names the manifest, the stage and where it was looked for.
    let e = parse(&text.replace("sweeps/b.toml", "sweeps/gone.toml"), &p)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(&p.display().to_string())
            && e.contains("stage \"ens-b\"")
            && e.contains(&root.join("sweeps/gone.toml").display().to_string()),
        "{e}"
    );
}

#[test]
fn only_runs_the_named_stages_and_what_they_need() {
    let (_d, m) = setup("only");
    let n = AtomicUsize::new(0);
    let only = ["analyze".to_string()];
    let r = reproduce(
        &m,
        &Options {
            only: &only,
            ..opts("quick")
        },
        &fake(&n, None),
    )
    .unwrap();
    assert_eq!(ran(&r), ["analyze", "ens-a"]);
    assert_eq!(r.len(), 2, "unselected stages reported: {r:?}");
    // Fresh upstream stages are reported, not rerun.
    let only = ["fig".to_string(), "ens-a".to_string()];
    let r = reproduce(
        &m,
        &Options {
            only: &only,
            ..opts("quick")
        },
        &fake(&n, None),
    )
    .unwrap();
    assert_eq!(ran(&r), ["fig"]);
    assert_eq!(r.len(), 3);
    assert_eq!(n.load(Ordering::SeqCst), 3);

    let unknown = |name: &str| {
        let only = [name.to_string()];
        reproduce(
            &m,
            &Options {
                only: &only,
                ..opts("quick")
            },
            &fake(&n, None),
        )
        .unwrap_err()
    };
    let e = unknown("anlyze");
    assert!(
        matches!(&e, Error::UnknownStage { close, .. } if close == &["analyze"]),
        "{e}"
    );
    assert!(
        e.to_string()
            .ends_with("no stage \"anlyze\"; did you mean: analyze"),
        "{e}"
    );
    let e = unknown("ens").to_string();
    assert!(e.ends_with("did you mean: ens-a, ens-b"), "{e}");
    let e = unknown("plot").to_string();
    assert!(
        e.ends_with("no stage \"plot\"; the manifest defines: fig, analyze, ens-a, ens-b"),
        "{e}"
    );
}

#[test]
fn paper_takes_over_the_old_shared_lock() {
    let (d, _) = setup("adopt");
    let m = with_workdir(&d);
    let n = AtomicUsize::new(0);
    let (new, old) = (
        d.join("pipelines/paper.paper.lock"),
        d.join("pipelines/paper.lock"),
    );
    // What an older version left: the paper run's hashes in the shared lock.
    reproduce(&m, &opts("paper"), &fake(&n, None)).unwrap();
    std::fs::rename(&new, &old).unwrap();
    // Other profiles, and paper writing elsewhere, leave it alone.
    reproduce(&m, &opts("quick"), &fake(&n, None)).unwrap();
    let elsewhere = d.join("elsewhere");
    let o = Options {
        workdir: Some(&elsewhere),
        dry_run: true,
        ..opts("paper")
    };
    assert_eq!(ran(&reproduce(&m, &o, &fake(&n, None)).unwrap()).len(), 4);
    assert!(old.is_file() && !new.exists());
    // A dry run reads it in place.
    let o = Options {
        dry_run: true,
        ..opts("paper")
    };
    let r = reproduce(&m, &o, &fake(&n, None)).unwrap();
    assert!(ran(&r).is_empty(), "{r:?}");
    assert!(old.is_file() && !new.exists());
    // A run takes it over: nothing is recomputed.
    let before = n.load(Ordering::SeqCst);
    let r = reproduce(&m, &opts("paper"), &fake(&n, None)).unwrap();
    assert!(ran(&r).is_empty(), "{r:?}");
    assert_eq!(n.load(Ordering::SeqCst), before);
    assert!(new.is_file() && !old.exists());
}
