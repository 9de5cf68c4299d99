#!/usr/bin/env python3
"""The 25 cells that the full phase diagram (phase-diagram-full: 1000 seeds and 0.02 s frames since
2026-12-25; first 100 seeds at 0.1 s frames, then at 0.02 s) shares with gaits-phase (1000
seeds, 0.02 s frames): a run is fixed by (scene, parameters, seed), so the seeds both have of a
shared cell are the same runs in both sweeps (recorded at two frame spacings, in the first run).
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
    try:
        with open(f"{root}/{name}/runs.csv") as f:
            rows = list(csv.DictReader(f))
    except FileNotFoundError:
        # The committed tables keep runs as Parquet only (.gitignore): read it with polars.
        import polars as pl

        rows = pl.read_parquet(f"{root}/{name}/runs.parquet").cast(pl.Utf8).to_dicts()
    for r in rows:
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
