import csv, math
from collections import defaultdict, Counter

KEYS = ["linkbot0.n", "linkbot0.alpha_s", "object.0.size", "object.0.mobility", "linkbot0.position.0"]
SHORT = {"linkbot0.n": "N", "linkbot0.alpha_s": "alpha_s", "object.0.size": "d_obj", "object.0.mobility": "mob", "linkbot0.position.0": "x0"}
CLASSES = ["push", "pull", "pass", "wrap", "enclosure", "none"]

def load(d):
    pts = {}
    with open(f"{d}/points.csv") as f:
        for r in csv.DictReader(f):
            pts[int(r["point"])] = {k: float(r[k]) for k in KEYS if k in r}
    runs = []
    with open(f"{d}/runs.csv") as f:
        for r in csv.DictReader(f):
            p = int(r["point"])
            x = dict(pts[p]); x["point"] = p; x["seed"] = int(r["seed_index"]); x["status"] = int(r["status"])
            x["cls"] = r["transport"]
            for k, c in [("along", "object_displacement_cm"), ("net", "object_net_displacement_cm"), ("path", "object_path_cm"), ("held", "object_held_fraction"), ("t1", "object_first_contact_s")]:
                v = r[c]; x[k] = float(v) if v not in ("", "NaN", "nan") else float("nan")
            runs.append(x)
    return pts, runs

def label(pt):
    return ", ".join(f"{SHORT[k]}={pt[k]:g}" for k in KEYS if k in pt)

def q(xs, p):
    xs = sorted(xs)
    if not xs: return float("nan")
    i = (len(xs) - 1) * p; lo = math.floor(i); hi = math.ceil(i)
    return xs[lo] + (xs[hi] - xs[lo]) * (i - lo)

def sel(runs, **kw):
    out = []
    for r in runs:
        if r["status"] != 0: continue
        if all(abs(r[k] - v) < 1e-9 for k, v in kw.items()): out.append(r)
    return out

def jt_z(groups):
    """Jonckheere-Terpstra z for ordered groups of 0/1 (or any) values, tie-corrected; z > 0 = increasing."""
    allv = [v for g in groups for v in g]
    N = len(allv); n = [len(g) for g in groups]
    # JT statistic
    J = 0.0
    for i in range(len(groups)):
        ci = Counter(groups[i])
        for j in range(i + 1, len(groups)):
            cj = Counter(groups[j])
            for a, na in ci.items():
                for b, nb in cj.items():
                    if a < b: J += na * nb
                    elif a == b: J += 0.5 * na * nb
    mean = (N * N - sum(x * x for x in n)) / 4
    t = list(Counter(allv).values())
    v = (N * (N - 1) * (2 * N + 5) - sum(x * (x - 1) * (2 * x + 5) for x in n) - sum(x * (x - 1) * (2 * x + 5) for x in t)) / 72
    v += sum(x * (x - 1) * (x - 2) for x in n) * sum(x * (x - 1) * (x - 2) for x in t) / (36 * N * (N - 1) * (N - 2))
    v += sum(x * (x - 1) for x in n) * sum(x * (x - 1) for x in t) / (8 * N * (N - 1))
    return (J - mean) / math.sqrt(v) if v > 0 else float("nan")

def frac(rs, f):
    return sum(1 for r in rs if f(r)) / len(rs) if rs else float("nan")
