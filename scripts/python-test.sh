#!/usr/bin/env bash
# The Python bindings' test: a fresh venv, `pip install .` (builds the abi3 wheel with maturin
# from PyPI, reusing CARGO_TARGET_DIR), the test and notebook requirements
# (requirements-python.txt), pytest on python/tests against the installed wheel, then every
# notebook of examples/notebooks executed top to bottom. Prints how long each part took.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target}"
bin="$CARGO_TARGET_DIR/release/linkbots"
if [[ ! -x "$bin" ]]; then
  # The CLI is the reference the equality tests compare with.
  cargo build --release -p linkbots
fi
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
venv="$scratch/venv"
t0=$(date +%s)
python3 -m venv "$venv"
"$venv/bin/pip" install -q --disable-pip-version-check -r requirements-python.txt
t1=$(date +%s)
echo "=== python: venv and requirements took $(( t1 - t0 )) s"
# The wheel build: what a new user types. -v would show cargo's output; keep the log short.
"$venv/bin/pip" install --disable-pip-version-check . > "$scratch/wheel.log" 2>&1 || {
  tail -50 "$scratch/wheel.log"; exit 1; }
t2=$(date +%s)
echo "=== python: pip install . (wheel build) took $(( t2 - t1 )) s"
# Outside the source tree, so `import linkbots` is the installed wheel, not python/linkbots.
(cd "$scratch" && "$venv/bin/python" -c "import linkbots, sys; print('linkbots', linkbots.__version__, 'from', linkbots.__file__)")
LINKBOTS_BIN="$bin" "$venv/bin/python" -m pytest -q -p no:cacheprovider --import-mode=append python/tests
t3=$(date +%s)
echo "=== python: pytest took $(( t3 - t2 )) s"
"$venv/bin/python" scripts/run-notebooks.py examples/notebooks/*.ipynb
t4=$(date +%s)
echo "=== python: notebooks took $(( t4 - t3 )) s"
