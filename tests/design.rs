//! `linkbots design` on the real engine at a CI-sized budget (issue 28): a tiny gap goal runs
//! end to end, writes its report, resumes from its tallies without running a batch, gives the
//! same bytes at 1 and 2 threads, refuses a budget below the certification's reserve and a bad
//! goal with a one-line error naming the field, and runs as a pipeline `design` stage. The
//! search's statistical guarantees are proved on a synthetic objective in
//! crates/design/tests/synthetic.rs; the full-size engine checks are in docs/design.md.

mod common;

use common::{bin, fresh_dir, repo, stderr};
use std::path::Path;

/// Four designs (theta_c 40/90 x alpha_s 15/75) in the 4 cm gap, 3 s runs, 16 certified seeds.
fn goal(dir: &Path) -> std::path::PathBuf {
    let scene = repo("pipelines/scenes/gap.toml");
    let text = format!(
        r#"description = "tiny gap blocker"
seed = 11
initial_seeds = 8
max_seeds = 16
certify_seeds = 16
certify_top = 2
coarse = 1
paper = {{ linkbot.0.theta_c = 90, linkbot.0.alpha_s = 75 }}

[space]
linkbot.0.theta_c = [40, 90]
linkbot.0.alpha_s = [15, 75]

[[scene]]
name = "gap"
scene = "{}"
duration = 3
record_every = 50
set = {{ wall.0.gap = 4.0 }}

[[target]]
id = "blocks"
event = ["gap_outcome == blocked"]
above = 0.5
why = "CI-sized"

[[target]]
id = "angle"
value = "v_angle_end_deg"
above = 10
why = "a mean target: the V angle at the end of the run (every run's is above 10 degrees)"
"#,
        scene.display()
    );
    let path = dir.join("goal.toml");
    std::fs::write(&path, text).expect("goal");
    path
}

fn design(goal: &Path, out: &Path, threads: &str, budget: &str) -> std::process::Output {
    bin()
        .current_dir(repo(""))
        .args(["design"])
        .arg(goal)
        .args(["--budget", budget, "--threads", threads, "--out"])
        .arg(out)
        .output()
        .expect("run linkbots")
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn design_runs_resumes_and_is_thread_count_independent() {
    let dir = fresh_dir("design", "tiny");
    let g = goal(&dir);
    let (one, two) = (dir.join("one"), dir.join("two"));
    let o = design(&g, &one, "1", "2e7");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("batch certify"), "{}", stderr(&o));
    let md = read(&one.join("design.md"));
    assert!(md.starts_with("# Design: tiny gap blocker\n\n"), "{md}");
    assert!(
        md.contains("## Answer") && md.contains("(the paper's)"),
        "{md}"
    );
    let csv = read(&one.join("designs.csv"));
    assert_eq!(csv.lines().count(), 1 + 4, "{csv}");
    assert!(
        csv.lines()
            .next()
            .is_some_and(|h| h.contains("blocks_p") && h.contains("angle_p")),
        "{csv}"
    );
    assert!(md.contains("mean(`v_angle_end_deg`"), "{md}");
    for f in ["design.png", "design.svg", "certified.csv"] {
        assert!(one.join(f).exists(), "{f}");
    }
    // Resume: every batch's tally is on disk, so nothing runs again and the report is the same.
    let again = design(&g, &one, "2", "2e7");
    assert!(again.status.success(), "{}", stderr(&again));
    assert!(!stderr(&again).contains("batch "), "{}", stderr(&again));
    assert_eq!(read(&one.join("designs.csv")), csv);
    // Tallies of another code version (or scene) are cleared and rerun, like ensembles.
    std::fs::write(one.join("code-version"), "code other\n").expect("marker");
    let o = design(&g, &one, "2", "2e7");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("cleared") && stderr(&o).contains("batch r000-n8"),
        "{}",
        stderr(&o)
    );
    assert_eq!(read(&one.join("designs.csv")), csv);
    // Two threads from nothing: the same bytes.
    let o = design(&g, &two, "2", "2e7");
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["designs.csv", "certified.csv"] {
        assert_eq!(read(&one.join(f)), read(&two.join(f)), "{f}");
    }
    // A stale tally is refused by name, with what to do.
    let t = std::fs::read_dir(two.join("batches"))
        .expect("batches")
        .map(|e| e.expect("entry").path())
        .find(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with("r000-n8-"))
        })
        .expect("round 0 tally");
    let text = read(&t).replacen("tally ", "tally x", 1);
    std::fs::write(&t, text).expect("edit");
    let o = design(&g, &two, "2", "2e7");
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("r000-n8-") && e.contains("delete it to recompute"),
        "{e}"
    );
}

#[test]
fn bad_budgets_and_goals_are_one_line_errors() {
    let dir = fresh_dir("design", "bad");
    let g = goal(&dir);
    let o = design(&g, &dir.join("out"), "1", "1000");
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("--budget 1000 bot-steps is below") && e.lines().count() == 1,
        "{e}"
    );
    std::fs::write(&g, read(&g).replace("above = 0.5", "above = 5")).expect("edit");
    let o = design(&g, &dir.join("out"), "1", "2e7");
    let e = stderr(&o);
    assert!(
        e.contains("goal.toml: target[0].above: expected a probability in [0, 1], found 5"),
        "{e}"
    );
}

#[test]
fn design_is_a_pipeline_stage() {
    let dir = fresh_dir("design", "stage");
    let g = goal(&dir);
    let manifest = dir.join("designs.toml");
    std::fs::write(
        &manifest,
        r#"description = "design stage"
root = "."
[profile.paper]
[[stage]]
name = "design/tiny"
kind = "design"
budget = 2e7
inputs = ["goal.toml"]
outputs = ["reports/designs/tiny"]
"#,
    )
    .expect("manifest");
    let o = bin()
        .current_dir(repo(""))
        .arg("reproduce")
        .arg(&manifest)
        .args(["--profile", "paper"])
        .output()
        .expect("run");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("reports/designs/tiny/design.md").exists());
    assert!(g.exists());
}
