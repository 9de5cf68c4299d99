#!/usr/bin/env python3
"""Joins the blind labels (id, label, confidence, reason; one CSV per labeller, written from
the contact sheets alone) with the sample manifest (data/labels/sample.csv: which run each id
is) into data/labels/labels.csv.

    python3 scripts/label-merge.py LABELLER=FILE.csv [LABELLER=FILE.csv ...]
"""
import csv
import sys


def main():
    sample = {r["id"]: r for r in csv.DictReader(open("data/labels/sample.csv"))}
    rows = []
    for arg in sys.argv[1:]:
        who, path = arg.split("=", 1)
        for r in csv.DictReader(open(path)):
            s = sample[r["id"].strip()]
            rows.append([s["id"], s["sweep"], s["point"], s["seed_index"], s["drawn"],
                         r["label"].strip(), r["confidence"].strip(), r["reason"].strip(), who])
    missing = sorted(set(sample) - {r[0] for r in rows})
    if missing:
        print(f"warning: {len(missing)} sampled runs have no label: {missing[:10]}", file=sys.stderr)
    rows.sort(key=lambda r: r[0])
    with open("data/labels/labels.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["id", "sweep", "point", "seed_index", "drawn", "label", "confidence", "reason", "labeller"])
        w.writerows(rows)
    print(f"{len(rows)} labels -> data/labels/labels.csv")


if __name__ == "__main__":
    main()
