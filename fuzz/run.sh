#!/usr/bin/env bash
# Runs the coverage-guided fuzz targets (libFuzzer via cargo-fuzz, docs/reliability.md).
#
#   bash fuzz/run.sh SECONDS [--all] [TARGET...]   exploring: a random seed, SECONDS per target
#   bash fuzz/run.sh --ci [--all] [TARGET...]       CI: a fixed seed and a fixed number of runs
#
# Exploring, each target runs for SECONDS from the committed seed corpus (fuzz/corpus/TARGET, read only)
# and the inputs that ever failed (fuzz/regressions/TARGET), with libFuzzer's limits as the pass
# condition: no panic, no input taking over 1 s (-timeout=1), no allocation over 1 GiB
# (-malloc_limit_mb=1024). New corpus entries and any crashing input go to
# $FUZZ_WORK (default $HOME/.cache/linkbots-fuzz-work), not into the tree; a crash is copied to
# fuzz/regressions/TARGET/ for the corpus test to replay once it is fixed. Without --all or a
# target list, the targets built without polars (CI's set); --all adds claims, design and labels
# (their build compiles polars under the coverage flags: about 16 minutes on 2 cores).
# --ci makes the run a repeatable check rather than a search: seed 1, a fixed number of
# executions per target (8 to 17 s each on the 2-core machine of docs/reliability.md), and a
# fresh working corpus, so the same commit takes nearly the same path here and in CI (hash maps
# seeded per process still vary it slightly). A
# time-boxed random search once failed CI on a finding unrelated to the change under test
# (fuzz/regressions/cluster): searching is for `fuzz/run.sh SECONDS`, and what it finds is
# fixed and committed to fuzz/regressions, which every run replays.
# Instrumented builds go to $FUZZ_TARGET_DIR (default $HOME/.cache/linkbots-fuzz-target).
set -euo pipefail
cd "$(dirname "$0")"
usage="usage: fuzz/run.sh SECONDS|--ci [--all] [TARGET...]"
mode=${1:?$usage}
shift
[[ $mode == --ci || $mode =~ ^[1-9][0-9]*$ ]] || { echo "$usage (got $mode first)" >&2; exit 2; }
# Executions per target in --ci mode: 8 to 17 s each on the 2-core VM of docs/reliability.md.
ci_runs() {
  case $1 in
    point_file) echo 30000 ;;
    run_file) echo 50000 ;;
    manifest) echo 200000 ;;
    claims|design|labels) echo 50000 ;;
    *) echo 300000 ;;
  esac
}
features=()
targets=()
# The targets whose readers are built without polars (crates/fuzz: all but claims, design, labels).
light=(scene sweep manifest cluster point_file run_file export)
for a in "$@"; do
  if [[ $a == --all ]]; then
    features=(--features table-readers)
    targets+=("${light[@]}" claims design labels)
  else
    targets+=("$a")
  fi
done
(( ${#targets[@]} )) || targets=("${light[@]}")
for t in "${targets[@]}"; do
  case $t in claims|design|labels) features=(--features table-readers) ;; esac
done
export CARGO_TARGET_DIR="${FUZZ_TARGET_DIR:-$HOME/.cache/linkbots-fuzz-target}"
work="${FUZZ_WORK:-$HOME/.cache/linkbots-fuzz-work}"
if ! cargo fuzz --version >/dev/null 2>&1; then
  echo "=== fuzz: installing cargo-fuzz (crates.io)"
  cargo install cargo-fuzz --version 0.13.2 --locked
fi
t0=$(date +%s)
# Stable toolchain, no sanitizer: coverage instrumentation (sancov) needs no nightly flag, and
# the workspace forbids unsafe code, which is what AddressSanitizer would watch.
cargo fuzz build -s none --release ${features[@]+"${features[@]}"}
echo "=== fuzz: built in $(( $(date +%s) - t0 )) s"
status=0
for t in "${targets[@]}"; do
  # This run's findings only: an artifact left by an earlier run (fixed since) is not copied.
  rm -rf "$work/artifacts/$t"
  mkdir -p "$work/corpus/$t" "$work/artifacts/$t" "regressions/$t"
  log="$work/$t.log"
  if [[ $mode == --ci ]]; then
    # A fresh working corpus: what earlier runs on this machine added must not change the run.
    grown="$work/ci-corpus/$t"
    rm -rf "$grown" && mkdir -p "$grown"
    budget=(-seed=1 -runs="$(ci_runs "$t")")
  else
    grown="$work/corpus/$t"
    budget=(-max_total_time="$mode")
  fi
  t1=$(date +%s)
  if cargo fuzz run -s none --release ${features[@]+"${features[@]}"} "$t" "$grown" "corpus/$t" "regressions/$t" -- \
      "${budget[@]}" -timeout=1 -malloc_limit_mb=1024 -rss_limit_mb=2048 \
      -artifact_prefix="$work/artifacts/$t/" -print_final_stats=1 >"$log" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo "?")
    echo "=== fuzz: $t: ${runs} executions in $(( $(date +%s) - t1 )) s, coverage ${cov} edges, no failure"
  else
    status=1
    echo "=== fuzz: $t FAILED; its log ($log) ends:"
    tail -40 "$log"
    for a in "$work/artifacts/$t"/*; do
      [[ -f $a ]] && cp "$a" "regressions/$t/" && echo "=== fuzz: kept $a as fuzz/regressions/$t/$(basename "$a")"
    done
  fi
done
exit $status
