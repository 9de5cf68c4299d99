import os, sys; sys.path.insert(0, os.path.dirname(os.path.abspath(__file__))); TT = os.environ.get("TT", "scratch/transport-threshold")
from common import *
A = f"{TT}/an"
sets = [("20 s", "runs20-c7.5", 20), ("40 s", "runs40-c7.5", 40)]
if os.path.exists(f"{A}/runs80-c7.5/runs.csv"): sets.append(("80 s", "runs80-c7.5", 80))
extra = [("40 s @ 15 cm", "runs40-c15", 40)]
if os.path.exists(f"{A}/runs80-c30/runs.csv"): extra.append(("80 s @ 30 cm", "runs80-c30", 80))
D = {name: load(f"{A}/{d}") for name, d, _ in sets + extra}
T = {name: t for name, _, t in sets + extra}
pts = D["20 s"][0]
names = [s[0] for s in sets] + [e[0] for e in extra]
K = ["push", "pull", "pass", "wrap"]
def probs(rs): return " / ".join(f"{frac(rs, lambda r, k=k: r['cls']==k):.3f}" for k in K)

print("\n#### Per point, 200 seeds: P(push) / P(pull) / P(pass) / P(wrap) (carry 7.5 cm unless stated)\n")
print("| pt | point | " + " | ".join(names) + " |"); print("|---|---|" + "---|" * len(names))
for p in sorted(pts):
    print(f"| {p} | {label(pts[p])} | " + " | ".join(probs([r for r in D[n][1] if r["point"] == p and r["status"] == 0]) for n in names) + " |")

for title, s in [("all 9 (alpha_s, d_obj) pooled", {}), ("d_obj = 4 cm (the N-trend claims' select), alpha_s pooled", {"object.0.size": 4.0}), ("d_obj = 6 cm", {"object.0.size": 6.0}), ("d_obj = 2 cm", {"object.0.size": 2.0})]:
    print(f"\n#### Per N, {title}: P(push) / P(pull) / P(pass) / P(wrap)\n")
    print("| N | " + " | ".join(names) + " |"); print("|---|" + "---|" * len(names))
    for n in [5, 7, 11]:
        print(f"| {n} | " + " | ".join(probs(sel(D[nm][1], **{"linkbot0.n": n, **s})) for nm in names) + " |")

# transitions 20 -> 40 (and 40 -> 80)
def trans(a, b):
    ra = {(r["point"], r["seed"]): r["cls"] for r in D[a][1] if r["status"] == 0}
    rb = {(r["point"], r["seed"]): r["cls"] for r in D[b][1] if r["status"] == 0}
    C = Counter((ra[k], rb[k]) for k in ra if k in rb)
    ks = [k for k in CLASSES if k != "enclosure"]
    print(f"\n#### Class at {a} (rows) against class at {b} (columns), all 27 points x 200 seeds, same runs\n")
    print("| " + a + " \\ " + b + " | " + " | ".join(ks) + " | total |"); print("|---|" + "---|" * (len(ks) + 1))
    for x in ks:
        tot = sum(C[(x, y)] for y in ks)
        print(f"| {x} | " + " | ".join(str(C[(x, y)]) for y in ks) + f" | {tot} |")
    same = sum(C[(x, x)] for x in ks); tot = sum(C.values())
    print(f"\nunchanged: {same}/{tot} = {same/tot:.3f}")
trans("20 s", "40 s")
if "80 s" in D: trans("40 s", "80 s")
trans("20 s", "40 s @ 15 cm")

print("\n#### `net` relative to 7.5 cm, per point, 200 seeds (touched runs): median net (cm); share with net >= 7.5; share in [5, 10]\n")
print("| pt | point | " + " | ".join(f"{n}: median / >=7.5 / [5,10]" for n in [s[0] for s in sets]) + " |"); print("|---|---|" + "---|" * len(sets))
for p in sorted(pts):
    cells = []
    for n, _, _ in sets:
        t = [r for r in D[n][1] if r["point"] == p and r["status"] == 0 and r["cls"] != "none"]
        cells.append(f"{q([r['net'] for r in t], .5):.1f} / {frac(t, lambda r: r['net'] >= 7.5):.3f} / {frac(t, lambda r: 5 <= r['net'] <= 10):.3f}")
    print(f"| {p} | {label(pts[p])} | " + " | ".join(cells) + " |")

print("\n#### Pooled over all points, touched runs: histogram of `net` (cm), share per bin\n")
B = [0, 2.5, 5, 7.5, 10, 12.5, 15, 20, 30, 40, 1e9]
hdr = [f"[{B[i]:g},{B[i+1]:g})" if B[i+1] < 1e8 else f">={B[i]:g}" for i in range(len(B) - 1)]
print("| run | " + " | ".join(hdr) + " |"); print("|---|" + "---|" * len(hdr))
for n, _, _ in sets:
    t = [r for r in D[n][1] if r["status"] == 0 and r["cls"] != "none"]
    print(f"| {n} | " + " | ".join(f"{sum(1 for r in t if B[i] <= r['net'] < B[i+1])/len(t):.3f}" for i in range(len(B)-1)) + " |")

print("\n#### Pooled, touched runs: histogram of the carry speed `net / (T - first contact)` (cm/s), share per bin\n")
V = [0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.5, 2.0, 1e9]
hdr = [f"[{V[i]:g},{V[i+1]:g})" if V[i+1] < 1e8 else f">={V[i]:g}" for i in range(len(V) - 1)]
print("| run | " + " | ".join(hdr) + " |"); print("|---|" + "---|" * len(hdr))
for n, _, tt in sets:
    t = [r for r in D[n][1] if r["status"] == 0 and r["cls"] != "none"]
    print(f"| {n} | " + " | ".join(f"{sum(1 for r in t if V[i] <= r['net']/(tt - r['t1']) < V[i+1])/len(t):.3f}" for i in range(len(V)-1)) + " |")

# runs classified pass at 20 s: where is their net at 40 s?
print("\n#### What the 20 s classes do next (same runs): median net at 20 s -> 40 s" + (" -> 80 s" if "80 s" in D else "") + ", and median held fraction\n")
idx = {n: {(r["point"], r["seed"]): r for r in D[n][1] if r["status"] == 0} for n, _, _ in sets}
print("| class at 20 s | runs | median net " + " -> ".join(n for n, _, _ in sets) + " | net p10 / p90 at 20 s | net p10 / p90 at the last | median held " + " -> ".join(n for n, _, _ in sets) + " |"); print("|---|---|---|---|---|---|")
for k in ["push", "pull", "pass", "wrap"]:
    keys = [key for key, r in idx["20 s"].items() if r["cls"] == k and all(key in idx[n] for n, _, _ in sets)]
    last = sets[-1][0]
    print(f"| {k} | {len(keys)} | " + " -> ".join(f"{q([idx[n][x]['net'] for x in keys], .5):.1f}" for n, _, _ in sets) +
          f" | {q([idx['20 s'][x]['net'] for x in keys], .1):.1f} / {q([idx['20 s'][x]['net'] for x in keys], .9):.1f} | {q([idx[last][x]['net'] for x in keys], .1):.1f} / {q([idx[last][x]['net'] for x in keys], .9):.1f} | " +
          " -> ".join(f"{q([idx[n][x]['held'] for x in keys], .5):.2f}" for n, _, _ in sets) + " |")
