#!/usr/bin/env python3
"""Draws the runs of the labelled set (data/labels/, docs/analysis.md "Labelled runs").

Per sweep: `random` runs drawn uniformly per point (seed indices 0..15, the quick profile's
seeds; a run is the same (sweep, point, seed) in every profile), then `stratified` runs added
from the classes the current classifier assigns rarely, so that every class has candidates.
The classifier's label is used only to choose which runs to look at; it is never shown to the
labeller, and the manifest the labeller sees has opaque ids only.

    python3 scripts/label-sample.py            # writes data/labels/sample.csv
    python3 scripts/label-sample.py --round 2  # appends round 2 (ids r300...)

Round 2 adds runs of the classes round 1 left with fewer than 20 labels, drawn (again by the
classifier's label, never shown) from the quick-profile runs round 1 did not draw.
Run from the repository root after `linkbots reproduce --profile quick` (it reads
reports/tables/<sweep>/runs.csv).
"""
import csv
import random
import sys

# sweep -> (random runs per point, classifier column, extra runs per rare predicted class)
PLAN = {
    "gaits-phase": (2, "gait", 8),
    "gap-width": (5, "passage", 0),
    "broken-walls": (1, "passage", 6),
    "broken-walls-z": (1, "passage", 4),
    "curved-r2": (2, "leave", 2),
    "curved-r2.8": (2, "leave", 2),
    "curved-r3.5": (2, "leave", 2),
    "curved-three": (3, "leave", 2),
    "transport": (2, "transport", 6),
    "enclosure": (4, "transport", 0),
    "two-linkbots": (10, None, 0),
}
SEEDS = 16


def predicted(row, col):
    if col is None:
        return ""
    if col == "passage":
        return "passed" if row["passage_time_s"] not in ("", None) else "not passed"
    if col == "leave":
        return "left" if row["leave_time_s"] not in ("", None) else "stayed"
    return row[col]


# Round 2: sweep -> (classifier column, predicted class, runs to add); None = every run left.
ROUND2 = [
    ("gaits-phase", "gait", "oscillation", 10),
    ("curved-r2", "leave", "stayed", 2),
    ("curved-three", "leave", "stayed", 2),
    ("gap-width", "passage", "not passed", 14),
    ("enclosure", "transport", "enclosure", 16),
    ("transport", "transport", "wrap", 10),
    ("two-linkbots", None, None, None),
]


def round2():
    rng = random.Random(20261217)
    have = list(csv.DictReader(open("data/labels/sample.csv")))
    taken = {(r["sweep"], int(r["point"]), int(r["seed_index"])) for r in have}
    out = []
    for sweep, col, cls, k in ROUND2:
        rows = list(csv.DictReader(open(f"reports/tables/{sweep}/runs.csv")))
        pool = [r for r in rows if int(r["seed_index"]) < SEEDS and r["status"] == "0"
                and (sweep, int(r["point"]), int(r["seed_index"])) not in taken
                and (cls is None or predicted(r, col) == cls)]
        pick = pool if k is None else rng.sample(pool, min(k, len(pool)))
        out += [(sweep, int(r["point"]), int(r["seed_index"]), "round2") for r in pick]
    rng.shuffle(out)
    with open("data/labels/sample.csv", "a", newline="") as f:
        w = csv.writer(f)
        for i, (sweep, p, s, how) in enumerate(out):
            w.writerow([f"r{len(have) + i:03d}", sweep, p, s, how])
    print(f"{len(out)} runs appended -> data/labels/sample.csv")


def main():
    if "--round" in sys.argv:
        return round2()
    rng = random.Random(20261216)
    out = []
    for sweep, (per_point, col, extra) in PLAN.items():
        rows = list(csv.DictReader(open(f"reports/tables/{sweep}/runs.csv")))
        rows = [r for r in rows if int(r["seed_index"]) < SEEDS and r["status"] == "0"]
        by_point = {}
        for r in rows:
            by_point.setdefault(int(r["point"]), []).append(r)
        chosen = set()
        for p, rs in sorted(by_point.items()):
            for r in rng.sample(rs, min(per_point, len(rs))):
                chosen.add((p, int(r["seed_index"]), "random"))
        if extra:
            classes = {}
            for r in rows:
                classes.setdefault(predicted(r, col), []).append(r)
            counts = {c: sum(1 for (p, s, _) in chosen
                             if predicted(next(r for r in by_point[p] if int(r["seed_index"]) == s), col) == c)
                      for c in classes}
            for c, rs in sorted(classes.items()):
                if counts[c] >= 20:
                    continue
                pool = [r for r in rs if (int(r["point"]), int(r["seed_index"]), "random") not in chosen]
                for r in rng.sample(pool, min(extra, len(pool))):
                    chosen.add((int(r["point"]), int(r["seed_index"]), "stratified"))
        for p, s, how in sorted(chosen):
            out.append((sweep, p, s, how))
    rng.shuffle(out)
    with open("data/labels/sample.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["id", "sweep", "point", "seed_index", "drawn"])
        for i, (sweep, p, s, how) in enumerate(out):
            w.writerow([f"r{i:03d}", sweep, p, s, how])
    print(f"{len(out)} runs -> data/labels/sample.csv")


if __name__ == "__main__":
    main()
