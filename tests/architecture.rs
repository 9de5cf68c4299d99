//! The layout of `docs/architecture.md`, enforced: every workspace crate imports only the
//! workspace crates its row allows, no library crate depends on clap (the binary alone parses
//! arguments), and `crates/cli` stays within its line budget.
#![allow(clippy::unwrap_used)]

mod common;

use common::repo;
use std::collections::BTreeSet;

/// The crates `docs/architecture.md`'s "Layers" table allows each crate to import: (crate,
/// `Some(list)`, or `None` for "every crate above"). The docs are the one statement of the
/// layering; this test holds the code to it.
fn allowed() -> Vec<(String, Option<Vec<String>>)> {
    let doc = std::fs::read_to_string(repo("docs/architecture.md")).unwrap();
    let ticked = |cell: &str| -> Vec<String> {
        cell.split('`')
            .skip(1)
            .step_by(2)
            .map(str::to_string)
            .collect()
    };
    doc.lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| layer"))
        .filter_map(|l| {
            let cells: Vec<&str> = l.trim_matches('|').split(" | ").map(str::trim).collect();
            let [_, krate, _, imports] = cells[..] else {
                return None;
            };
            let name = ticked(krate).into_iter().next()?;
            let imports = match imports {
                "every crate above" => None,
                "none" => Some(Vec::new()),
                list => Some(ticked(list)),
            };
            Some((name, imports))
        })
        .collect()
}

/// Lines of Rust `crates/cli/src` may hold: argument parsing and printing.
const CLI_LINES: usize = 1500;

/// The `linkbots-*` dependencies (not dev-dependencies) of a crate, without the prefix, and
/// whether it depends on clap.
fn deps(dir: &str) -> (BTreeSet<String>, bool) {
    let path = repo(&format!("crates/{dir}/Cargo.toml"));
    let text = std::fs::read_to_string(&path).unwrap();
    let doc: toml::Table = text.parse().unwrap();
    let table = doc
        .get("dependencies")
        .and_then(|d| d.as_table())
        .cloned()
        .unwrap_or_default();
    let ours = table
        .keys()
        .filter_map(|k| k.strip_prefix("linkbots-").map(str::to_string))
        .collect();
    (ours, table.contains_key("clap"))
}

#[test]
fn every_crate_imports_only_what_its_layer_allows() {
    let allowed = allowed();
    let mut dirs: Vec<String> = std::fs::read_dir(repo("crates"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    dirs.sort();
    for dir in &dirs {
        let (ours, clap) = deps(dir);
        if dir == "cli" {
            continue;
        }
        assert!(
            !clap,
            "crates/{dir} depends on clap: only crates/cli parses arguments"
        );
        let row = allowed.iter().find(|(d, _)| d == dir).unwrap_or_else(|| {
            panic!("crates/{dir} has no row in docs/architecture.md's Layers table")
        });
        let Some(list) = &row.1 else {
            // The orchestration layer may import every crate below it, never the binary. The
            // Python binding is a front end like the binary: it may import `study` too (the
            // claims stage), never the binary.
            let front_end = dir == "python";
            assert!(
                (front_end || !ours.contains("study")) && !ours.contains("cli"),
                "crates/{dir} imports {ours:?}"
            );
            continue;
        };
        let extra: Vec<&String> = ours.iter().filter(|d| !list.contains(d)).collect();
        assert!(
            extra.is_empty(),
            "crates/{dir} imports {extra:?}, which docs/architecture.md does not allow (allowed: {list:?})"
        );
    }
    // Every row names a crate that exists.
    assert!(
        allowed.len() >= 18,
        "the Layers table has {} rows",
        allowed.len()
    );
    for (d, _) in &allowed {
        assert!(
            dirs.iter().any(|x| x == d),
            "docs/architecture.md names crates/{d}, which does not exist"
        );
    }
}

#[test]
fn the_binary_is_argument_parsing_and_printing() {
    let mut lines = 0;
    for e in std::fs::read_dir(repo("crates/cli/src")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "rs") {
            lines += std::fs::read_to_string(&p).unwrap().lines().count();
        }
    }
    assert!(
        lines <= CLI_LINES,
        "crates/cli/src has {lines} lines (budget {CLI_LINES}): move the logic into a library crate (docs/architecture.md)"
    );
    assert!(!repo("crates/cli/build.rs").exists());
}
