#!/usr/bin/env python3
"""The 25 cells that the full phase diagram (phase-diagram-full, 100 seeds, 0.1 s frames) shares
with gaits-phase (1000 seeds, 0.02 s frames): a run is fixed by (scene, parameters, seed), so
seeds 0-99 of a shared cell are the same runs in both sweeps, recorded at two frame spacings.
Prints, per cell, how many of those runs get the same gait label, and the cell's translation /
oscillation / stationary fractions in both.

Usage: scripts/evidence/phase_diagram_consistency.py [TABLES_DIR]   (default reports/tables)
"""
import csv
import sys
from collections import defaultdict

root = sys.argv[1] if len(sys.argv) > 1 else "reports/tables"


def load(name):
    pts = {}
    with open(f"{root}/{name}/points.csv") as f:
        for r in csv.DictReader(f):
            pts[r["point"]] = (float(r["linkbot0.theta_c"]), float(r["linkbot0.alpha_s"]))
    runs = {}
    with open(f"{root}/{name}/runs.csv") as f:
        for r in csv.DictReader(f):
            runs[(pts[r["point"]], int(r["seed_index"]))] = r["gait"]
    return runs


full = load("phase-diagram-full")
part = load("gaits-phase")
cells = sorted({c for (c, _) in part})
same = total = 0
print("theta_c alpha_s  same/runs  full: T O S  gaits-phase(seeds<100): T O S")
for c in cells:
    seeds = sorted(s for (cc, s) in full if cc == c)
    n = ok = 0
    frac_f = defaultdict(int)
    frac_p = defaultdict(int)
    for s in seeds:
        if (c, s) not in part:
            continue
        n += 1
        ok += full[(c, s)] == part[(c, s)]
        frac_f[full[(c, s)]] += 1
        frac_p[part[(c, s)]] += 1
    same += ok
    total += n
    g = ("translation", "oscillation", "stationary")
    print(f"{c[0]:7.0f} {c[1]:7.0f}  {ok:4d}/{n:<4d}  " + " ".join(f"{frac_f[k]:3d}" for k in g)
          + "   " + " ".join(f"{frac_p[k]:3d}" for k in g))
print(f"all shared cells: {same}/{total} runs with the same gait label ({100 * same / max(total, 1):.1f} %)")
