import os, sys; sys.path.insert(0, os.path.dirname(os.path.abspath(__file__))); TT = os.environ.get("TT", "scratch/transport-threshold")
from common import *
pts, runs = load(f"{TT}/an/transport-c7.5")
t = [r for r in runs if r["status"] == 0 and r["cls"] != "none"]
# pooled fine histogram of net, 2.5 cm bins up to 80, split held / non-held
print("net bin | held>=0.8 | held<0.8")
for b in range(0, 80, 5):
    h = sum(1 for r in t if b <= r["net"] < b + 5 and r["held"] >= 0.8); nh = sum(1 for r in t if b <= r["net"] < b + 5 and r["held"] < 0.8)
    print(f"[{b},{b+5}) {h:5d} {nh:5d}")
print(">=80", sum(1 for r in t if r["net"] >= 80))
# held fraction histogram
print("held bins:", [sum(1 for r in t if i/10 <= r["held"] < (i+1)/10 + (1e-9 if i == 9 else 0)) for i in range(10)])
# pushes split
for k in ["push", "pull"]:
    g = [r for r in t if r["cls"] == k]
    h = [r for r in g if r["held"] >= 0.8]; nh = [r for r in g if r["held"] < 0.8]
    print(k, len(g), "held", len(h), "net p10/50/90", [round(q([r['net'] for r in h], x), 1) for x in (.1, .5, .9)], "non-held", len(nh), [round(q([r['net'] for r in nh], x), 1) for x in (.1, .5, .9)])
    # contact speed
    for nm, gg in [("held", h), ("nonheld", nh)]:
        v = [r["net"] / max(r["held"] * (20 - r["t1"]), 0.02) for r in gg]
        print("   ", nm, "net per s of contact p10/50/90", [round(q(v, x), 2) for x in (.1, .5, .9)])
g = [r for r in t if r["cls"] == "pass"]
v = [r["net"] / max(r["held"] * (20 - r["t1"]), 0.02) for r in g]
print("pass net per s of contact p10/50/90", [round(q(v, x), 2) for x in (.1, .5, .9)], "contact s", [round(q([r["held"] * (20 - r["t1"]) for r in g], x), 1) for x in (.1, .5, .9)])
print()
nh = [r for r in t if r["held"] < 0.8]
print("non-held net per s of contact histogram (0.25 cm/s bins):", [sum(1 for r in nh if i/4 <= r["net"] / max(r["held"] * (20 - r["t1"]), 0.02) < (i+1)/4) for i in range(20)])
print("non-held net histogram (1 cm bins 0..30):", [sum(1 for r in nh if i <= r["net"] < i+1) for i in range(30)])
hd = [r for r in t if r["held"] >= 0.8]
print("held net histogram (2.5 cm bins 0..80):", [sum(1 for r in hd if 2.5*i <= r["net"] < 2.5*(i+1)) for i in range(32)])
print("held path/net histogram (log2 bins):", [sum(1 for r in hd if 2**i <= r["path"]/max(r["net"],1e-9) < 2**(i+1)) for i in range(0, 8)])
# consequence only: sustained carry (held, not looping, net >= 7.5)
for nm, s in [("N=5,d=6", {"linkbot0.n": 5, "object.0.size": 6}), ("d=4 N=5", {"linkbot0.n": 5, "object.0.size": 4}), ("d=4 N=7", {"linkbot0.n": 7, "object.0.size": 4}), ("d=4 N=11", {"linkbot0.n": 11, "object.0.size": 4})]:
    rs = sel(runs, **s)
    print(nm, "P(push)", round(frac(rs, lambda r: r["cls"] == "push"), 3), "P(push & held)", round(frac(rs, lambda r: r["cls"] == "push" and r["held"] >= 0.8), 3), "P(push & not held)", round(frac(rs, lambda r: r["cls"] == "push" and r["held"] < 0.8), 3), "P(pass or non-held push)", round(frac(rs, lambda r: r["cls"] == "pass" or (r["cls"] == "push" and r["held"] < 0.8)), 3))
