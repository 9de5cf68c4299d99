import os, sys; sys.path.insert(0, os.path.dirname(os.path.abspath(__file__))); TT = os.environ.get("TT", "scratch/transport-threshold")
from common import *
pts, runs = load(f"{TT}/an/transport-c7.5")
for p in [10, 11, 13, 14, 15, 19, 22, 24, 4, 5]:
    t = [r for r in runs if r["point"] == p and r["status"] == 0 and r["cls"] != "none"]
    print(f"\npt {p} {label(pts[p])}")
    h = Counter(min(int(r["net"] * 2), 60) for r in t)
    line = ""
    for b in range(0, 41):
        line += f"{b/2:4.1f}:{h[b]:3d} "
        if b % 10 == 9: print(line); line = ""
    print(line, "  >=20.5:", sum(v for k, v in h.items() if k > 40))
    # contact time in s
    for k in ["push", "pass", "wrap", "pull"]:
        g = [r for r in t if r["cls"] == k]
        if len(g) < 5: continue
        ct = [r["held"] * (20 - r["t1"]) for r in g]
        ar = [r["along"] / r["net"] for r in g if r["net"] > 0]
        print(f"  {k:5s} n={len(g):4d} net p10/50/90 {q([r['net'] for r in g],.1):5.1f} {q([r['net'] for r in g],.5):5.1f} {q([r['net'] for r in g],.9):5.1f}  contact s p10/50/90 {q(ct,.1):5.1f} {q(ct,.5):5.1f} {q(ct,.9):5.1f}  along/net p50 {q(ar,.5):+.2f}  held p50 {q([r['held'] for r in g],.5):.2f}")
