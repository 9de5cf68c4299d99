#!/usr/bin/env bash
# What the speed work of issue 26 bought: an old and a new `linkbots` binary alternated in one
# session (so both see the same machine state), plus the LAMMPS anchor run back to back.
#   bash benches/speed.sh OLD_BINARY NEW_BINARY [REPEATS]
# Rows: every standard scene of `linkbots bench` (1 thread, the machine's best instruction set
# and AVX2), the closed broken-walls maze (sweep broken-walls) and its open-ended variant
# (broken-walls-open), and a recorded gait sweep
# (`ensemble run`, 1 thread: bot-steps per CPU second = closing line's bot-steps / user time).
# The anchor needs `pip install lammps numpy` and Debian's libmpich12 (see
# ../shared/peers/lammps_chains.py); it is skipped when the module is missing. Raw rows go to
# benches/results/speed/; medians and ratios are printed.
set -euo pipefail
cd "$(dirname "$0")/.."
old=$1; new=$2; reps=${3:-5}
machine=$(lscpu | sed -n 's/^Model name: *//p' | tr ' ()' '-__' | head -1)-$(nproc)cpu
out=benches/results/speed/$(date -u +%Y-%m-%d)-speed-$machine.csv
echo "binary,case,repeat,bot_steps_per_s" > "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=benches/common.sh
source benches/common.sh
for rep in $(seq 1 "$reps"); do
  for which in old new; do
    bin=$old; [ "$which" = new ] && bin=$new
    for scene in free-bot n7-free n7-wall n7-disc n3-wall n31-wall two-linkbots ten-linkbots; do
      rate=$("$bin" bench --scene "$scene" --threads 1 --work 20000000 | awk '{print $2}')
      echo "$which,$scene,$rep,$rate" >> "$out"
    done
    rate=$("$bin" bench --scene n7-wall --threads 1 --isa avx2 --work 20000000 | awk '{print $2}')
    echo "$which,n7-wall-avx2,$rep,$rate" >> "$out"
    # The closed maze (sweep broken-walls since 2026-12-24, 15 designs) and the open-ended one
    # (broken-walls-open); results before that date name them broken-walls-closed (3 designs)
    # and broken-walls.
    echo "$which,maze-closed,$rep,$(ensemble_rate "$bin" pipelines/sweeps/broken-walls.toml 8)" >> "$out"
    echo "$which,maze-open,$rep,$(ensemble_rate "$bin" pipelines/sweeps/broken-walls-open.toml 8)" >> "$out"
    echo "$which,gaits-phase-ensemble,$rep,$(ensemble_rate "$bin" pipelines/sweeps/gaits-phase.toml 8)" >> "$out"
    echo "$which,wall-theta-c-ensemble,$rep,$(ensemble_rate "$bin" pipelines/sweeps/wall-theta-c.toml 16)" >> "$out"
  done
  lammps_row "$rep" "$out"
done
python3 - "$out" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
cases = []
for r in rows:
    if r["case"] not in cases:
        cases.append(r["case"])
med = {(r["binary"], c): statistics.median(float(x["bot_steps_per_s"]) for x in rows
        if x["case"] == c and x["binary"] == r["binary"]) for r in rows for c in cases
        if any(x["case"] == c and x["binary"] == r["binary"] for x in rows)}
print("case | old median | new median | new / old")
for c in cases:
    if ("old", c) in med:
        print(f"{c} | {med['old', c]:.3e} | {med['new', c]:.3e} | {med['new', c] / med['old', c]:.3f}")
if ("lammps", "lammps-64x7") in med:
    lam = med["lammps", "lammps-64x7"]
    print(f"LAMMPS anchor (64 chains of 7, 1 thread) | {lam:.3e}")
    for c in ("n7-wall", "n7-wall-avx2"):
        print(f"{c} / LAMMPS | old {med['old', c] / lam:.2f} | new {med['new', c] / lam:.2f}")
for b in ("old", "new"):
    print(f"ensemble run wall-theta-c / bench n7-wall ({b}) | {med[b, 'wall-theta-c-ensemble'] / med[b, 'n7-wall']:.2f}")
bwc, bw = "maze-closed", "maze-open"
print(f"open / closed maze cost per bot-step | old {med['old', bw] / med['old', bwc]:.2f} | new {med['new', bw] / med['new', bwc]:.2f}")
PY
echo "raw: $out"
