import os, sys; sys.path.insert(0, os.path.dirname(os.path.abspath(__file__))); TT = os.environ.get("TT", "scratch/transport-threshold")
from common import *
TH = ["5", "7.5", "10"]
A = f"{TT}/an"
data = {(d, c): load(f"{A}/{d}-c{c}") for d in ["transport", "transport-size", "transport-heavy", "transport-size-heavy", "transport-mobility", "transport-offset"] for c in TH}

def ptable(d):
    pts = data[(d, "7.5")][0]
    print(f"\n#### `{d}`: P(push) / P(pull) / P(pass) / P(wrap) at carry 5 | 7.5 | 10 cm\n")
    print("| pt | point | carry 5 | carry 7.5 | carry 10 |"); print("|---|---|---|---|---|")
    for p in sorted(pts):
        cells = []
        for c in TH:
            rs = [r for r in data[(d, c)][1] if r["point"] == p and r["status"] == 0]
            cells.append(" / ".join(f"{frac(rs, lambda r, k=k: r['cls'] == k):.3f}" for k in ["push", "pull", "pass", "wrap"]))
        print(f"| {p} | {label(pts[p])} | " + " | ".join(cells) + " |")

def P(rs, ev): return frac(rs, ev)
is_ = lambda *ks: (lambda r: r["cls"] in ks)

def trend(d, c, select, along, ev):
    rs = sel(data[(d, c)][1], **select)
    levels = sorted(set(r[along] for r in rs))
    groups = [[1 if ev(r) else 0 for r in rs if r[along] == L] for L in levels]
    return jt_z(groups), [(L, sum(g) / len(g)) for L, g in zip(levels, groups)]

claims = []
def prob(cid, d, select, ev, thr, cmp, combine=None, among=None, by=None):
    claims.append(("prob", cid, d, select, ev, thr, cmp, combine, among, by))
def tr(cid, d, select, along, ev, direction, monotone=None):
    claims.append(("trend", cid, d, select, along, ev, direction, monotone))
def order(cid, d, sa, sb, ev):
    claims.append(("order", cid, d, sa, sb, ev))

N, S, AL, M, X0 = "linkbot0.n", "object.0.size", "linkbot0.alpha_s", "object.0.mobility", "linkbot0.position.0"
prob("transport-short-large-push", "transport", {N: 5, S: 6}, is_("push"), 0.5, ">")
tr("transport-push-falls-with-n", "transport", {S: 4}, N, is_("push"), -1)
tr("transport-pass-rises-with-n", "transport", {S: 4}, N, is_("pass"), +1)
tr("transport-pull-falls-with-size", "transport", {}, S, is_("pull"), -1)
tr("transport-push-rises-with-size", "transport", {N: 5}, S, is_("push"), +1)
prob("transport-wrap-intermediate", "transport", {S: 4}, is_("wrap"), 0.5, ">", combine="any")
tr("transport-carrying-rises-with-alpha-s", "transport", {S: 4}, AL, is_("push", "pull"), +1)
tr("transport-avoidance-falls-with-alpha-s", "transport", {S: 4}, AL, is_("pass"), -1)
order("transport-small-objects-pulled", "transport-size", {S: 1.5}, {S: 15}, is_("pull"))
tr("transport-push-falls-with-n-monotone", "transport", {S: 4}, N, is_("push"), -1, monotone=(0.05, 0.1))
tr("transport-pass-rises-with-n-monotone", "transport", {S: 4}, N, is_("pass"), +1, monotone=(0.05, 0.1))
prob("transport-wrap-stasis", "transport", {S: 4}, lambda r: r["net"] < 4.0, 0.9, ">", combine="any", among=is_("wrap"))
tr("transport-push-falls-with-n-heavy-disc", "transport-mobility", {M: 0.05}, N, is_("push"), -1)
tr("transport-pass-rises-with-n-heavy-disc", "transport-mobility", {M: 0.05}, N, is_("pass"), +1)
tr("transport-push-falls-with-n-offset", "transport-offset", {S: 4}, N, is_("push"), -1)
tr("transport-pass-rises-with-n-offset", "transport-offset", {S: 4}, N, is_("pass"), +1)
prob("transport-short-large-push-offset", "transport-offset", {N: 5, S: 6}, is_("push"), 0.5, ">")
order("transport-small-objects-pulled-offset", "transport-offset", {S: 2}, {S: 6}, is_("pull"))
prob("transport-short-large-push-heavy-disc", "transport-heavy", {N: 5, S: 6}, is_("push"), 0.5, ">")
order("transport-small-objects-pulled-heavy-disc", "transport-size-heavy", {S: 1.5}, {S: 15}, is_("pull"))

def evaluate(cl, c):
    kind = cl[0]
    if kind == "prob":
        _, cid, d, select, ev, thr, cmp, combine, among, by = cl
        rs = sel(data[(d, c)][1], **select)
        if among: rs = [r for r in rs if among(r)]
        if combine == "any":
            best = None
            for p in sorted(set(r["point"] for r in rs)):
                g = [r for r in rs if r["point"] == p]
                v = P(g, ev)
                if best is None or v > best[0]: best = (v, p, len(g))
            v, p, n = best
            return v, v > thr, f"{v:.3f} (pt {p}, n={n})"
        v = P(rs, ev)
        return v, v > thr, f"{v:.3f} (n={len(rs)})"
    if kind == "trend":
        _, cid, d, select, along, ev, direction, mono = cl
        z, lv = trend(d, c, select, along, ev)
        ok = (z * direction > 0)
        s = f"z={z:+.1f}; " + ", ".join(f"{L:g}: {v:.3f}" for L, v in lv)
        if mono:
            stepm, eff = mono
            steps = [lv[i + 1][1] - lv[i][1] for i in range(len(lv) - 1)]
            ok = all(st * direction >= -stepm for st in steps) and (lv[-1][1] - lv[0][1]) * direction > eff
            s = ", ".join(f"{L:g}: {v:.3f}" for L, v in lv) + f"; first->last {lv[-1][1]-lv[0][1]:+.3f}"
        return z, ok, s
    if kind == "order":
        _, cid, d, sa, sb, ev = cl
        a = sel(data[(d, c)][1], **sa); b = sel(data[(d, c)][1], **sb)
        v = P(a, ev) - P(b, ev)
        return v, v > 0, f"{P(a,ev):.4f} - {P(b,ev):.4f} = {v:+.4f}"

def claims_table():
    print("\n| claim | test | carry 5 | carry 7.5 | carry 10 | point estimate on the claim's side? (5 / 7.5 / 10) |")
    print("|---|---|---|---|---|---|")
    for cl in claims:
        res = [evaluate(cl, c) for c in TH]
        kind = cl[0]
        if kind == "prob": test = f"P {cl[6]} {cl[5]}" + (" some point" if cl[7] else "") + (" (among wrap)" if cl[8] else "")
        elif kind == "trend": test = ("monotone " if cl[7] else "Jonckheere ") + ("falls" if cl[6] < 0 else "rises") + f" along {SHORT[cl[4]]}"
        else: test = "a - b > 0"
        flag = " / ".join("yes" if r[1] else "no" for r in res)
        if len(set(r[1] for r in res)) > 1: flag += " **(changes)**"
        print(f"| `{cl[1]}` | {test} | " + " | ".join(r[2] for r in res) + f" | {flag} |")

if __name__ == "__main__":
    for d in ["transport", "transport-size", "transport-heavy", "transport-size-heavy", "transport-mobility", "transport-offset"]:
        ptable(d)
    claims_table()
