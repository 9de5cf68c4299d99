#!/usr/bin/env python3
"""The disk the paper profile's ensembles take, by the estimate `linkbots ensemble run` checks
before it starts (`linkbots ensemble estimate`): every ensemble stage of pipelines/paper.toml at
its paper seed count. A stage's `duration` override is applied through a temporary copy of its
sweep. Usage: python3 benches/resources/paper-disk.py [LINKBOTS_BINARY]
"""
import pathlib, re, subprocess, sys, tempfile, tomllib

root = pathlib.Path(__file__).resolve().parents[2]
binary = sys.argv[1] if len(sys.argv) > 1 else "linkbots"
manifest = tomllib.loads((root / "pipelines/paper.toml").read_text())
default = manifest["profile"]["paper"]["seeds"]
total = 0.0
rows = []
for st in manifest["stage"]:
    if st.get("kind") != "ensemble":
        continue
    sweep = root / st["inputs"][0]
    seeds = st.get("seeds", default)
    if isinstance(seeds, dict):
        seeds = seeds.get("paper", default)
    path = sweep
    if "duration" in st:
        text = re.sub(r"(?m)^duration\s*=.*$", "", sweep.read_text())
        text = f"duration = {st['duration']}\n" + text
        tmp = sweep.with_name(f".estimate-{sweep.name}")
        tmp.write_text(text)
        path = tmp
    out = subprocess.run([binary, "ensemble", "estimate", str(path), "--seeds", str(seeds)],
                         capture_output=True, text=True, check=True).stdout
    if path != sweep:
        path.unlink()
    mib = float(re.search(r"about ([0-9.]+) MiB", out).group(1))
    total += mib
    rows.append((st["name"], seeds, mib))
for name, seeds, mib in sorted(rows, key=lambda r: -r[2]):
    print(f"{name:45s} {seeds:5d} seeds {mib:9.1f} MiB")
print(f"{'all ' + str(len(rows)) + ' ensemble stages':45s} {'':11s} {total:9.1f} MiB = {total / 1024:.2f} GiB")
