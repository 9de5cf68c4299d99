#!/usr/bin/env python3
"""Draws the runs of the labelled set (data/labels/, docs/analysis.md "Labelled runs").

Per sweep: `random` runs drawn uniformly per point (seed indices 0..15, the quick profile's
seeds; a run is the same (sweep, point, seed) in every profile), then `stratified` runs added
from the classes the current classifier assigns rarely, so that every class has candidates.
The classifier's label is used only to choose which runs to look at; it is never shown to the
labeller, and the manifest the labeller sees has opaque ids only.

    python3 scripts/label-sample.py            # writes data/labels/sample.csv
    python3 scripts/label-sample.py --round 2  # appends round 2 (ids r300...)
    python3 scripts/label-sample.py --round 3 TABLES  # appends round 3 (ids r400...)
    python3 scripts/label-sample.py --round 4 RUNS    # appends round 4 (ids r700...)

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
    # The open-ended broken walls, named broken-walls until 2026-12-24 (when the closed maze
    # became the default broken-walls sweep); the labels carry the new name.
    "broken-walls-open": (1, "passage", 6),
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


# Round 3 (after the transport, gap, two-link-bot and gait rules were changed and frozen; the
# held-out labels of the changed rules): sweep -> (column, {predicted class: runs}, random runs
# per point, relabel). Drawn from seed indices 16 on (never labelled before) of ensembles run
# with more seeds (`linkbots ensemble run SWEEP --seeds K`, K in SEEDS3), plus, for the gait
# sweep, every run labelled in rounds 1-2: those labels described 30 s runs, the gait runs are
# 60 s now, so they are labelled again.
ROUND3 = [
    ("gaits-phase", "gait", {"oscillation": 8, "translation": 6, "stationary": 6}, 1, True),
    ("transport", "transport", {"pull": 10, "wrap": 8, "push": 5}, 1, False),
    ("enclosure", "transport", {"push": 6}, 2, False),
    ("gap-width", "gap_outcome", {"blocked": 18, "passed": 6, "slid away": 8}, 0, False),
    ("two-linkbots", "two_chain_outcome",
     {"both": 12, "chain 0 only": 12, "chain 1 only": 12, "neither": 4}, 0, False),
]
SEEDS3 = {"gaits-phase": 64, "transport": 64, "enclosure": 64, "gap-width": 256,
          "two-linkbots": 1000}


def round3(tables):
    rng = random.Random(20261218)
    have = list(csv.DictReader(open("data/labels/sample.csv")))
    out = []
    for sweep, col, strata, per_point, relabel in ROUND3:
        rows = [r for r in csv.DictReader(open(f"{tables}/{sweep}/runs.csv"))
                if r["status"] == "0"]
        fresh = [r for r in rows if SEEDS <= int(r["seed_index"]) < SEEDS3[sweep]]
        chosen = []
        by_point = {}
        for r in fresh:
            by_point.setdefault(int(r["point"]), []).append(r)
        for p, rs in sorted(by_point.items()):
            chosen += [(p, int(r["seed_index"]), "random3") for r in rng.sample(rs, per_point)]
        taken = {(p, k) for p, k, _ in chosen}
        for cls, k in strata.items():
            pool = [r for r in fresh if r[col] == cls
                    and (int(r["point"]), int(r["seed_index"])) not in taken]
            chosen += [(int(r["point"]), int(r["seed_index"]), "stratified3")
                       for r in rng.sample(pool, min(k, len(pool)))]
        if relabel:
            chosen += [(int(r["point"]), int(r["seed_index"]), "relabel3")
                       for r in have if r["sweep"] == sweep]
        out += [(sweep, p, k, how) for p, k, how in chosen]
    rng.shuffle(out)
    with open("data/labels/sample.csv", "a", newline="") as f:
        w = csv.writer(f)
        for i, (sweep, p, k, how) in enumerate(out):
            w.writerow([f"r{400 + i:03d}", sweep, p, k, how])
    print(f"{len(out)} runs appended -> data/labels/sample.csv")


# Round 4 (2026-12-24; the held-out round of issue 27): drawn in proportion to the population of
# runs, not by any classifier's label. Per classifier, runs drawn uniformly at random from every
# run of its sweeps in the paper profile (1000 seeds per point, RUNS = that profile's `runs/`),
# leaving out runs labelled before, so each class enters in proportion to how often it occurs
# and both recall and precision are estimated without weights. Drawn after the gait rule's
# stationary band was frozen (docs/analysis.md, "The stationary band"); no classifier's label is
# read. classifier -> (sweeps, runs to draw).
ROUND4 = [
    ("gait", ["gaits-phase", "gaits-theta-s", "gaits-n-l", "gaits-n"], 120),
    ("gap", ["gap-width"], 40),
    ("broken walls", ["broken-walls-open", "broken-walls-z"], 40),  # open far ends (see PLAN)
    ("curved", ["curved-three", "curved-r3.5", "curved-r2.8", "curved-r2"], 40),
    ("transport", ["transport", "enclosure"], 60),
    ("two link-bots", ["two-linkbots"], 40),
]


def round4(runs):
    import glob
    import os
    rng = random.Random(20261224)
    have = list(csv.DictReader(open("data/labels/sample.csv")))
    taken = {(r["sweep"], int(r["point"]), int(r["seed_index"])) for r in have}
    out = []
    for _, sweeps, k in ROUND4:
        pool = []
        for sweep in sweeps:
            points = len(glob.glob(os.path.join(runs, sweep, "point-*.h5")))
            if points == 0:
                sys.exit(f"{runs}/{sweep}: no point files (run the paper profile first)")
            pool += [(sweep, p, s) for p in range(points) for s in range(1000)
                     if (sweep, p, s) not in taken]
        out += [(sweep, p, s, "random4") for sweep, p, s in rng.sample(pool, k)]
    rng.shuffle(out)
    first = 700
    with open("data/labels/sample.csv", "a", newline="") as f:
        w = csv.writer(f)
        for i, (sweep, p, s, how) in enumerate(out):
            w.writerow([f"r{first + i:03d}", sweep, p, s, how])
    print(f"{len(out)} runs appended -> data/labels/sample.csv")


def main():
    if "--round" in sys.argv:
        args = sys.argv[sys.argv.index("--round") + 1:]
        if args[:1] == ["2"]:
            return round2()
        if args[:1] == ["3"] and len(args) == 2:
            return round3(args[1])
        if args[:1] == ["4"] and len(args) == 2:
            return round4(args[1])
        sys.exit("usage: label-sample.py [--round 2 | --round 3 TABLES | --round 4 RUNS]")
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
