#!/usr/bin/env bash
# Two `linkbots` binaries on every standard scene of `linkbots bench` (1 thread, the machine's
# best instruction set), alternated REPEATS times in one sitting so both see the same machine
# state; prints the medians and their ratio (new / old) as a Markdown table. Quicker than
# benches/speed.sh (no ensembles, no LAMMPS anchor): the check that a change costs nothing.
#   bash benches/bench-ab.sh OLD_BINARY NEW_BINARY [REPEATS] [OUT.csv]
# SCENES="n7-wall two-linkbots" picks scenes (default: all eight); benches/solid-cost.sh is this
# script on the scenes solid bodies touch.
set -euo pipefail
cd "$(dirname "$0")/.."
old=$1; new=$2; reps=${3:-5}
machine=$(lscpu | sed -n 's/^Model name: *//p' | tr ' ()' '-__' | head -1)-$(nproc)cpu
out=${4:-benches/results/speed/$(date -u +%Y-%m-%d)-ab-$machine.csv}
echo "binary,scene,repeat,bot_steps_per_s" > "$out"
for rep in $(seq 1 "$reps"); do
  for which in old new; do
    bin=$old; [ "$which" = new ] && bin=$new
    for scene in ${SCENES:-free-bot n7-free n7-wall n7-disc n3-wall n31-wall two-linkbots ten-linkbots}; do
      rate=$("$bin" bench --scene "$scene" --threads 1 --work 20000000 | awk '{print $2}')
      echo "$which,$scene,$rep,$rate" >> "$out"
    done
  done
done
python3 - "$out" <<'PY'
import csv, statistics as st, sys
rows = list(csv.DictReader(open(sys.argv[1])))
scenes = list(dict.fromkeys(r["scene"] for r in rows))
print("| scene | old median | new median | new / old |\n|---|---|---|---|")
for s in scenes:
    m = {b: st.median(float(r["bot_steps_per_s"]) for r in rows if r["scene"] == s and r["binary"] == b)
         for b in ("old", "new")}
    print(f"| {s} | {m['old']:.3e} | {m['new']:.3e} | {m['new'] / m['old']:.2f} |")
PY
echo "raw rows: $out"
