import os, sys; sys.path.insert(0, os.path.dirname(os.path.abspath(__file__))); TT = os.environ.get("TT", "scratch/transport-threshold")
from common import *
A = f"{TT}/an"
S = [("20 s", "runs20-c7.5"), ("40 s", "runs40-c7.5"), ("80 s", "runs80-c7.5")]
idx = {n: {(r["point"], r["seed"]): r for r in load(f"{A}/{d}")[1] if r["status"] == 0} for n, d in S}
print("| 20 s class, held at 20 s | runs | net p10 / p50 / p90 at 20 s | at 40 s | at 80 s | contact time (s) p50 at 20 / 40 / 80 s |")
print("|---|---|---|---|---|---|")
for k in ["push", "pull", "pass", "wrap"]:
    for hn, f in [("held >= 0.8", lambda r: r["held"] >= 0.8), ("held < 0.8", lambda r: r["held"] < 0.8)]:
        keys = [x for x, r in idx["20 s"].items() if r["cls"] == k and f(r)]
        if not keys: continue
        cells = [" / ".join(f"{q([idx[n][x]['net'] for x in keys], p):.1f}" for p in (.1, .5, .9)) for n, _ in S]
        ct = " / ".join(f"{q([idx[n][x]['held'] * (T - idx[n][x]['t1']) for x in keys], .5):.1f}" for (n, _), T in zip(S, (20, 40, 80)))
        print(f"| {k}, {hn} | {len(keys)} | " + " | ".join(cells) + f" | {ct} |")
