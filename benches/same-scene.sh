#!/usr/bin/env bash
# Issue 26's ensemble target on one scene: `linkbots ensemble run` against `linkbots bench`
# for the same scene (the bench's n7-wall, benches/resources/n7-wall.toml) and thread count,
# alternated in one sitting. The ensemble's rate is its closing line's bot-steps over its
# wall-clock seconds (recording every 0.1 s, HDF5 blocks, the merge and the point file
# included), the bench's its printed bot-steps/s (stepping only).
#   bash benches/same-scene.sh BINARY [REPEATS] [THREADS]
# Raw rows go to benches/results/speed/; medians and the ratio are printed.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$1; reps=${2:-5}; threads=${3:-1}
machine=$(lscpu | sed -n 's/^Model name: *//p' | tr ' ()' '-__' | head -1)-$(nproc)cpu
out=benches/results/speed/$(date -u +%Y-%m-%d)-same-scene-${threads}t-$machine.csv
echo "case,repeat,bot_steps_per_s" > "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for rep in $(seq 1 "$reps"); do
  rate=$("$bin" bench --scene n7-wall --threads "$threads" --work 20000000 | awk '{print $2}')
  echo "bench,$rep,$rate" >> "$out"
  rm -rf "$tmp/e"
  t0=$(date +%s.%N)
  "$bin" ensemble run benches/resources/n7-wall-sweep.toml --threads "$threads" --out "$tmp/e" > "$tmp/log" 2>&1
  t1=$(date +%s.%N)
  steps=$(grep -o '[0-9.e+]* bot-steps in' "$tmp/log" | tail -1 | awk '{print $1}')
  python3 -c "print(f'ensemble,$rep,{float(\"$steps\") / ($t1 - $t0):.4e}')" >> "$out"
done
python3 - "$out" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
med = {c: statistics.median(float(r["bot_steps_per_s"]) for r in rows if r["case"] == c)
       for c in ("bench", "ensemble")}
print(f"bench {med['bench']:.4e}  ensemble {med['ensemble']:.4e}  ensemble/bench {med['ensemble'] / med['bench']:.3f}  ({sys.argv[1]})")
PY
