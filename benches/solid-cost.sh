#!/usr/bin/env bash
# What solid bodies cost (issue 12): alternated runs of an old and a new `linkbots bench` in one
# session, so both see the same machine state (benches/bench-ab.sh on the scenes with links,
# walls, a disc or other chains). Writes raw rows to benches/results/solid/ and prints the
# median rate of each binary per scene and their ratio.
#   bash benches/solid-cost.sh OLD_BINARY NEW_BINARY [REPEATS]
# The old binary is a build of the commit before solid bodies (d87f93f). Build it with its own
# CARGO_TARGET_DIR (docs/contributing.md: two checkouts must not share one).
set -euo pipefail
cd "$(dirname "$0")/.."
machine=$(lscpu | sed -n 's/^Model name: *//p' | tr ' ()' '-__' | head -1)-$(nproc)cpu
mkdir -p benches/results/solid
SCENES="n7-free n7-wall n7-disc two-linkbots ten-linkbots" exec bash benches/bench-ab.sh "$1" "$2" \
  "${3:-5}" "benches/results/solid/$(date -u +%Y-%m-%d)-solid-cost-$machine.csv"
