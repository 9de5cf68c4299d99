//! `linkbots analyze` and `linkbots calibrate` end to end on small ensembles made by the engine:
//! the MSD against the analytic active Brownian curve, gaits and the phase table, passage with
//! Kaplan-Meier, transport, shape modes, and every bad input named in issue 4.
#![allow(clippy::unwrap_used)]

mod common;

use common::{bin, fails_with, ok, repo};
use linkbots_analysis::analyze::{Analysis, analyze_point};
use linkbots_analysis::msd::{abp_msd, msd_direct, msd_fft};
use linkbots_analysis::point::load;
use linkbots_analysis::{Options, analyze_dir};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn tmp(name: &str) -> PathBuf {
    common::scratch("analysis", name)
}

/// `linkbots analyze DIR --out <scratch>/name`, which must succeed; returns the tables' folder.
fn analyzed(dir: &Path, name: &str) -> PathBuf {
    let out = tmp(name);
    ok(bin().arg("analyze").arg(dir).arg("--out").arg(&out));
    out
}

/// Runs a fixture sweep (once per test process) and returns its directory.
fn ensemble(sweep: &str) -> PathBuf {
    static LOCK: OnceLock<std::sync::Mutex<()>> = OnceLock::new();
    let _g = LOCK.get_or_init(Default::default).lock().unwrap();
    let out = tmp(&format!("ens-{sweep}"));
    if !out.join("point-0000.h5").exists() {
        ok(bin()
            .args(["ensemble", "run"])
            .arg(repo(&format!(
                "crates/analysis/tests/fixtures/{sweep}.toml"
            )))
            .arg("--out")
            .arg(&out));
    }
    out
}

/// Reads a CSV table into (header, rows of cells).
fn csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|s| s.to_string())
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|s| s.to_string()).collect())
        .collect();
    (head, rows)
}

fn col(t: &(Vec<String>, Vec<Vec<String>>), name: &str) -> Vec<String> {
    let k =
        t.0.iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}: {:?}", t.0));
    t.1.iter().map(|r| r[k].clone()).collect()
}

fn nums(v: &[String]) -> Vec<f64> {
    v.iter()
        .map(|s| s.parse::<f64>().unwrap_or(f64::NAN))
        .collect()
}

#[test]
fn engine_msd_fft_equals_direct_and_matches_active_brownian() {
    let dir = ensemble("free-bot-open-sweep");
    let p = load(&dir.join("point-0000.h5")).unwrap();
    // FFT against the O(T^2) definition on a real engine track.
    let track: Vec<f64> = (0..p.frames)
        .flat_map(|k| {
            let c = p.centre_at(0, k, 0);
            [c[0], c[1]]
        })
        .collect();
    let lags: Vec<usize> = (0..p.frames).step_by(7).collect();
    let fast = msd_fft(&track);
    for (l, d) in lags.iter().zip(msd_direct(&track, &lags)) {
        assert!(
            (fast[*l] - d).abs() <= 1e-9 * d.max(1.0),
            "lag {l}: {} vs {d}",
            fast[*l]
        );
    }
    // Ensemble MSD against 4 D_t t + 2 v0^2/D_r^2 (D_r t + e^{-D_r t} - 1), defaults.
    let out = analyze_point(
        &p,
        &Options {
            only: vec![Analysis::Msd],
            ..Options::default()
        },
    )
    .unwrap();
    let mut worst: f64 = 0.0;
    for row in &out.msd {
        let get = |k: &str| match row.iter().find(|c| c.0 == k).unwrap().1 {
            linkbots_analysis::analyze::V::F(x) => x,
            _ => f64::NAN,
        };
        let (t, m, se) = (get("lag_s"), get("msd"), get("msd_se"));
        let a = abp_msd(t, 0.02, 2.0, 8.0);
        let z = (m - a).abs() / (se + 0.02 * a);
        worst = worst.max(z);
        assert!(z < 4.0, "lag {t} s: msd {m} +- {se}, analytic {a}");
    }
    assert!(worst > 0.0);
}

#[test]
fn calibrate_recovers_engine_parameters() {
    let dir = ensemble("free-bot-open-sweep");
    let out = analyzed(&dir, "free-tables");
    let pts = csv(&out.join("points.csv"));
    let v0 = nums(&col(&pts, "fit_v0"))[0];
    let dr = nums(&col(&pts, "fit_d_r"))[0];
    assert!((v0 - 8.0).abs() < 0.8, "v0 {v0}");
    assert!((dr - 2.0).abs() < 0.6, "D_r {dr}");
    // The bootstrap error bars cover the true values (within 4 SE) and are not degenerate.
    let v0_se = nums(&col(&pts, "fit_v0_se"))[0];
    let dr_se = nums(&col(&pts, "fit_d_r_se"))[0];
    eprintln!("v0 = {v0} +- {v0_se}, D_r = {dr} +- {dr_se}");
    assert!(
        v0_se > 0.0 && (v0 - 8.0).abs() < 4.0 * v0_se,
        "v0 {v0} +- {v0_se}"
    );
    assert!(
        dr_se > 0.0 && (dr - 2.0).abs() < 4.0 * dr_se,
        "D_r {dr} +- {dr_se}"
    );
    // The same through `calibrate` on the MSD table (columns lag_s, msd, msd_se renamed).
    let msd = csv(&out.join("msd.csv"));
    let mut text = String::from("lag,msd,se\n");
    for ((l, m), s) in col(&msd, "lag_s")
        .iter()
        .zip(col(&msd, "msd"))
        .zip(col(&msd, "msd_se"))
    {
        text.push_str(&format!("{l},{m},{s}\n"));
    }
    let f = tmp("measured.csv");
    std::fs::write(&f, text).unwrap();
    let o = bin().arg("calibrate").arg(&f).output().unwrap();
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success() && s.contains("[physics]") && s.contains("v0 = "),
        "{s}"
    );
    // The snippet's value lines are `key = number   # comment`.
    let value = |key: &str| -> f64 {
        let line = s
            .lines()
            .find(|l| l.starts_with(&format!("{key} = ")))
            .unwrap();
        line.split('=')
            .nth(1)
            .unwrap()
            .split('#')
            .next()
            .unwrap()
            .trim()
            .parse()
            .unwrap()
    };
    assert!((value("v0") - 8.0).abs() < 0.8 && value("d_t") >= 0.0 && value("d_r") > 0.0);
}

#[test]
fn wall_gaits_probabilities_and_phase_table() {
    let dir = ensemble("sweep-wall");
    let out = analyzed(&dir, "wall-tables");
    for t in ["runs", "points", "msd", "survival", "shape_modes", "phase"] {
        assert!(
            out.join(format!("{t}.parquet")).exists() && out.join(format!("{t}.csv")).exists(),
            "{t}"
        );
    }
    let pts = csv(&out.join("points.csv"));
    assert_eq!(pts.1.len(), 2);
    let sum: Vec<f64> = (0..2)
        .map(|r| {
            ["p_translation", "p_oscillation", "p_stationary"]
                .iter()
                .map(|c| nums(&col(&pts, c))[r])
                .sum()
        })
        .collect();
    for s in sum {
        assert!((s - 1.0).abs() < 1e-9, "gait probabilities sum to {s}");
    }
    for g in ["translation", "oscillation", "stationary"] {
        let (p, lo, hi) = (
            nums(&col(&pts, &format!("p_{g}"))),
            nums(&col(&pts, &format!("p_{g}_lo"))),
            nums(&col(&pts, &format!("p_{g}_hi"))),
        );
        for r in 0..2 {
            assert!(lo[r] <= p[r] && p[r] <= hi[r]);
        }
    }
    let runs = csv(&out.join("runs.csv"));
    assert_eq!(runs.1.len(), 16);
    assert!(col(&runs, "gait").iter().all(|g| {
        ["translation", "oscillation", "stationary", "unclassified"].contains(&g.as_str())
    }));
    let phase = csv(&out.join("phase.csv"));
    assert_eq!(phase.1.len(), 2);
    assert!(col(&phase, "dominant_gait").iter().all(|g| !g.is_empty()));
    let b = nums(&col(&pts, "breathing_amplitude_cm"));
    assert!(b.iter().all(|x| *x > 0.0), "breathing {b:?}");
}

#[test]
fn passage_survival_keeps_censored_runs() {
    for sweep in ["sweep-gap", "sweep-broken-walls"] {
        let dir = ensemble(sweep);
        let out = tmp(&format!("{sweep}-tables"));
        let r = analyze_dir(&dir, &out, &Options::default()).unwrap();
        assert_eq!(r.runs, 8);
        let sv = csv(&out.join("survival.csv"));
        let ev = col(&sv, "event");
        let s = nums(&col(&sv, "survival"));
        let at = nums(&col(&sv, "at_risk"));
        let pas: Vec<usize> = (0..ev.len()).filter(|&k| ev[k] == "passage").collect();
        assert!(!pas.is_empty(), "{sweep}: no passage rows");
        // At risk starts with every run (censored ones included) and S never increases.
        assert_eq!(at[pas[0]], 8.0);
        assert!(pas.windows(2).all(|w| s[w[1]] <= s[w[0]]));
        let pts = csv(&out.join("points.csv"));
        let n = nums(&col(&pts, "passage_runs"))[0];
        let e = nums(&col(&pts, "passage_events"))[0];
        let c = nums(&col(&pts, "passage_censored"))[0];
        assert_eq!(n, 8.0);
        assert_eq!(e + c, 8.0);
    }
}

#[test]
fn curved_channel_and_transport() {
    let out = tmp("curved-tables");
    analyze_dir(&ensemble("sweep-curved-r2.8"), &out, &Options::default()).unwrap();
    let pts = csv(&out.join("points.csv"));
    assert!(pts.0.contains(&"leave_surface_prob".to_string()));
    assert!(pts.0.contains(&"arc_length_before_leaving_cm".to_string()));

    let out = tmp("channel-tables");
    analyze_dir(&ensemble("sweep-channel"), &out, &Options::default()).unwrap();
    let pts = csv(&out.join("points.csv"));
    let v = nums(&col(&pts, "channel_speed"))[0];
    assert!(v > 0.5 && v < 10.0, "channel speed {v}");

    let out = tmp("disc-tables");
    analyze_dir(&ensemble("sweep-mobile-disc"), &out, &Options::default()).unwrap();
    let pts = csv(&out.join("points.csv"));
    let total: f64 = ["push", "pull", "pass", "wrap", "enclosure", "none"]
        .iter()
        .map(|c| nums(&col(&pts, &format!("p_{c}")))[0])
        .sum();
    assert!(
        (total - 1.0).abs() < 1e-9,
        "transport probabilities sum to {total}"
    );
    let runs = csv(&out.join("runs.csv"));
    assert_eq!(col(&runs, "transport").len(), 8);
}

#[test]
fn bad_inputs_name_the_file_and_the_problem() {
    // Not an ensemble.
    let empty = tmp("not-an-ensemble");
    std::fs::create_dir_all(&empty).unwrap();
    fails_with(
        &bin().arg("analyze").arg(&empty).output().unwrap(),
        &["not-an-ensemble", "not an ensemble directory"],
    );
    fails_with(
        &bin()
            .arg("analyze")
            .arg(tmp("missing-dir"))
            .output()
            .unwrap(),
        &["missing-dir", "cannot read directory"],
    );
    // A truncated point file.
    let src = ensemble("sweep-gap");
    let cut = tmp("truncated");
    std::fs::create_dir_all(&cut).unwrap();
    let bytes = std::fs::read(src.join("point-0000.h5")).unwrap();
    std::fs::write(cut.join("point-0000.h5"), &bytes[..bytes.len() / 3]).unwrap();
    fails_with(
        &bin().arg("analyze").arg(&cut).output().unwrap(),
        &["point-0000.h5"],
    );
    // Gaits asked for on a scene without a wall.
    let free = ensemble("free-bot-open-sweep");
    fails_with(
        &bin()
            .arg("analyze")
            .arg(&free)
            .args(["--only", "gait", "--out"])
            .arg(tmp("x"))
            .output()
            .unwrap(),
        &["point-0000.h5", "no [[wall]]", "no gait analysis"],
    );
    // Without --only it is a note, not an error.
    let o = bin()
        .arg("analyze")
        .arg(&free)
        .arg("--out")
        .arg(tmp("y"))
        .output()
        .unwrap();
    assert!(o.status.success() && String::from_utf8_lossy(&o.stderr).contains("no [[wall]]"));
    // A lag longer than the runs.
    fails_with(
        &bin()
            .arg("analyze")
            .arg(&free)
            .args(["--max-lag", "50", "--out"])
            .arg(tmp("z"))
            .output()
            .unwrap(),
        &["point-0000.h5", "too short for a maximum MSD lag of 50 s"],
    );
    fails_with(
        &bin()
            .arg("analyze")
            .arg(&free)
            .args(["--only", "gaits"])
            .output()
            .unwrap(),
        &["--only gaits", "unknown analysis"],
    );
    // calibrate: bad CSV lines, missing file, too few rows.
    let f = tmp("bad.csv");
    std::fs::write(&f, "lag,msd\n0.1,0.5\n0.2,oops\n").unwrap();
    fails_with(
        &bin().arg("calibrate").arg(&f).output().unwrap(),
        &["bad.csv:3", "msd = \"oops\" is not a number"],
    );
    std::fs::write(&f, "time,value\n0.1,0.5\n").unwrap();
    fails_with(
        &bin().arg("calibrate").arg(&f).output().unwrap(),
        &["bad.csv:1", "must name columns `lag` and `msd`"],
    );
    std::fs::write(&f, "0.1,0.5\n0.2,1.0\n").unwrap();
    fails_with(
        &bin().arg("calibrate").arg(&f).output().unwrap(),
        &["bad.csv", "need at least 3"],
    );
    fails_with(
        &bin()
            .arg("calibrate")
            .arg(tmp("nope.csv"))
            .output()
            .unwrap(),
        &["nope.csv", "cannot read"],
    );
}
