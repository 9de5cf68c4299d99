#!/usr/bin/env bash
# What solid bodies cost (issue 12): alternated runs of an old and a new `linkbots bench` in one
# session, so both see the same machine state. Writes raw rows to benches/results/ and prints
# the median rate of each binary per scene and their ratio.
#   bash benches/solid-cost.sh OLD_BINARY NEW_BINARY [REPEATS]
# The old binary is a build of the commit before solid bodies (d87f93f), e.g. from a
# `git worktree add /tmp/old d87f93f` built with the same CARGO_TARGET_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
old=$1; new=$2; reps=${3:-5}
machine=$(lscpu | sed -n 's/^Model name: *//p' | tr ' ()' '-__' | head -1)-$(nproc)cpu
mkdir -p benches/results/solid
out=benches/results/solid/$(date -u +%Y-%m-%d)-solid-cost-$machine.csv
echo "binary,scene,repeat,bot_steps_per_s" > "$out"
for rep in $(seq 1 "$reps"); do
  for which in old new; do
    bin=$old; [ "$which" = new ] && bin=$new
    for scene in n7-free n7-wall n7-disc two-linkbots ten-linkbots; do
      rate=$("$bin" bench --scene "$scene" --threads 1 --work 20000000 | awk '{print $2}')
      echo "$which,$scene,$rep,$rate" >> "$out"
    done
  done
done
python3 - "$out" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
scenes = sorted({r["scene"] for r in rows}, key=lambda s: [r["scene"] for r in rows].index(s))
print("scene | old median | new median | new / old")
for s in scenes:
    med = {b: statistics.median(float(r["bot_steps_per_s"]) for r in rows if r["scene"] == s and r["binary"] == b) for b in ("old", "new")}
    print(f"{s} | {med['old']:.3e} | {med['new']:.3e} | {med['new'] / med['old']:.3f}")
PY
echo "raw: $out"
