#!/usr/bin/env bash
# The test command: installs the external HDF5 readers if missing, then runs every test in the
# release profile (the same profile as real runs, so heavy dependencies compile once).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-test-tools.sh
cargo test --release --workspace "$@"
