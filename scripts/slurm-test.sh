#!/usr/bin/env bash
# The real-scheduler tests (tests/slurm.rs) against a one-node Slurm cluster on this machine:
# starts it with scripts/slurm-local.sh (installing slurm-wlm and munge if missing), runs the
# tests with LINKBOTS_SLURM_REQUIRED=1 (a missing cluster fails instead of skipping), and stops
# the daemons on exit, also when a test fails (trap). A cluster that was already running is
# left running. Extra arguments go to cargo test.
set -euo pipefail
cd "$(dirname "$0")/.."
was_up=0
sinfo -h >/dev/null 2>&1 && was_up=1
bash scripts/slurm-local.sh start
if [ "$was_up" -eq 0 ]; then
  trap 'bash scripts/slurm-local.sh stop' EXIT
fi
LINKBOTS_SLURM_REQUIRED=1 cargo test --release --test slurm "$@"
