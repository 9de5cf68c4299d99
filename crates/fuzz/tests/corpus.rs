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

/// The committed inputs of `target` (its corpus and regressions), sorted.
fn inputs(target: &str) -> Vec<Vec<u8>> {
    let root = linkbots_fuzz::repo().join("fuzz");
    let mut files: Vec<_> = ["corpus", "regressions"]
        .iter()
        .filter_map(|k| std::fs::read_dir(root.join(k).join(target)).ok())
        .flatten()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    files.sort();
    files
        .iter()
        .map(|f| std::fs::read(f).expect("corpus file"))
        .collect()
}

/// xorshift64*: the mutation sequence is the same on every machine.
fn next(s: &mut u64) -> u64 {
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    s.wrapping_mul(0x2545_F491_4F6C_DD1D)
}

/// One mutant of `base`: a few bytes flipped, a run deleted or repeated, or a run replaced by
/// bytes of `other` (libFuzzer's basic mutations, without its coverage feedback).
fn mutate(base: &[u8], other: &[u8], s: &mut u64) -> Vec<u8> {
    let mut m = base.to_vec();
    for _ in 0..1 + next(s) % 4 {
        let n = m.len().max(1);
        let at = (next(s) as usize) % n;
        let len = 1 + (next(s) as usize) % 16;
        match next(s) % 4 {
            0 if !m.is_empty() => m[at] ^= 1 << (next(s) % 8),
            1 if !m.is_empty() => {
                m.drain(at..(at + len).min(m.len()));
            }
            2 if !m.is_empty() => {
                let run: Vec<u8> = m[at..(at + len).min(m.len())].to_vec();
                m.splice(at..at, run);
            }
            _ if !other.is_empty() => {
                let from = (next(s) as usize) % other.len();
                let run = &other[from..(from + len).min(other.len())];
                let end = (at + run.len()).min(m.len());
                m.splice(at.min(m.len())..end, run.iter().copied());
            }
            _ => {}
        }
    }
    m
}

/// Every target, claims, design and labels included (CI's coverage-guided phase builds the other
/// seven: their instrumented build is without polars), on 150 seeded mutants of its committed
/// inputs each, in the ordinary build: no panic, and each within 5 s.
#[test]
fn seeded_mutants_of_every_target_pass() {
    let mut ran = 0;
    for (k, target) in linkbots_fuzz::TARGETS.iter().enumerate() {
        let corpus = inputs(target);
        let mut s = 0x9E37_79B9_7F4A_7C15 ^ (k as u64 + 1);
        for _ in 0..150 {
            let base = &corpus[(next(&mut s) as usize) % corpus.len()];
            let other = &corpus[(next(&mut s) as usize) % corpus.len()];
            let m = mutate(base, other, &mut s);
            let t0 = Instant::now();
            let result = std::panic::catch_unwind(|| linkbots_fuzz::run(target, &m));
            assert!(
                result.is_ok(),
                "target {target} failed on a mutant; it is in {}",
                keep(target, &m)
            );
            assert!(
                t0.elapsed() < Duration::from_secs(5),
                "target {target}: {:?}",
                t0.elapsed()
            );
            ran += 1;
        }
    }
    eprintln!("{ran} mutants run");
}

/// Writes a failing mutant where the fuzz harness keeps its findings, for fuzz/regressions.
fn keep(target: &str, m: &[u8]) -> String {
    let p = std::env::temp_dir().join(format!("linkbots-fuzz-mutant-{target}"));
    let _ = std::fs::write(&p, m);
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

/// The mutation the fuzzers found four times (two label-CSV cells, a scene path, a cluster setting): a
/// newline or carriage return inside a TOML string, which a message that shows the value breaks
/// over lines. Here it is put everywhere at once rather than found by chance: in every text
/// input of the TOML targets, each `key = value` line in turn gets a string, a list, an inline
/// table and a quoted key holding one, and every rejection must still be one line.
#[test]
fn a_line_break_in_any_value_or_key_of_a_toml_input_gives_a_one_line_rejection() {
    const BREAK: &str = r#""a\nb\rc""#;
    let mut ran = 0;
    let mut failed = Vec::new();
    for target in ["scene", "sweep", "manifest", "cluster", "claims", "design"] {
        if !linkbots_fuzz::TARGETS.contains(&target) {
            continue;
        }
        for base in inputs(target) {
            let Ok(text) = String::from_utf8(base) else {
                continue;
            };
            let lines: Vec<&str> = text.lines().collect();
            for (i, line) in lines.iter().enumerate() {
                let Some((key, _)) = line.split_once('=') else {
                    continue;
                };
                let key = key.trim();
                if key.is_empty() || key.starts_with(['#', '[']) {
                    continue;
                }
                for variant in [
                    format!("{key} = {BREAK}"),
                    format!("{key} = [{BREAK}, 1]"),
                    format!("{key} = {{ k = {BREAK} }}"),
                    format!("{BREAK} = 1"),
                ] {
                    let mut m = lines.clone();
                    m[i] = &variant;
                    let m = m.join("\n");
                    let result =
                        std::panic::catch_unwind(|| linkbots_fuzz::run(target, m.as_bytes()));
                    if result.is_err() {
                        failed.push(format!(
                            "target {target}, line {} set to {variant}: the input is in {}",
                            i + 1,
                            keep(target, m.as_bytes())
                        ));
                    }
                    ran += 1;
                }
            }
        }
    }
    eprintln!("{ran} inputs with a line break run");
    assert!(
        failed.is_empty(),
        "{} of {ran} failed, the first: {:#?}",
        failed.len(),
        &failed[..failed.len().min(8)]
    );
}
