import os, sys; sys.path.insert(0, os.path.dirname(os.path.abspath(__file__))); TT = os.environ.get("TT", "scratch/transport-threshold")
from common import *
print("| table | pt | point | touched | [4.5,6.5) | [6.5,8.5) | [8.5,10.5) | dip at 7.5? | smoothed-density minimum in [3, 25] cm between two peaks (cm, depth) |")
print("|---|---|---|---|---|---|---|---|---|")
for d in ["transport", "transport-size", "transport-heavy", "transport-size-heavy"]:
    pts, runs = load(f"{TT}/an/{d}-c7.5")
    for p in sorted(pts):
        t = [r for r in runs if r["point"] == p and r["status"] == 0 and r["cls"] != "none"]
        a = sum(1 for r in t if 4.5 <= r["net"] < 6.5); b = sum(1 for r in t if 6.5 <= r["net"] < 8.5); c = sum(1 for r in t if 8.5 <= r["net"] < 10.5)
        dip = "yes" if b < a and b < c else "no"
        h = [sum(1 for r in t if i <= r["net"] < i + 1) for i in range(0, 90)]
        s = [sum(h[max(0, i-1):i+2]) / len(h[max(0, i-1):i+2]) for i in range(len(h))]
        best = None
        for i in range(3, 26):
            L = max(s[:i]); R = max(s[i+1:])
            depth = s[i] / min(L, R) if min(L, R) > 0 else 1
            if min(L, R) >= 0.02 * len(t) and (best is None or depth < best[1]): best = (i + 0.5, depth)
        bs = f"{best[0]:.1f} ({best[1]:.2f})" if best and best[1] < 0.5 else "none (no minimum below half the smaller peak)"
        print(f"| {d} | {p} | {label(pts[p])} | {len(t)} | {a} | {b} | {c} | {dip} | {bs} |")
