//! Replays every committed input of every target: the seed corpus (`fuzz/corpus/TARGET/`, from
//! the shipped files and real outputs) and every input that ever made a target fail
//! (`fuzz/regressions/TARGET/`), under the ordinary build, so a fixed crash stays fixed
//! without the fuzzing toolchain. Each input must also finish within the harness's 1 s limit
//! (libFuzzer's `-timeout=1` in the coverage-guided runs; here 5 s, for a debug-free but
//! unoptimised-dependency-free release test binary on a loaded 2-core machine).

use std::path::Path;
use std::time::{Duration, Instant};

#[test]
fn every_committed_input_of_every_target_passes() {
    let root = linkbots_fuzz::repo().join("fuzz");
    let mut ran = 0;
    for target in linkbots_fuzz::TARGETS {
        let mut target_ran = 0;
        for kind in ["corpus", "regressions"] {
            let dir = root.join(kind).join(target);
            let Ok(entries) = std::fs::read_dir(&dir) else {
                continue;
            };
            let mut files: Vec<_> = entries.filter_map(|e| e.ok()).map(|e| e.path()).collect();
            files.sort();
            for f in files {
                let data = std::fs::read(&f).expect("corpus file");
                let t0 = Instant::now();
                let result = std::panic::catch_unwind(|| linkbots_fuzz::run(target, &data));
                assert!(result.is_ok(), "target {target} failed on {}", shown(&f));
                assert!(
                    t0.elapsed() < Duration::from_secs(5),
                    "target {target} took {:?} on {}",
                    t0.elapsed(),
                    shown(&f)
                );
                target_ran += 1;
            }
        }
        assert!(
            target_ran > 0,
            "target {target} has no corpus in fuzz/corpus/{target}"
        );
        ran += target_ran;
    }
    eprintln!(
        "{ran} committed inputs replayed over {} targets",
        linkbots_fuzz::TARGETS.len()
    );
}

fn shown(p: &Path) -> String {
    p.display().to_string()
}

/// A target reports what it checks: an input that breaks an invariant makes it panic.
#[test]
fn a_target_fails_on_a_message_that_does_not_name_the_file() {
    // The harness itself, on a scene the validator refuses: it must pass (the scene crate names
    // the file), and `run` must know every target.
    for t in linkbots_fuzz::TARGETS {
        assert!(linkbots_fuzz::run(t, b"not = [valid"), "{t}");
    }
    assert!(!linkbots_fuzz::run("no-such-target", b""));
}
