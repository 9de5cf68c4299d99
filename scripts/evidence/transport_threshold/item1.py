import os, sys; sys.path.insert(0, os.path.dirname(os.path.abspath(__file__))); TT = os.environ.get("TT", "scratch/transport-threshold")
from common import *
BINS = [0, 2.5, 5, 7.5, 10, 12.5, 15, 20, 1e9]
def table(d, name):
    pts, runs = load(d)
    print(f"\n#### `{name}` (carry 7.5 cm)\n")
    print("| pt | point | ok | touched | net p10 / p25 / p50 / p75 / p90 (cm) | along p10 / p50 / p90 (cm) | net in [5,10]: all | held runs (>= 0.8): n, in [5,10] | non-held: n, in [5,10] | push / pull / pass / wrap / none |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for p in sorted(pts):
        rs = [r for r in runs if r["point"] == p and r["status"] == 0]
        t = [r for r in rs if r["cls"] != "none"]
        net = [r["net"] for r in t]; al = [r["along"] for r in t]
        band = lambda r: 5 <= r["net"] <= 10
        h = [r for r in t if r["held"] >= 0.8]; nh = [r for r in t if r["held"] < 0.8]
        c = Counter(r["cls"] for r in rs)
        print(f"| {p} | {label(pts[p])} | {len(rs)} | {len(t)} | " + " / ".join(f"{q(net,x):.1f}" for x in (.1,.25,.5,.75,.9)) +
              " | " + " / ".join(f"{q(al,x):.1f}" for x in (.1,.5,.9)) + f" | {frac(t,band):.3f} | {len(h)}, {frac(h,band):.3f} | {len(nh)}, {frac(nh,band):.3f} | " +
              " / ".join(str(c[k]) for k in ["push","pull","pass","wrap","none"]) + " |")
    print(f"\nHistogram of `net` over touched runs (share of the point's touched runs per bin, cm):\n")
    hdr = ["[0,2.5)","[2.5,5)","[5,7.5)","[7.5,10)","[10,12.5)","[12.5,15)","[15,20)",">=20"]
    print("| pt | point | " + " | ".join(hdr) + " |"); print("|---|---|" + "---|" * len(hdr))
    for p in sorted(pts):
        t = [r for r in runs if r["point"] == p and r["status"] == 0 and r["cls"] != "none"]
        cnt = [sum(1 for r in t if BINS[i] <= r["net"] < BINS[i+1]) for i in range(len(BINS)-1)]
        print(f"| {p} | {label(pts[p])} | " + " | ".join(f"{x/len(t):.3f}" for x in cnt) + " |")
for name in sys.argv[1:]:
    table(f"{TT}/an/{name}-c7.5", name)
