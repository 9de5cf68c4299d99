//! Synthetic tables built to give each verdict of each kind of claim, the error rate of the
//! tests under their null hypotheses, and the errors a bad claims file gets.

use crate::{Verdict, evaluate, parse};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A scratch tables root, removed on drop.
struct Root(PathBuf);

impl Root {
    fn new(tag: &str) -> Root {
        let p = std::env::temp_dir().join(format!("linkbots-claims-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).expect("scratch dir");
        Root(p)
    }

    fn path(&self) -> &Path {
        &self.0
    }

    /// A table whose points have one swept column (`duration_s`, standing for any parameter)
    /// and whose runs have a `gap_outcome` (yes/no from counts) and a `mean_speed` (given
    /// values): `points` = (value, yes, no, speeds). Real column names: claims are checked
    /// against the tables' schema when parsed.
    fn table(&self, name: &str, points: &[(f64, usize, usize, Vec<f64>)]) {
        let dir = self.0.join(name);
        std::fs::create_dir_all(&dir).expect("table dir");
        let mut p = String::from("point,point_name,duration_s,runs\n");
        let mut r = String::from("point,seed_index,status,gap_outcome,mean_speed,gait\n");
        for (i, (x, yes, no, speeds)) in points.iter().enumerate() {
            let n = (yes + no).max(speeds.len());
            let _ = writeln!(p, "{i},p{i},{x},{n}");
            for s in 0..n {
                let outcome = if s < *yes {
                    "yes"
                } else if s < yes + no {
                    "no"
                } else {
                    ""
                };
                let speed = speeds.get(s).map_or(String::new(), |v| v.to_string());
                let gait = if s % 3 == 0 {
                    "translation"
                } else {
                    "stationary"
                };
                let _ = writeln!(r, "{i},{s},0,{outcome},{speed},{gait}");
            }
        }
        std::fs::write(dir.join("points.csv"), p).expect("points");
        std::fs::write(dir.join("runs.csv"), r).expect("runs");
    }

    fn file(&self, table: &str, name: &str, text: &str) {
        let dir = self.0.join(table);
        std::fs::create_dir_all(&dir).expect("table dir");
        std::fs::write(dir.join(name), text).expect("file");
    }
}

impl Drop for Root {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

const HEAD: &str = "quote = \"q\"\npanel = \"Fig 0\"\nfigure = \"f\"\nwhy = \"w\"\n";

fn verdicts(root: &Root, claims: &str) -> Vec<(String, Verdict)> {
    let text = format!("alpha = 0.05\n{claims}");
    let spec = parse(&text, Path::new("claims.toml")).expect("spec parses");
    let e = evaluate(&spec, root.path(), &[], None).expect("evaluates");
    e.claims
        .into_iter()
        .map(|c| (c.claim.id, c.verdict))
        .collect()
}

fn want(got: &[(String, Verdict)], expected: &[(&str, Verdict)]) {
    for (id, v) in expected {
        let g = got.iter().find(|(i, _)| i == id).map(|x| x.1);
        assert_eq!(g, Some(*v), "claim {id}: {got:?}");
    }
}

fn noisy(n: usize, mean: f64, spread: f64, seed: u64) -> Vec<f64> {
    // A deterministic, roughly uniform spread around `mean` (xorshift64).
    let mut s = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    (0..n)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            mean + spread * ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
        })
        .collect()
}

#[test]
fn probability_gives_each_verdict() {
    let root = Root::new("prob");
    root.table("high", &[(1.0, 900, 100, vec![])]);
    root.table("low", &[(1.0, 100, 900, vec![])]);
    root.table("near", &[(1.0, 27, 23, vec![])]);
    let c = |id: &str, t: &str| {
        format!(
            "[[claim]]\nid = \"{id}\"\n{HEAD}kind = \"probability\"\ntable = \"{t}\"\nselect = {{}}\nevent = [\"gap_outcome == yes\"]\nabove = 0.5\n"
        )
    };
    let got = verdicts(&root, &(c("r", "high") + &c("x", "low") + &c("u", "near")));
    want(
        &got,
        &[
            ("r", Verdict::Reproduced),
            ("x", Verdict::Contradicted),
            ("u", Verdict::NotResolved),
        ],
    );
}

#[test]
fn probability_combines_points_each_and_any() {
    let root = Root::new("combine");
    // One point far above 0.5, one far below.
    root.table("mixed", &[(1.0, 950, 50, vec![]), (2.0, 50, 950, vec![])]);
    let c = |id: &str, combine: &str| {
        format!(
            "[[claim]]\nid = \"{id}\"\n{HEAD}kind = \"probability\"\ntable = \"mixed\"\nselect = {{ duration_s = [1, 2] }}\nevent = [\"gap_outcome == yes\"]\nabove = 0.5\ncombine = \"{combine}\"\n"
        )
    };
    let got = verdicts(
        &root,
        &(c("each", "each") + &c("any", "any") + &c("pooled", "pooled")),
    );
    want(
        &got,
        &[
            ("each", Verdict::Contradicted),
            ("any", Verdict::Reproduced),
            ("pooled", Verdict::NotResolved),
        ],
    );
}

#[test]
fn ordering_gives_each_verdict() {
    let root = Root::new("order");
    root.table(
        "t",
        &[
            (1.0, 300, 200, noisy(500, 5.0, 1.0, 1)),
            (2.0, 150, 350, noisy(500, 4.0, 1.0, 2)),
            (3.0, 300, 200, noisy(500, 5.0, 1.0, 3)),
        ],
    );
    let c = |id: &str, a: f64, b: f64, what: &str| {
        format!(
            "[[claim]]\nid = \"{id}\"\n{HEAD}kind = \"ordering\"\na = {{ table = \"t\", select = {{ duration_s = {a} }} }}\nb = {{ table = \"t\", select = {{ duration_s = {b} }} }}\n{what}\n"
        )
    };
    let ev = "event = [\"gap_outcome == yes\"]";
    let val = "value = \"mean_speed\"";
    let claims = c("r", 1.0, 2.0, ev)
        + &c("x", 2.0, 1.0, ev)
        + &c("u", 1.0, 3.0, ev)
        + &c("rv", 1.0, 2.0, val)
        + &c("xv", 2.0, 3.0, val)
        + &c("uv", 1.0, 3.0, val);
    let got = verdicts(&root, &claims);
    want(
        &got,
        &[
            ("r", Verdict::Reproduced),
            ("x", Verdict::Contradicted),
            ("u", Verdict::NotResolved),
            ("rv", Verdict::Reproduced),
            ("xv", Verdict::Contradicted),
            ("uv", Verdict::NotResolved),
        ],
    );
}

#[test]
fn trend_gives_each_verdict() {
    let root = Root::new("trend");
    root.table(
        "rising",
        &[
            (1.0, 20, 80, vec![]),
            (2.0, 50, 50, vec![]),
            (3.0, 80, 20, vec![]),
        ],
    );
    root.table(
        "flat",
        &[
            (1.0, 50, 50, vec![]),
            (2.0, 50, 50, vec![]),
            (3.0, 50, 50, vec![]),
        ],
    );
    root.table(
        "speeds",
        &[
            (15.0, 0, 0, noisy(200, 7.0, 1.0, 4)),
            (45.0, 0, 0, noisy(200, 5.0, 1.0, 5)),
            (75.0, 0, 0, noisy(200, 3.0, 1.0, 6)),
        ],
    );
    let c = |id: &str, t: &str, dir: &str, what: &str| {
        format!(
            "[[claim]]\nid = \"{id}\"\n{HEAD}kind = \"trend\"\ntable = \"{t}\"\nselect = {{}}\nalong = \"duration_s\"\n{what}\ndirection = \"{dir}\"\n"
        )
    };
    let ev = "event = [\"gap_outcome == yes\"]";
    let claims = c("r", "rising", "increasing", ev)
        + &c("x", "rising", "decreasing", ev)
        + &c("u", "flat", "increasing", ev)
        + &c("rv", "speeds", "decreasing", "value = \"mean_speed\"");
    let got = verdicts(&root, &claims);
    want(
        &got,
        &[
            ("r", Verdict::Reproduced),
            ("x", Verdict::Contradicted),
            ("u", Verdict::NotResolved),
            ("rv", Verdict::Reproduced),
        ],
    );
}

/// Only each point's first mode of a kind counts (the later, smaller flapping modes here fall).
#[test]
fn trend_of_a_shape_mode_uses_the_weighted_slope() {
    let root = Root::new("mode");
    root.table(
        "m",
        &[
            (15.0, 1, 0, vec![]),
            (45.0, 1, 0, vec![]),
            (75.0, 1, 0, vec![]),
        ],
    );
    root.file(
        "m",
        "shape_modes.csv",
        "point,mode,kind,per_run_amplitude_cm,per_run_amplitude_se\n0,0,flapping,1.0,0.05\n0,1,breathing,9.0,0.05\n1,0,flapping,1.5,0.05\n1,1,breathing,5.0,0.05\n2,0,flapping,2.0,0.05\n2,1,breathing,1.0,0.05\n0,2,flapping,0.9,0.001\n1,2,flapping,0.5,0.001\n2,2,flapping,0.1,0.001\n",
    );
    let c = |id: &str, kind: &str| {
        format!(
            "[[claim]]\nid = \"{id}\"\n{HEAD}kind = \"trend\"\ntable = \"m\"\nselect = {{}}\nalong = \"duration_s\"\nmode = \"{kind}\"\ndirection = \"increasing\"\n"
        )
    };
    let got = verdicts(&root, &(c("flap", "flapping") + &c("breath", "breathing")));
    want(
        &got,
        &[
            ("flap", Verdict::Reproduced),
            ("breath", Verdict::Contradicted),
        ],
    );
}

#[test]
fn equivalence_gives_each_verdict() {
    let root = Root::new("equiv");
    root.table(
        "e",
        &[
            (7.0, 1000, 1000, vec![]),
            (9.0, 1020, 980, vec![]),
            (11.0, 1800, 200, vec![]),
            (13.0, 30, 20, vec![]),
        ],
    );
    let c = |id: &str, levels: &str| {
        format!(
            "[[claim]]\nid = \"{id}\"\n{HEAD}kind = \"equivalence\"\ntables = [\"e\"]\nselect = {{ duration_s = {levels} }}\nacross = \"duration_s\"\nreference = 7\nevent = [\"gap_outcome == yes\"]\nmargin = 0.1\n"
        )
    };
    let got = verdicts(
        &root,
        &(c("r", "[7, 9]") + &c("x", "[7, 11]") + &c("u", "[7, 13]")),
    );
    want(
        &got,
        &[
            ("r", Verdict::Reproduced),
            ("x", Verdict::Contradicted),
            ("u", Verdict::NotResolved),
        ],
    );
}

#[test]
fn range_of_the_msd_exponent_gives_each_verdict() {
    let root = Root::new("range");
    for (t, slope, rel) in [
        ("ballistic", 2.0, 0.01),
        ("diffusive", 1.0, 0.01),
        ("noisy", 1.9, 0.5),
    ] {
        root.table(t, &[(1.0, 1, 0, vec![])]);
        let mut msd = String::from("point,lag_frames,lag_s,msd,msd_se,runs\n");
        for (k, lag) in [0.01f64, 0.05].iter().enumerate() {
            let m = 64.0 * lag.powf(slope);
            let _ = writeln!(msd, "0,{},{lag},{m},{},1000", k + 1, rel * m);
        }
        root.file(t, "msd.csv", &msd);
    }
    let c = |id: &str, t: &str| {
        format!(
            "[[claim]]\nid = \"{id}\"\n{HEAD}kind = \"range\"\ntable = \"{t}\"\nselect = {{}}\nstatistic = {{ msd_exponent = [0.01, 0.05] }}\nrange = [1.75, 2.25]\n"
        )
    };
    let got = verdicts(
        &root,
        &(c("r", "ballistic") + &c("x", "diffusive") + &c("u", "noisy")),
    );
    want(
        &got,
        &[
            ("r", Verdict::Reproduced),
            ("x", Verdict::Contradicted),
            ("u", Verdict::NotResolved),
        ],
    );
}

/// Under each test's null hypothesis at its boundary, "reproduced" comes at most alpha of the
/// time: 400 replicate tables of a probability exactly at the threshold and of no trend.
#[test]
fn false_reproduction_rate_is_at_most_alpha() {
    let (reps, n) = (400, 200usize);
    let mut s = 0x1234_5678_9abc_def1u64;
    let mut uniform = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut prob_hits, mut trend_hits) = (0, 0);
    for _ in 0..reps {
        let k = (0..n).filter(|_| uniform() < 0.3).count() as u64;
        if linkbots_stats::binomial_at_least(k, n as u64, 0.3) <= 0.05 {
            prob_hits += 1;
        }
        let groups: Vec<Vec<f64>> = (0..3)
            .map(|_| {
                (0..n)
                    .map(|_| if uniform() < 0.4 { 1.0 } else { 0.0 })
                    .collect()
            })
            .collect();
        if linkbots_stats::jonckheere(&groups).p(true) <= 0.05 {
            trend_hits += 1;
        }
    }
    // alpha = 0.05 of 400 is 20; 3 binomial SEs above it is 33.
    assert!(prob_hits <= 33, "{prob_hits}");
    assert!(trend_hits <= 33, "{trend_hits}");
    // ... and the trend test is not dead: it rejects at a nominal rate, not never.
    assert!(trend_hits >= 8, "{trend_hits}");
}

#[test]
fn bad_claims_get_errors_that_name_the_claim_and_field() {
    let root = Root::new("errors");
    root.table("t", &[(1.0, 10, 10, vec![])]);
    let run = |claim: &str| -> String {
        let text = format!("alpha = 0.05\n[[claim]]\nid = \"c1\"\n{HEAD}{claim}");
        match parse(&text, Path::new("claims.toml")) {
            Err(e) => e.to_string(),
            Ok(spec) => match evaluate(&spec, root.path(), &[], None) {
                Err(e) => e.to_string(),
                Ok(_) => "ok".into(),
            },
        }
    };
    let e = run("kind = \"probability\"\ntable = \"t\"\nevent = [\"nope == 1\"]\nabove = 0.5\n");
    // A column no table has fails when the file is loaded, with the line of the claim and the
    // known columns.
    assert!(
        e.starts_with("claims.toml:3: claim \"c1\": event: no column \"nope\" in runs.csv (known: point, seed_index,"),
        "{e}"
    );
    let e = run(
        "kind = \"probability\"\ntable = \"t\"\nselect = { duration_s = 5 }\nevent = [\"gap_outcome == yes\"]\nabove = 0.5\n",
    );
    assert!(e.contains("no point matches"), "{e}");
    let e = run("kind = \"guess\"\ntable = \"t\"\n");
    assert!(
        e.contains("kind") && e.contains("probability, ordering"),
        "{e}"
    );
    let e = run(
        "kind = \"probability\"\ntable = \"t\"\nevent = [\"gap_outcome == yes\"]\nabove = 1.5\n",
    );
    assert!(e.contains("(0, 1)"), "{e}");
    let e =
        run("kind = \"probability\"\ntable = \"t\"\nevent = [\"gap_outcome yes\"]\nabove = 0.5\n");
    assert!(e.contains("event") && e.contains("not a condition"), "{e}");
    let e = run(
        "kind = \"probability\"\ntable = \"missing\"\nevent = [\"gap_outcome == yes\"]\nabove = 0.5\n",
    );
    assert!(e.contains("missing") && e.contains("points.csv"), "{e}");
    let e = run(
        "kind = \"probability\"\ntable = \"t\"\nevent = [\"gap_outcome == yes\"]\nabove = 0.5\ntypo = 1\n",
    );
    assert!(e.contains("typo"), "{e}");
    let spec = parse(
        &format!("alpha = 0.05\n[[claim]]\nid = \"c1\"\n{HEAD}kind = \"probability\"\ntable = \"t\"\nevent = [\"gap_outcome == yes\"]\nabove = 0.5\n"),
        Path::new("claims.toml"),
    )
    .expect("parses");
    let e = evaluate(&spec, root.path(), &["c2".into()], None).expect_err("unknown id");
    assert!(e.to_string().contains("c2") && e.to_string().contains("c1"));
}

#[test]
fn the_report_has_a_row_per_claim_and_the_counts() {
    let root = Root::new("report");
    root.table("t", &[(1.0, 900, 100, vec![])]);
    let text = format!(
        "alpha = 0.05\n[[claim]]\nid = \"c1\"\n{HEAD}kind = \"probability\"\ntable = \"t\"\nevent = [\"gap_outcome == yes\"]\nabove = 0.5\n"
    );
    let spec = parse(&text, Path::new("claims.toml")).expect("parses");
    let e = evaluate(&spec, root.path(), &[], None).expect("evaluates");
    let md = crate::report::markdown(
        &[crate::report::Column {
            label: "default",
            source: "test tables",
            evaluation: &e,
        }],
        "Generated by a test",
    );
    assert!(
        md.contains("1 reproduced, 0 contradicted, 0 not resolved"),
        "{md}"
    );
    assert!(
        md.contains("| `c1` ([figure](figures/f.png)) | Fig 0: \"q\""),
        "{md}"
    );
    let csv = crate::report::csv(&e);
    assert_eq!(csv.lines().count(), 2);
    assert!(csv.contains(",reproduced"));
}

/// A classifier that calls a fifth of the eye's stationary runs translation: a table whose runs
/// read one third translation holds one sixth by eye. "P(translation) above 0.3" passes on
/// the labels as they are and fails once corrected; the verdict follows the corrected test,
/// the raw one is kept beside it, and a claim the labels cannot correct is left as it was.
#[test]
fn corrected_probabilities_decide_and_the_raw_verdict_is_kept() {
    let root = Root::new("corrected");
    root.table("walls", &[(1.0, 600, 300, vec![])]);
    let mut model = String::from("classifier,eye,machine,runs\n");
    model.push_str("gait,stationary,stationary,80\ngait,stationary,translation,20\n");
    model.push_str("gait,translation,translation,100\n");
    root.file("model", "model.csv", &model);
    let m =
        crate::correction::ErrorModel::read(&root.path().join("model/model.csv")).expect("model");
    let text = format!(
        "alpha = 0.05\n[[claim]]\nid = \"t\"\n{HEAD}kind = \"probability\"\ntable = \"walls\"\nselect = {{}}\nevent = [\"gait == translation\"]\nabove = 0.3\n[[claim]]\nid = \"o\"\n{HEAD}kind = \"probability\"\ntable = \"walls\"\nselect = {{}}\nevent = [\"gap_outcome == yes\"]\nabove = 0.5\n"
    );
    let spec = parse(&text, Path::new("claims.toml")).expect("spec");
    let e = evaluate(&spec, root.path(), &[], Some(&m)).expect("evaluates");
    let t = &e.claims[0];
    assert_eq!(t.raw_verdict, Verdict::Reproduced, "{:?}", t.outcome);
    assert_eq!(t.verdict, Verdict::Contradicted, "{:?}", t.corrected);
    let k = t.corrected.as_ref().expect("corrected");
    assert!((k.estimate - 1.0 / 6.0).abs() < 1e-6, "{k:?}");
    assert!(
        k.interval.0 < 1.0 / 6.0 && k.interval.1 > 1.0 / 6.0,
        "{k:?}"
    );
    assert!(e.claims[1].corrected.is_none());
    assert_eq!(e.changed().len(), 1);
    let md = crate::report::markdown(
        &[crate::report::Column {
            label: "default",
            source: "test",
            evaluation: &e,
        }],
        "test",
    );
    assert!(md.contains("correction changes 1 verdict"), "{md}");
}

/// A relative margin scales with the reference level: 0.1 against 0.2 is within an absolute
/// 0.15 but twice the reference, far outside 20 % of it.
#[test]
fn a_relative_margin_reads_the_reference_level() {
    let root = Root::new("relative");
    root.table("s", &[(7.0, 100, 900, vec![]), (9.0, 200, 800, vec![])]);
    let c = |id: &str, margin: &str| {
        format!(
            "[[claim]]\nid = \"{id}\"\n{HEAD}kind = \"equivalence\"\ntables = [\"s\"]\nselect = {{ duration_s = [7, 9] }}\nacross = \"duration_s\"\nreference = 7\nevent = [\"gap_outcome == yes\"]\n{margin}\n"
        )
    };
    let got = verdicts(
        &root,
        &(c("abs", "margin = 0.15") + &c("rel", "margin = 0.2\nrelative_margin = true")),
    );
    want(
        &got,
        &[("abs", Verdict::Reproduced), ("rel", Verdict::Contradicted)],
    );
}

/// A monotone claim: a steady rise is reproduced; the issue's non-monotone response (0.10, 0.56,
/// 0.92, 0.70, 0.68), which a pooled trend test passes, is contradicted by its falling steps; a
/// flat response is contradicted by its missing effect.
#[test]
fn monotone_needs_every_step_and_the_effect() {
    let root = Root::new("monotone");
    let mk = |ps: &[f64]| -> Vec<(f64, usize, usize, Vec<f64>)> {
        ps.iter()
            .enumerate()
            .map(|(i, p)| {
                let yes = (p * 1000.0).round() as usize;
                (i as f64, yes, 1000 - yes, vec![])
            })
            .collect()
    };
    root.table("rise", &mk(&[0.1, 0.4, 0.6, 0.9]));
    root.table("hump", &mk(&[0.10, 0.56, 0.92, 0.70, 0.68]));
    root.table("flat", &mk(&[0.5, 0.5, 0.5]));
    let c = |id: &str, kind: &str, t: &str| {
        let extra = if kind == "monotone" {
            "step_margin = 0.05\neffect = 0.1\n"
        } else {
            ""
        };
        format!(
            "[[claim]]\nid = \"{id}\"\n{HEAD}kind = \"{kind}\"\ntable = \"{t}\"\nselect = {{}}\nalong = \"duration_s\"\nevent = [\"gap_outcome == yes\"]\ndirection = \"increasing\"\n{extra}"
        )
    };
    let got = verdicts(
        &root,
        &(c("rise", "monotone", "rise")
            + &c("hump", "monotone", "hump")
            + &c("flat", "monotone", "flat")
            + &c("hump-trend", "trend", "hump")),
    );
    want(
        &got,
        &[
            ("rise", Verdict::Reproduced),
            ("hump", Verdict::Contradicted),
            ("flat", Verdict::Contradicted),
            ("hump-trend", Verdict::Reproduced),
        ],
    );
}

/// Claims are marked by the classes they read, through events, run filters and scores alike:
/// a class under the recall or precision floor, or with fewer than ten runs behind either, is
/// weak; a claim on a numeric column or on reliable classes only is not marked; the mark
/// leaves the verdict alone and reaches the report and the CSV; a bad count names its line.
#[test]
fn claims_reading_a_weak_class_are_marked() {
    let root = Root::new("reliability");
    root.table("walls", &[(1.0, 600, 300, noisy(900, 5.0, 1.0, 3))]);
    let mut rel =
        String::from("classifier,class,recall_agree,recall_runs,precision_agree,precision_runs\n");
    rel.push_str("gait,translation,29,37,29,33\n");
    rel.push_str("gait,stationary,37,38,37,39\n");
    rel.push_str("gait,oscillation,5,5,5,5\n");
    root.file("labels", "reliability.csv", &rel);
    let r = crate::reliability::Reliability::read(&root.path().join("labels/reliability.csv"))
        .expect("reliability");
    let text = format!(
        "alpha = 0.05\n\
         [[claim]]\nid = \"t\"\n{HEAD}kind = \"probability\"\ntable = \"walls\"\nselect = {{}}\nevent = [\"gait == translation\"]\nabove = 0.3\n\
         [[claim]]\nid = \"s\"\n{HEAD}kind = \"probability\"\ntable = \"walls\"\nselect = {{}}\nevent = [\"gait == stationary\"]\nabove = 0.3\n\
         [[claim]]\nid = \"f\"\n{HEAD}kind = \"ordering\"\na = {{ table = \"walls\", select = {{}}, among = [\"status == 0\", \"gait == stationary\"] }}\nb = {{ table = \"walls\", select = {{}}, among = [\"status == 0\", \"gait == oscillation\"] }}\nevent = [\"gap_outcome == yes\"]\nmargin = 0.0\n\
         [[claim]]\nid = \"n\"\n{HEAD}kind = \"probability\"\ntable = \"walls\"\nselect = {{}}\nevent = [\"gap_outcome == yes\"]\nabove = 0.5\n"
    );
    let spec = parse(&text, Path::new("claims.toml")).expect("spec");
    let mut e = evaluate(&spec, root.path(), &[], None).expect("evaluates");
    let before: Vec<Verdict> = e.claims.iter().map(|c| c.verdict).collect();
    e.mark(&r);
    let weak = |id: &str| -> Vec<String> {
        let c = e.claims.iter().find(|c| c.claim.id == id).expect("claim");
        c.weak.iter().map(|w| w.class.clone()).collect()
    };
    assert_eq!(weak("t"), ["translation"]);
    assert!(weak("s").is_empty());
    assert_eq!(weak("f"), ["oscillation"], "5 runs: under the ten");
    assert!(weak("n").is_empty());
    let after: Vec<Verdict> = e.claims.iter().map(|c| c.verdict).collect();
    assert_eq!(before, after);
    assert_eq!(e.reliable_counts().map(|(a, b, c)| a + b + c), [2, 2]);
    let col = crate::report::Column {
        label: "default",
        source: "here",
        evaluation: &e,
    };
    let md = crate::report::markdown(&[col], "test");
    assert!(
        md.contains("`t` ([figure](figures/f.png)) *weak class*"),
        "{md}"
    );
    assert!(md.contains("recall 29/37 = 0.78"), "{md}");
    assert!(crate::report::csv(&e).contains(",\"gait translation\"\n"));
    root.file("labels", "bad.csv", &rel.replace("29,33", "34,33"));
    let err = crate::reliability::Reliability::read(&root.path().join("labels/bad.csv"))
        .expect_err("agree > runs");
    assert!(
        err.to_string()
            .contains("bad.csv:2: precision_agree 34 exceeds precision_runs 33"),
        "{err}"
    );
}

/// The shipped claims file parses, with unique ids, and every claim that reads a class of a
/// classifier maps onto the classes the labels know (so the reliability marks can find them).
#[test]
fn the_shipped_claims_file_parses() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../pipelines/claims.toml");
    let spec = crate::load(&path).expect("pipelines/claims.toml parses");
    let mut ids: Vec<&str> = spec.claims.iter().map(|c| c.id.as_str()).collect();
    let n = ids.len();
    ids.sort_unstable();
    ids.dedup();
    assert_eq!(ids.len(), n, "duplicate claim ids");
    assert!(n >= 90, "{n} claims");
}

/// A monotone claim on a classifier's class is also tested on corrected shares: with a fifth
/// of the eye's stationary runs called translation, classifier shares 0.3, 0.5, 0.7 of
/// translation along x are 0.125, 0.375, 0.625 by eye, so the corrected first-to-last change
/// is 0.5 (the raw one 0.4), every step rises, and the claim of a rise by more than 0.1 is
/// reproduced on the corrected test.
#[test]
fn monotone_claims_are_corrected_too() {
    let root = Root::new("monotone-corrected");
    let mut p = String::from("point,point_name,duration_s,runs\n");
    let mut r = String::from("point,seed_index,status,gait\n");
    for (i, q) in [0.3, 0.5, 0.7].iter().enumerate() {
        let _ = writeln!(p, "{i},p{i},{},1000", i + 1);
        for s in 0..1000 {
            let g = if (s as f64) < q * 1000.0 {
                "translation"
            } else {
                "stationary"
            };
            let _ = writeln!(r, "{i},{s},0,{g}");
        }
    }
    root.file("walls", "points.csv", &p);
    root.file("walls", "runs.csv", &r);
    let mut model = String::from("classifier,eye,machine,runs\n");
    model.push_str("gait,stationary,stationary,800\ngait,stationary,translation,200\n");
    model.push_str("gait,translation,translation,1000\n");
    root.file("model", "model.csv", &model);
    let m =
        crate::correction::ErrorModel::read(&root.path().join("model/model.csv")).expect("model");
    let text = format!(
        "alpha = 0.05\n[[claim]]\nid = \"m\"\n{HEAD}kind = \"monotone\"\ntable = \"walls\"\nselect = {{}}\nalong = \"duration_s\"\nevent = [\"gait == translation\"]\ndirection = \"increasing\"\nstep_margin = 0.05\neffect = 0.1\n"
    );
    let spec = parse(&text, Path::new("claims.toml")).expect("spec");
    let e = evaluate(&spec, root.path(), &[], Some(&m)).expect("evaluates");
    let c = &e.claims[0];
    assert!((c.outcome.estimate - 0.4).abs() < 1e-9, "{:?}", c.outcome);
    let k = c.corrected.as_ref().expect("corrected");
    assert!((k.estimate - 0.5).abs() < 1e-6, "{k:?}");
    assert!(
        k.statistic
            .starts_with("corrected P(gait == translation) rises"),
        "{k:?}"
    );
    assert!(
        k.detail.contains("duration_s 1 -> 2: 0.1250 -> 0.3750"),
        "{k:?}"
    );
    assert_eq!(c.verdict, Verdict::Reproduced);
}

/// docs/claims.md's table of thresholds ("Every threshold and the words it comes from",
/// printed by scripts/claims-thresholds.py) lists exactly the claims of pipelines/claims.toml,
/// in file order, so the justification of a threshold cannot go missing or go stale silently.
#[test]
fn the_threshold_table_lists_every_claim() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let spec = crate::load(&root.join("pipelines/claims.toml")).expect("claims parse");
    let doc = std::fs::read_to_string(root.join("docs/claims.md")).expect("docs/claims.md");
    let (Some(a), Some(b)) = (
        doc.find("<!-- thresholds:begin -->"),
        doc.find("<!-- thresholds:end -->"),
    ) else {
        panic!("docs/claims.md has no thresholds table markers");
    };
    let listed: Vec<&str> = doc[a..b]
        .lines()
        .filter_map(|l| l.strip_prefix("| `")?.split('`').next())
        .collect();
    let ids: Vec<&str> = spec.claims.iter().map(|c| c.id.as_str()).collect();
    assert_eq!(
        listed, ids,
        "docs/claims.md's thresholds table is stale: rerun scripts/claims-thresholds.py"
    );
}
