"""Single-thread throughput of the NumPy reference, in the format of `linkbots bench`.

Prints one line per (scene, R):  <name> <number> bot-steps/s  (numpy R=<R>, median of 5, ...)
bot-steps = bots x replicas x steps; each repeat times `step()` only (no recording), after one
warm-up repeat; the number is the median of 5 repeats.

Usage:  python3 benches/reference/bench_ref.py [--scene n7-wall|free-bot] [--replicas 1 8]
        [--seconds 0.5]
"""

import os

# Single thread: set before numpy is imported. OPENBLAS_CORETYPE (if set) is left alone.
os.environ["OMP_NUM_THREADS"] = "1"
os.environ["OPENBLAS_NUM_THREADS"] = "1"
os.environ["MKL_NUM_THREADS"] = "1"

import argparse  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import linkbots_ref as ref  # noqa: E402


def time_steps(m, replicas, steps, seed):
    st = ref.initial_state(m, replicas)
    rng = np.random.default_rng(seed)
    t0 = time.perf_counter()
    for _ in range(steps):
        ref.step(m, st, rng)
    secs = time.perf_counter() - t0
    assert np.isfinite(st.x).all() and np.isfinite(st.phi).all()
    return secs


def bench(name, replicas, seconds, repeats=5):
    m = ref.Model(ref.standard_scene(name))
    # Size a repeat to take about `seconds`, from a short calibration run.
    probe = 200
    per_step = time_steps(m, replicas, probe, 0) / probe
    steps = max(200, int(seconds / per_step))
    time_steps(m, replicas, steps, 0)  # warm-up
    secs = [time_steps(m, replicas, steps, k + 1) for k in range(repeats)]
    med = statistics.median(secs)
    rate = m.nbots * replicas * steps / med
    spread = (max(secs) - min(secs)) / med
    print(
        f"{name} {rate:.4e} bot-steps/s  (numpy R={replicas}, 1 thread, median of {repeats} x "
        f"{steps} steps, {med:.3f} s each, spread {100 * spread:.0f} %)",
        flush=True,
    )
    return rate


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", choices=["n7-wall", "free-bot"], action="append")
    ap.add_argument("--replicas", type=int, nargs="+", default=[1, 8])
    ap.add_argument("--seconds", type=float, default=0.5, help="target length of one repeat")
    args = ap.parse_args()
    print(f"# numpy {np.__version__}, python {sys.version.split()[0]}", flush=True)
    for name in args.scene or ["free-bot", "n7-wall"]:
        for r in args.replicas:
            bench(name, r, args.seconds)


if __name__ == "__main__":
    main()
