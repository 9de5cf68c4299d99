#!/usr/bin/env bash
# Frame-spacing study (docs/analysis.md, "Frame spacing"): every classified sweep recorded at
# 0.02 s and at 0.1 s frames (record_every 20 and 100 at dt = 1e-3 s), the same runs (recording
# does not change a trajectory), 16 seeds per point; prints per sweep and classifier how many
# runs change label between the two spacings.
#   bash scripts/frame-spacing.sh [SEEDS]     (from the repository root, after a release build)
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=${1:-16}
bin=${LINKBOTS:-${CARGO_TARGET_DIR:-target}/release/linkbots}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for s in gaits-phase gap-width broken-walls curved-r2.8 curved-three transport enclosure two-linkbots; do
  for every in 20 100; do
    sed -e "s|^record_every = .*|record_every = $every|" \
        -e "s|^scene = \"\\.\\./|scene = \"$PWD/pipelines/|" "pipelines/sweeps/$s.toml" > "$work/$s-$every.toml"
    "$bin" ensemble run "$work/$s-$every.toml" --out "$work/runs/$s-$every" --seeds "$seeds" > /dev/null 2>&1
    "$bin" analyze "$work/runs/$s-$every" --out "$work/tables/$s-$every" > /dev/null 2>&1
  done
done
python3 - "$work/tables" <<'PY'
import csv, sys, os
root = sys.argv[1]
cols = {"gait": "gait", "passage_time_s": "passage", "leave_time_s": "leave", "transport": "transport",
        "passage_time_s_chain1": "passage chain 1"}
print("sweep | classifier | runs | changed label | changed (%) | event time shift median (s)")
for s in sorted({d.rsplit("-", 1)[0] for d in os.listdir(root)}):
    a = {(r["point"], r["seed_index"]): r for r in csv.DictReader(open(f"{root}/{s}-20/runs.csv"))}
    b = {(r["point"], r["seed_index"]): r for r in csv.DictReader(open(f"{root}/{s}-100/runs.csv"))}
    for c, name in cols.items():
        if c not in next(iter(a.values())):
            continue
        keys = [k for k in a if k in b and a[k]["status"] == "0"]
        if c.endswith("_s") or c.endswith("chain1"):
            lab = lambda r: r[c] != ""
        else:
            lab = lambda r: r[c]
        changed = sum(lab(a[k]) != lab(b[k]) for k in keys)
        shifts = sorted(abs(float(b[k][c]) - float(a[k][c])) for k in keys if a[k][c] and b[k][c]) if c.endswith("_s") or c.endswith("chain1") else []
        med = f"{shifts[len(shifts)//2]:.3f}" if shifts else "-"
        print(f"{s} | {name} | {len(keys)} | {changed} | {100*changed/max(1,len(keys)):.1f} | {med}")
PY
