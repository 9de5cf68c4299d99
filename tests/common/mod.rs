//! Helpers shared by the workspace tests that drive the `linkbots` binary: the binary, paths in
//! the repository, scratch space, and the check every failing command must pass (a non-zero exit,
//! no panic, a message naming what went wrong).
//!
//! Each test file compiles this module on its own and uses only part of it.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// The `linkbots` binary of this build.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_linkbots"))
}

/// A path relative to the repository root.
pub fn repo(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
}

/// Path `name` in this test process's scratch directory for `suite` (created, not emptied).
pub fn scratch(suite: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("linkbots-{suite}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch directory");
    dir.join(name)
}

/// An empty directory `name` in this test process's scratch space for `suite` (emptied if a
/// previous use left it behind).
pub fn fresh_dir(suite: &str, name: &str) -> PathBuf {
    let dir = scratch(suite, name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("fresh directory");
    dir
}

/// A command's standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs `cmd` and asserts it succeeded (its standard error is the failure message).
pub fn ok(cmd: &mut Command) -> Output {
    let o = cmd.output().expect("command starts");
    assert!(o.status.success(), "{}", stderr(&o));
    o
}

/// Asserts the command failed cleanly: non-zero exit, no panic or backtrace hint, and every one of
/// `needles` in its standard error.
pub fn fails_with(o: &Output, needles: &[&str]) {
    let e = stderr(o);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(!o.status.success(), "succeeded: {out}{e}");
    assert!(
        !e.contains("panicked") && !e.contains("RUST_BACKTRACE"),
        "panic: {e}"
    );
    for n in needles {
        assert!(e.contains(n), "stderr lacks {n:?}: {e}");
    }
}
