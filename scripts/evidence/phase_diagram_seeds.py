#!/usr/bin/env python3
"""The full phase diagram at two seed counts: does the larger ensemble land inside the smaller
one's intervals? For each cell and gait, the 95 % Wilson interval of the smaller run (its
points.csv `p_GAIT_lo`, `p_GAIT_hi`) against the larger run's `p_GAIT`; the dominant gait per
cell in both; and the largest change of a probability. The smaller run's seeds are the first
seeds of the larger one (a run is fixed by scene, parameters and seed), so the two are not
independent: more than 95 % of the cells should agree.

Usage: scripts/evidence/phase_diagram_seeds.py SMALL_TABLE_DIR LARGE_TABLE_DIR
  e.g. git show d1c8987:reports/tables/phase-diagram-full/points.csv > /tmp/small/points.csv
  (the 100-seed table) and reports/tables/phase-diagram-full (1000 seeds since 2026-12-25)
"""
import csv
import sys

GAITS = ("translation", "oscillation", "stationary")


def load(d):
    with open(f"{d}/points.csv") as f:
        return {
            (float(r["linkbot0.theta_c"]), float(r["linkbot0.alpha_s"])): r
            for r in csv.DictReader(f)
        }


small, large = load(sys.argv[1]), load(sys.argv[2])
cells = sorted(set(small) & set(large))
inside = total = same_dominant = 0
worst = (0.0, None, None)
for c in cells:
    s, l = small[c], large[c]
    for g in GAITS:
        p = float(l[f"p_{g}"])
        lo, hi = float(s[f"p_{g}_lo"]), float(s[f"p_{g}_hi"])
        total += 1
        inside += lo - 1e-9 <= p <= hi + 1e-9  # the interval ends carry rounding (3e-18 at p = 0)
        d = abs(p - float(s[f"p_{g}"]))
        if d > worst[0]:
            worst = (d, c, g)
    dom = lambda r: max(GAITS, key=lambda g: float(r[f"p_{g}"]))
    same_dominant += dom(s) == dom(l)
runs_s = {int(small[c]["runs"]) for c in cells}
runs_l = {int(large[c]["runs"]) for c in cells}
print(f"{len(cells)} cells, runs per cell {sorted(runs_s)} against {sorted(runs_l)}")
print(f"large-run probability inside the small run's 95 % Wilson interval: {inside} of {total} ({100 * inside / total:.1f} %)")
print(f"same dominant gait: {same_dominant} of {len(cells)} cells")
print(f"largest change of a probability: {worst[0]:.3f} (theta_c, alpha_s = {worst[1]}, {worst[2]})")
