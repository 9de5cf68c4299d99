//! The committed study is the `paper` profile (1000 seeds per point): regenerating one sweep of
//! it on this machine, `linkbots reproduce --profile paper --only analyze/relaxation` into a
//! scratch work directory, gives the committed tables (CSV and Parquet) bit for bit. The whole
//! study regenerates the same way (`linkbots reproduce --profile paper`, about an hour on 2
//! cores; docs/claims.md); CI proves it on the sweep that takes seconds.
#![allow(clippy::unwrap_used)]

mod common;

use common::{bin, fresh_dir, repo, stderr};

#[test]
fn one_sweep_of_the_paper_profile_regenerates_the_committed_tables() {
    let work = fresh_dir("paper-profile", "work");
    let out = bin()
        .current_dir(repo("."))
        .args(["reproduce", "pipelines/paper.toml", "--profile", "paper"])
        .arg("--workdir")
        .arg(&work)
        .args(["--only", "analyze/relaxation"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let committed = repo("reports/tables/relaxation");
    let mut names: Vec<_> = std::fs::read_dir(&committed)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    names.sort();
    assert!(names.len() >= 4, "committed tables: {names:?}");
    for name in names {
        let a = std::fs::read(committed.join(&name)).unwrap();
        let b = std::fs::read(work.join("reports/tables/relaxation").join(&name)).unwrap();
        assert!(
            a == b,
            "{name:?} differs from the committed paper-profile table"
        );
    }
    let _ = std::fs::remove_dir_all(&work);
}
