"""Windowed MSD: linkbots-analysis (Rust, FFT, rayon) against freud.msd.MSD(mode="window").

Same data, same session: 1000 tracks x 20000 frames of an active Brownian particle (v0 = 8 cm/s,
D_t = 0.02 cm^2/s, D_r = 2 rad^2/s, frame interval 0.01 s, numpy seed 1), generated here.
Reports each tool's wall time (median of REPEATS, none discarded; freud's `compute` and the Rust
call alone, no file I/O), the largest relative difference between the two curves over lags >= 1,
and both against the direct f64 sum at a few lags (to say which one is off where they differ).

    cargo build --release -p linkbots-analysis --example msd_bench
    python3 -m venv /tmp/freudenv && /tmp/freudenv/bin/pip install freud-analysis numpy
    /tmp/freudenv/bin/python benches/freud/msd_bench.py [--tracks 1000 --frames 20000 --repeats 3]
"""

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np


def abp_tracks(tracks, frames, dt=0.01, v0=8.0, d_t=0.02, d_r=2.0, seed=1):
    rng = np.random.default_rng(seed)
    phi = rng.uniform(0, 2 * np.pi, size=(tracks, 1)) + np.cumsum(
        np.sqrt(2 * d_r * dt) * rng.standard_normal((tracks, frames)), axis=1
    )
    step = v0 * dt * np.stack([np.cos(phi), np.sin(phi)], axis=-1)
    step += np.sqrt(2 * d_t * dt) * rng.standard_normal((tracks, frames, 2))
    pos = np.cumsum(step, axis=1)
    pos[:, 0, :] = 0.0
    return pos  # (tracks, frames, 2), cm


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tracks", type=int, default=1000)
    ap.add_argument("--frames", type=int, default=20000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--bin", default="target/release/examples/msd_bench")
    a = ap.parse_args()

    import freud

    pos = abp_tracks(a.tracks, a.frames)
    with tempfile.TemporaryDirectory() as d:
        inp, out = os.path.join(d, "in.f64"), os.path.join(d, "out.f64")
        np.ascontiguousarray(pos, dtype="<f8").tofile(inp)
        r = subprocess.run(
            [a.bin, inp, str(a.tracks), str(a.frames), out, str(a.repeats)],
            check=True, capture_output=True, text=True,
        )
        rust = json.loads(r.stdout)
        rust_msd = np.fromfile(out, dtype="<f8")

    # freud wants (frames, particles, 3); no box: positions are already unwrapped.
    p3 = np.zeros((a.frames, a.tracks, 3))
    p3[:, :, :2] = pos.transpose(1, 0, 2)
    times = []
    for _ in range(a.repeats):
        m = freud.msd.MSD(mode="window")
        t = time.perf_counter()
        m.compute(p3)
        times.append(time.perf_counter() - t)
    freud_msd = np.asarray(m.msd)

    lag = np.arange(1, a.frames)
    rel = np.abs(rust_msd[lag] - freud_msd[lag]) / np.abs(freud_msd[lag])
    k = int(np.argmax(rel))
    # Which one is right where they differ: the O(T) direct f64 sum at a few lags.
    check = {}
    for L in (1, 10, 100, 1000, a.frames // 2):
        dd = pos[:, L:, :] - pos[:, :-L, :]
        direct = float((dd ** 2).sum(-1).mean())
        check[str(L)] = {
            "rust_rel_err": float(abs(rust_msd[L] - direct) / direct),
            "freud_rel_err": float(abs(freud_msd[L] - direct) / direct),
        }
    print(json.dumps({
        "machine": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(),
        "tracks": a.tracks, "frames": a.frames,
        "freud_version": freud.__version__, "numpy": np.__version__, "python": sys.version.split()[0],
        "rust_threads": rust["threads"], "rust_times_s": rust["times_s"], "rust_median_s": rust["median_s"],
        "freud_times_s": times, "freud_median_s": sorted(times)[len(times) // 2],
        "max_rel_diff": float(rel[k]), "at_lag_frames": int(lag[k]),
        "median_rel_diff": float(np.median(rel)),
        "vs_direct_f64": check,
    }, indent=1))


if __name__ == "__main__":
    main()
