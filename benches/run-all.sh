#!/usr/bin/env bash
# Every performance number of docs/performance.md, measured in one session on this machine and
# written to benches/results/<date>-<machine>.csv. Run on a quiet machine (nothing else compiling):
#   bash benches/run-all.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p linkbots >/dev/null 2>&1
bin=${CARGO_TARGET_DIR:-target}/release/linkbots
machine=$(lscpu | sed -n 's/^Model name: *//p' | tr ' ' '-' | head -1)-$(nproc)cpu
out=benches/results/$(date -u +%Y-%m-%d)-$machine.csv
echo "measurement,scene,threads,isa,repeat,value,unit" > "$out"
rec() { echo "$1,$2,$3,$4,$5,$6,$7" >> "$out"; }

# 1. Standard scenes, bot-steps/s, 1 and 2 threads, 3 repeats each.
for rep in 1 2 3; do
  for t in 1 2; do
    $bin bench --threads $t --work 200000000 | while read -r name rate _unit rest; do
      rec bench "$name" "$t" best "$rep" "$rate" bot-steps/s
    done
  done
done
# 2. The same, single thread, per instruction set (runtime dispatch; results are bit-identical).
for isa in baseline avx2 avx512; do
  $bin bench --threads 1 --isa $isa --work 100000000 2>/dev/null | while read -r name rate _unit rest; do
    rec bench-isa "$name" 1 "$isa" 1 "$rate" bot-steps/s
  done || true
done
# 3. 1000 seeds x 20 s of an N = 7 link-bot at a wall, 1 and 2 threads; wall time and peak memory.
for rep in 1 2 3; do
  for t in 1 2; do
    rm -rf /tmp/lb-bench
    /usr/bin/time -f "%e %M" -o /tmp/lb-time $bin ensemble run pipelines/sweeps/bench-wall-1000.toml \
      --out /tmp/lb-bench --threads $t >/dev/null 2>&1
    read -r wall kb < /tmp/lb-time
    rec ensemble-1000 n7-wall "$t" best "$rep" "$wall" s
    rec ensemble-1000-peak-rss n7-wall "$t" best "$rep" "$kb" KiB
  done
done
# 4. The full phase diagram at 100 of its 1000 seeds (scale x10 for the full figure).
rm -rf /tmp/lb-phase
/usr/bin/time -f "%e %M" -o /tmp/lb-time $bin ensemble run pipelines/sweeps/phase-diagram-full.toml \
  --out /tmp/lb-phase --seeds 100 --threads 2 >/dev/null 2>&1
read -r wall kb < /tmp/lb-time
rec phase-diagram-100-seeds n7-wall 2 best 1 "$wall" s
rm -rf /tmp/lb-phase /tmp/lb-bench
# 5. The NumPy reference, single thread, in the same session.
if python3 -c "import numpy" 2>/dev/null; then
  python3 benches/reference/bench_ref.py --replicas 8 | grep -v "^#" | while read -r name rate _unit rest; do
    rec numpy-reference "$name" 1 numpy 1 "$rate" bot-steps/s
  done
fi
echo "wrote $out"
# 6. Only with LINKBOTS_BENCH_FULL=1 (about 10 min): the full phase diagram, all 1000 seeds, in
#    its own file (benches/results/full/).
if [ "${LINKBOTS_BENCH_FULL:-0}" = 1 ]; then
  mkdir -p benches/results/full
  full=benches/results/full/$(date -u +%Y-%m-%d)-$machine.csv
  echo "measurement,scene,threads,isa,repeat,value,unit" > "$full"
  rm -rf /tmp/lb-phase-full
  /usr/bin/time -f "%e %M" -o /tmp/lb-time $bin ensemble run pipelines/sweeps/phase-diagram-full.toml \
    --out /tmp/lb-phase-full --threads 2 >/dev/null 2>&1
  read -r wall kb < /tmp/lb-time
  echo "phase-diagram-1000-seeds,n7-wall,2,best,1,$wall,s" >> "$full"
  echo "phase-diagram-1000-seeds-peak-rss,n7-wall,2,best,1,$kb,KiB" >> "$full"
  rm -rf /tmp/lb-phase-full
  echo "wrote $full"
fi
