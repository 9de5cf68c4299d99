#!/usr/bin/env bash
# What the opt-in engine options buy (issue 26): `[integrator] increments = "uniform"` and
# `closing_walls = "off"`, each and both, against the defaults, all with one binary, alternated
# in one session so every configuration sees the same machine state.
#   bash benches/engine-options.sh BINARY [REPEATS]
# Rows: every standard scene of `linkbots bench` (1 thread, the machine's best instruction set),
# n7-wall with AVX2, the closed and the open broken-walls maze (`ensemble run`, 8 seeds, 1 thread,
# bot-steps per CPU second = closing line's bot-steps / user time; the options are written into
# copies of the scenes), and the LAMMPS anchor back to back when it is installed (see
# benches/speed.sh). Raw rows go to benches/results/speed/; medians and ratios are printed.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$(realpath "$1"); reps=${2:-5}
machine=$(lscpu | sed -n 's/^Model name: *//p' | tr ' ()' '-__' | head -1)-$(nproc)cpu
out=benches/results/speed/$(date -u +%Y-%m-%d)-engine-options-$machine.csv
echo "options,case,repeat,bot_steps_per_s" > "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=benches/common.sh
source benches/common.sh
configs="default uniform closing-off both"
flags() {  # CONFIG -> bench flags
  case $1 in
    default) echo "" ;;
    uniform) echo "--increments uniform" ;;
    closing-off) echo "--closing-walls off" ;;
    both) echo "--increments uniform --closing-walls off" ;;
  esac
}
# One copy of pipelines/ per configuration, its scenes' [integrator] tables given the options.
for c in $configs; do
  mkdir -p "$tmp/$c"
  cp -r pipelines "$tmp/$c/"
  lines=""
  case $c in
    uniform) lines='increments = "uniform"' ;;
    closing-off) lines='closing_walls = "off"' ;;
    both) lines='increments = "uniform"\nclosing_walls = "off"' ;;
  esac
  if [ -n "$lines" ]; then
    for f in "$tmp/$c"/pipelines/scenes/broken-walls*.toml; do
      sed -i "s/^\[integrator\]$/[integrator]\n$lines/" "$f"
      grep -q '^closing_walls\|^increments' "$f"
    done
  fi
done
for rep in $(seq 1 "$reps"); do
  for c in $configs; do
    f=$(flags "$c")
    for scene in free-bot n7-free n7-wall n7-disc n3-wall n31-wall two-linkbots ten-linkbots; do
      # shellcheck disable=SC2086
      rate=$("$bin" bench --scene "$scene" --threads 1 --work 20000000 $f | awk '{print $2}')
      echo "$c,$scene,$rep,$rate" >> "$out"
    done
    # shellcheck disable=SC2086
    rate=$("$bin" bench --scene n7-wall --threads 1 --isa avx2 --work 20000000 $f | awk '{print $2}')
    echo "$c,n7-wall-avx2,$rep,$rate" >> "$out"
    echo "$c,maze-closed,$rep,$(ensemble_rate "$bin" "$tmp/$c/pipelines/sweeps/broken-walls.toml" 8)" >> "$out"
    echo "$c,maze-open,$rep,$(ensemble_rate "$bin" "$tmp/$c/pipelines/sweeps/broken-walls-open.toml" 8)" >> "$out"
  done
  lammps_row "$rep" "$out"
done
python3 - "$out" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
configs = ["default", "uniform", "closing-off", "both"]
cases = []
for r in rows:
    if r["case"] not in cases and r["options"] != "lammps":
        cases.append(r["case"])
def med(o, c):
    v = [float(x["bot_steps_per_s"]) for x in rows if x["options"] == o and x["case"] == c]
    return statistics.median(v) if v else None
print("case | default median | uniform / default | closing-off / default | both / default")
for c in cases:
    d = med("default", c)
    print(f"{c} | {d:.3e} | " + " | ".join(f"{med(o, c) / d:.3f}" for o in configs[1:]))
lam = med("lammps", "lammps-64x7")
if lam:
    print(f"LAMMPS anchor (64 chains of 7, 1 thread) | {lam:.3e}")
    for c in ("n7-wall", "n7-wall-avx2"):
        print(f"{c} / LAMMPS | " + " | ".join(f"{o} {med(o, c) / lam:.2f}" for o in configs))
print("open / closed maze cost per bot-step | " + " | ".join(
    f"{o} {med(o, 'maze-open') / med(o, 'maze-closed'):.2f}" for o in configs))
PY
echo "raw: $out"
