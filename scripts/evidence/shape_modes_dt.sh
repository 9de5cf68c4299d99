#!/usr/bin/env bash
# The free link-bot's shape-mode amplitudes against dt, with normal and uniform noise increments
# (docs/accuracy.md, "Shape modes converge at order 1/2"). Runs the CI check's shape sweep
# (pipelines/check/shape.toml: a free N = 7 link-bot, 20 s, random initial shapes) with SEEDS
# seeds at dt = 1e-3, 2.5e-4 and 1.25e-4 s (frames every 0.1 s) with normal increments and at
# the first two with `increments = "uniform"`, analyses each, and prints the per-run RMS
# amplitudes of the flapping and breathing modes, the observed order of convergence of the
# normal runs and their extrapolated dt -> 0 limit.
#   bash scripts/evidence/shape_modes_dt.sh BINARY [SEEDS]      (8192 seeds: about 6 min on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=$(realpath "$1"); seeds=${2:-8192}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run() {  # NAME DT RECORD_EVERY INCREMENTS
  local d=$tmp/$1
  mkdir -p "$d/check" "$d/scenes"
  sed "s/^full_tracks = .*/full_tracks = $seeds/; s/^record_every = .*/record_every = $(( $3 * 10 ))/" \
    pipelines/check/shape.toml > "$d/check/shape.toml"
  sed "s/^dt = .*/dt = $2/; s/^record_every = .*/record_every = $3/; s/^\[integrator\]$/[integrator]\nincrements = \"$4\"/" \
    pipelines/scenes/free-linkbot.toml > "$d/scenes/free-linkbot.toml"
  "$bin" ensemble run "$d/check/shape.toml" --seeds "$seeds" --out "$d/runs" > /dev/null 2>&1
  "$bin" analyze "$d/runs" --out "$d/tables" > /dev/null 2>&1
  rm -rf "$d/runs"
  echo "$1,$2,$4,$d/tables/shape_modes.csv" >> "$tmp/index"
}
run normal-1e-3 1e-3 10 normal
run normal-2.5e-4 2.5e-4 40 normal
run normal-1.25e-4 1.25e-4 80 normal
run uniform-1e-3 1e-3 10 uniform
run uniform-2.5e-4 2.5e-4 40 uniform
python3 - "$tmp/index" "$seeds" <<'PY'
import csv, math, sys
runs = [l.strip().split(",") for l in open(sys.argv[1])]
amp = {}
for name, dt, inc, path in runs:
    for row in csv.DictReader(open(path)):
        # The strongest mode of each kind (rows are in decreasing variance).
        key = (name, row["kind"])
        if key not in amp:
            amp[key] = (float(row["per_run_amplitude_cm"]), float(row["per_run_amplitude_se"]))
print(f"{sys.argv[2]} seeds per setting; per-run RMS amplitude (cm) +- 1 SE")
print("| setting | dt (s) | flapping | breathing |")
print("|---|---|---|---|")
for name, dt, inc, _ in runs:
    f, b = amp[name, "flapping"], amp[name, "breathing"]
    print(f"| {inc} | {dt} | {f[0]:.5f} +- {f[1]:.5f} | {b[0]:.5f} +- {b[1]:.5f} |")
def order(ratio):
    # f(h) = f0 + c h^p at h = 8, 2, 1 (units of 1.25e-4 s): (8^p - 2^p) / (2^p - 1) = ratio.
    lo, hi = 0.01, 4.0
    for _ in range(100):
        p = (lo + hi) / 2
        if (8 ** p - 2 ** p) / (2 ** p - 1) < ratio:
            lo = p
        else:
            hi = p
    return p
for kind in ("flapping", "breathing"):
    (a8, s8), (a2, s2), (a1, s1) = (amp[f"normal-{d}", kind] for d in ("1e-3", "2.5e-4", "1.25e-4"))
    p = order((a8 - a2) / (a2 - a1))
    # The fit hangs on the small difference a2 - a1: its order at that difference +- 1 SE.
    se = (s2 * s2 + s1 * s1) ** 0.5
    p_lo, p_hi = order((a8 - a2) / (a2 - a1 + se)), order((a8 - a2) / max(a2 - a1 - se, 1e-12))
    f0 = a1 - (a2 - a1) / (2 ** p - 1)
    print(f"{kind}: observed order {p:.2f} ({p_lo:.2f}-{p_hi:.2f} with a2 - a1 +- 1 SE); "
          f"extrapolated dt -> 0 limit {f0:.4f} cm; dt = 1e-3 s is {100 * (a8 / f0 - 1):+.1f} % above "
          f"it and {100 * (a8 / a1 - 1):+.1f} % above dt = 1.25e-4 s; uniform - normal at 1e-3 s "
          f"{100 * (amp['uniform-1e-3', kind][0] / a8 - 1):+.2f} %, at 2.5e-4 s "
          f"{100 * (amp['uniform-2.5e-4', kind][0] / a2 - 1):+.2f} %")
PY
