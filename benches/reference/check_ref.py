"""Cross-checks of the NumPy reference (linkbots_ref.py) against theory and the Rust engine.

  1. unit checks: the clamp_heading cases of crest.rs's tests, the neutral V angle 2 alpha_c,
     and the engine's step-0 frame of n7-wall (deterministic) against the reference's;
  2. deterministic trajectory: n7-wall without noise from a jittered start (the engine's step-0
     frame), 2 s, reference vs engine frame by frame;
  3. free bot: MSD at several lags vs the active Brownian formula
     4 D_t t + 2 v0^2/D_r^2 (D_r t + exp(-D_r t) - 1), reference and engine;
  4. n7-wall: centre-bot speed along the wall, mean link length and more, reference vs engine.

Usage:  python3 benches/reference/check_ref.py [--replicas-free 256] [--replicas-wall 32]
        [--no-rust]
The engine is run as `target/release/linkbots simulate SCENE --seed S --replica R --out X.h5`
(one process per replica) on the scene files next to this script; h5py reads the output.
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import linkbots_ref as ref  # noqa: E402

LINKBOTS = os.path.join(ROOT, "target", "release", "linkbots")


# ------------------------------------------------------------------------------------ helpers


def msd_theory(t, v0=8.0, d_t=0.02, d_r=2.0):
    return 4 * d_t * t + 2 * v0**2 / d_r**2 * (d_r * t + np.exp(-d_r * t) - 1)


def msd(x, y, lag):
    """Time-and-ensemble averaged MSD at `lag` frames; x, y: (frames, R). Returns mean, SE
    (SE across replicas, whose time averages are independent)."""
    dx = x[lag:] - x[:-lag]
    dy = y[lag:] - y[:-lag]
    per_rep = (dx * dx + dy * dy).mean(axis=0)
    return per_rep.mean(), per_rep.std(ddof=1) / math.sqrt(len(per_rep))


def mean_se(v):
    v = np.asarray(v, float)
    return v.mean(), v.std(ddof=1) / math.sqrt(len(v))


def rust_runs(scene_file, seed, replicas, tmp):
    """Runs the engine once per replica; returns (t, x, y, phi) shaped (frames, R, N)."""
    import h5py

    xs, ys, ps, t = [], [], [], None
    for r in range(replicas):
        out = os.path.join(tmp, f"run{r}.h5")
        subprocess.run(
            [LINKBOTS, "simulate", scene_file, "--seed", str(seed), "--replica", str(r),
             "--out", out],
            check=True, stdout=subprocess.DEVNULL,
        )
        with h5py.File(out, "r") as f:
            assert f.attrs["status"] in (b"ok", "ok", "complete", b"complete"), f.attrs["status"]
            pos = f["particles/linkbot0/position/value"][:]  # frames x n x 2
            phi = f["particles/linkbot0/heading/value"][:]
            t = f["particles/linkbot0/position/time"][:]
        os.remove(out)
        xs.append(pos[..., 0])
        ys.append(pos[..., 1])
        ps.append(phi)
    return t, np.stack(xs, 1), np.stack(ys, 1), np.stack(ps, 1)


def compare(name, a, b):
    (ma, sa), (mb, sb) = a, b
    z = (ma - mb) / math.hypot(sa, sb) if (sa or sb) else float("nan")
    print(f"  {name:38s} numpy {ma:10.4f} +- {sa:7.4f}   rust {mb:10.4f} +- {sb:7.4f}   z = {z:+.2f}")
    return z


# ---------------------------------------------------------------------------------- 1. units


def unit_checks():
    print("1. unit checks")
    P = math.pi
    one = lambda phi, c, w: float(ref.clamp_one(np.array(phi), c, w))  # noqa: E731
    two = lambda phi, ca, wa, cb, wb: float(  # noqa: E731
        ref.clamp_two(np.array([phi]), ca, np.array(wa), cb, np.array(wb))[0]
    )
    # the cases of crest.rs tests clamp_single_window / clamp_intersection_and_empty_fallback
    assert one(0.1, 0.0, 0.4) == 0.1
    assert abs(one(0.5, 0.0, 0.4) - 0.2) < 1e-15
    assert abs(one(-0.9, 0.0, 0.4) + 0.2) < 1e-15
    assert abs(one(P - 0.5, 0.0, 0.4) - (P - 0.2)) < 1e-12
    assert one(1.3, 0.0, P) == 1.3
    assert abs(two(0.4, 0.0, 0.4, 0.3, 0.4) - 0.2) < 1e-15
    assert abs(two(-0.4, 0.0, 0.4, 0.3, 0.4) - 0.1) < 1e-15
    assert abs(two(-1.0, 0.0, 0.4, 0.6, 0.4) - 0.3) < 1e-12
    touch = two(1.0, 0.0, 0.4, 0.4, 0.4)
    gap = two(1.0, 0.0, 0.4, 0.4 + 1e-9, 0.4)
    assert abs(touch - 0.2) < 1e-9 and abs(touch - gap) < 1e-9
    assert abs(two(0.4, 0.0, 0.4, 0.3 + P, 0.4) - 0.2) < 1e-12
    assert abs(two(0.9, 0.0, P, 0.5, 0.4) - 0.7) < 1e-12
    # neutral V angle = 2 alpha_c, side links at alpha_s from the backward heading
    ch = ref.Chain()
    pos = ref.neutral_positions(ch, 1.5)
    a, b = pos[2] - pos[3], pos[4] - pos[3]
    v = math.atan2(abs(a[0] * b[1] - a[1] * b[0]), a @ b)
    assert abs(v - 2 * ref.alpha_c(ch, 1.5)) < 1e-12
    side = pos[1] - pos[2]
    assert abs(math.acos(-side[1] / 1.6) - math.radians(15)) < 1e-9
    print(f"  clamp cases of crest.rs ok; neutral V angle {math.degrees(v):.3f} deg = 2 alpha_c ok")


# -------------------------------------------------------------------- 2. deterministic check


def deterministic_check(tmp):
    print("2. deterministic: n7-wall without noise from the engine's jittered step-0 frame, 2 s")
    # the literal (unjittered) n7-wall start: positions and clamped headings
    _, xr, yr, pr = rust_runs(os.path.join(HERE, "n7-wall.toml"), 1, 1, tmp)
    st0 = ref.initial_state(ref.Model(ref.standard_scene("n7-wall")), 1)
    d0 = max(np.abs(st0.x - xr[0]).max(), np.abs(st0.y - yr[0]).max(), np.abs(st0.phi - pr[0]).max())
    print(f"  n7-wall step-0 frame (neutral V, crest-clamped headings): max deviation {d0:.1e}")
    assert d0 < 1e-12
    worst = 0.0
    for seed in (1, 2, 3):
        t, xr, yr, pr = rust_runs(os.path.join(HERE, "n7-wall-nonoise.toml"), seed, 1, tmp)
        scene = ref.standard_scene("n7-wall")
        scene.physics = dict(d_t=0.0, d_r=0.0)
        m = ref.Model(scene)
        st = ref.State(xr[0].copy(), yr[0].copy(), pr[0].copy())
        rng = np.random.default_rng(0)
        dev = []
        for k in range(1, 2001):
            ref.step(m, st, rng)
            if k % 10 == 0:
                f = k // 10
                dev.append(max(np.abs(st.x - xr[f]).max(), np.abs(st.y - yr[f]).max()))
        dev = np.array(dev)
        worst = max(worst, dev.max())
        print(f"  seed {seed}: max |r_numpy - r_rust| at 0.1 s {dev[9]:.2e}, 1 s {dev[99]:.2e}, "
              f"2 s {dev[-1]:.2e} cm; centre bot moved {xr[-1, 0, 3] - xr[0, 0, 3]:+.2f} cm")
    return worst


# ------------------------------------------------------------------------------ 3. free bot


def free_bot(replicas, seed, tmp, rust):
    print(f"3. free bot: MSD, {replicas} replicas x 10 s, record every 10 steps")
    t0 = time.time()
    t, x, y, _ = ref.run("free-bot", 10_000, replicas, seed)
    print(f"  numpy run {time.time() - t0:.1f} s")
    data = {"numpy": (x[:, :, 0], y[:, :, 0])}
    if rust:
        t0 = time.time()
        _, xr, yr, _ = rust_runs(os.path.join(HERE, "free-bot.toml"), seed, replicas, tmp)
        print(f"  rust runs {time.time() - t0:.1f} s")
        data["rust"] = (xr[:, :, 0], yr[:, :, 0])
    zs = []
    print(f"  {'lag (s)':>8s} {'theory':>10s}" + "".join(f" {k:>22s}" for k in data))
    for lag in (1, 10, 50, 100, 200, 500):
        tau = lag * 0.01
        th = msd_theory(tau)
        line = f"  {tau:8.2f} {th:10.4f}"
        for k, (xx, yy) in data.items():
            mu, se = msd(xx, yy, lag)
            z = (mu - th) / se
            zs.append((k, tau, z))
            line += f"  {mu:9.4f} +-{se:6.4f} ({z:+.1f})"
        print(line)
    # mean speed along the heading over one frame: v0 (1 - e^{-D_r tau})/(D_r tau), ~8 cm/s
    print("  (z = (MSD - theory) / SE in brackets)")
    return zs


# ------------------------------------------------------------------------------- 4. n7-wall


def wall_stats(t, x, y, t0=1.0):
    """Per-replica statistics of n7-wall; x, y: (frames, R, N)."""
    c = x.shape[2] // 2
    k0 = int(round(t0 / (t[1] - t[0])))
    T = t[-1] - t[k0]
    xc, yc = x[:, :, c], y[:, :, c]
    links = np.hypot(np.diff(x, axis=2), np.diff(y, axis=2))  # (frames, R, N-1)
    ax, ay = x[:, :, c - 1] - xc, y[:, :, c - 1] - yc
    bx, by = x[:, :, c + 1] - xc, y[:, :, c + 1] - yc
    vang = np.degrees(np.arctan2(np.abs(ax * by - ay * bx), ax * bx + ay * by))
    return {
        f"|x_c(T) - x_c({t0:g})| / T  (cm/s)": np.abs(xc[-1] - xc[k0]) / T,
        f"(x_c(T) - x_c({t0:g})) / T signed": (xc[-1] - xc[k0]) / T,
        "moving left (fraction)": (xc[-1] < xc[k0]).astype(float),
        "mean link length (cm)": links[k0:].mean(axis=(0, 2)),
        "max link length (cm)": links[k0:].max(axis=(0, 2)),
        "mean centre-bot y (cm)": yc[k0:].mean(0),
        "mean V angle (deg)": vang[k0:].mean(0),
        "mean min bot y (cm)": y[k0:].min(axis=2).mean(0),
    }


def n7_wall(replicas, seed, tmp, rust, duration=5.0):
    print(f"4. n7-wall: {replicas} replicas x {duration:g} s, statistics over t >= 1 s, "
          "SE across replicas")
    steps = int(round(duration / 1e-3))
    t0 = time.time()
    t, x, y, _ = ref.run("n7-wall", steps, replicas, seed)
    print(f"  numpy run {time.time() - t0:.1f} s")
    sn = wall_stats(t, x, y)
    zs = []
    if rust:
        t0 = time.time()
        tr, xr, yr, _ = rust_runs(os.path.join(HERE, "n7-wall.toml"), seed, replicas, tmp)
        print(f"  rust runs {time.time() - t0:.1f} s")
        sr = wall_stats(tr, xr, yr)
        for k in sn:
            zs.append((k, compare(k, mean_se(sn[k]), mean_se(sr[k]))))
    else:
        for k, v in sn.items():
            print(f"  {k:38s} numpy {mean_se(v)[0]:10.4f} +- {mean_se(v)[1]:7.4f}")
    return zs


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--replicas-free", type=int, default=256)
    ap.add_argument("--replicas-wall", type=int, default=32)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--no-rust", action="store_true")
    args = ap.parse_args()
    rust = not args.no_rust and os.path.exists(LINKBOTS)
    if not rust:
        print(f"(engine not used: {LINKBOTS} missing or --no-rust)")
    unit_checks()
    with tempfile.TemporaryDirectory() as tmp:
        if rust:
            deterministic_check(tmp)
        free_bot(args.replicas_free, args.seed, tmp, rust)
        n7_wall(args.replicas_wall, args.seed, tmp, rust)


if __name__ == "__main__":
    main()
