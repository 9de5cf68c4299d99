#!/usr/bin/env python3
"""Joins the blind labels (id, label, confidence, reason; one CSV per labeller, written from
the contact sheets alone) with the sample manifest (data/labels/sample.csv: which run each id
is) into data/labels/labels.csv.

    python3 scripts/label-merge.py LABELLER=FILE.csv [LABELLER=FILE.csv ...]
    python3 scripts/label-merge.py --append LABELLER=FILE.csv ...   # add a round to labels.csv

`--append` (round 4 on) adds the new labellers' rows after the rows already in labels.csv,
refusing an id that is already labelled; the per-labeller files of earlier rounds are not kept.

Labels that no longer describe the shipped runs go to data/labels/superseded.csv instead, with
the reason (SUPERSEDED below): they are kept, not used.
"""
import csv
import sys


# (sweep, rounds whose labels are superseded, why)
SUPERSEDED = [
    ("gaits-phase", {"random", "stratified", "round2"},
     "labelled on 30 s runs; the gait sweeps run 60 s since round 3 (relabelled as relabel3)"),
]


def superseded(row):
    for sweep, rounds, why in SUPERSEDED:
        if row[1] == sweep and row[4] in rounds:
            return why
    return None


def main():
    sample = {r["id"]: r for r in csv.DictReader(open("data/labels/sample.csv"))}
    rows = []
    append = sys.argv[1:2] == ["--append"]
    for arg in sys.argv[2 if append else 1:]:
        who, path = arg.split("=", 1)
        for r in csv.DictReader(open(path)):
            s = sample[r["id"].strip()]
            rows.append([s["id"], s["sweep"], s["point"], s["seed_index"], s["drawn"],
                         r["label"].strip(), r["confidence"].strip(), r["reason"].strip(), who])
    if append:
        have = {r["id"] for r in csv.DictReader(open("data/labels/labels.csv"))}
        again = sorted({r[0] for r in rows} & have)
        if again:
            sys.exit(f"already labelled: {again[:10]}")
        rows.sort(key=lambda r: int(r[0][1:]))
        with open("data/labels/labels.csv", "a", newline="") as f:
            csv.writer(f).writerows(rows)
        print(f"{len(rows)} labels appended -> data/labels/labels.csv")
        return
    missing = sorted(set(sample) - {r[0] for r in rows})
    if missing:
        print(f"warning: {len(missing)} sampled runs have no label: {missing[:10]}", file=sys.stderr)
    rows.sort(key=lambda r: r[0])
    head = ["id", "sweep", "point", "seed_index", "drawn", "label", "confidence", "reason", "labeller"]
    old = [r + [superseded(r)] for r in rows if superseded(r)]
    rows = [r for r in rows if not superseded(r)]
    with open("data/labels/labels.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(head)
        w.writerows(rows)
    with open("data/labels/superseded.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(head + ["superseded_because"])
        w.writerows(old)
    print(f"{len(rows)} labels -> data/labels/labels.csv, {len(old)} -> data/labels/superseded.csv")


if __name__ == "__main__":
    main()
