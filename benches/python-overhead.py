"""What the Python bindings cost against the CLI (issue 30): a 1000-seed ensemble (one point of
the wall scene, N = 7, 60 s per run as in the gait phase diagram), `ensemble run` by the binary
against `linkbots.ensemble` in this interpreter, and one `simulate` of a 60 s run written to a
file, alternated REPEATS times on fresh output directories. Prints the medians of the wall time
(what a user waits, the binary's start included) and of the runner's own time (the CLI's
"in X s", the summary's `seconds`), their ratios, and `import linkbots`'s time.

    python benches/python-overhead.py [REPEATS]   # from the repository root, wheel installed,
                                                  # LINKBOTS_BIN = the release binary
"""

import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import linkbots

ROOT = Path(__file__).resolve().parents[1]
BIN = os.environ.get("LINKBOTS_BIN", str(ROOT / "target/release/linkbots"))
REPEATS = int(sys.argv[1]) if len(sys.argv) > 1 else 5
THREADS = os.cpu_count() or 1
scratch = Path(tempfile.mkdtemp())
sweep = scratch / "sweep.toml"
sweep.write_text(
    f'scene = "{ROOT}/pipelines/scenes/wall.toml"\nseeds = 1000\nduration = 60\n'
    "record_every = 20\nfull_tracks = 2\n\n[[point]]\nlinkbot.0.theta_c = 40\n"
)
wall = ROOT / "pipelines/scenes/wall.toml"
rows = {"ensemble cli": [], "ensemble python": [], "simulate cli": [], "simulate python": []}
inner = {"ensemble cli": [], "ensemble python": []}
for r in range(REPEATS):
    t = time.perf_counter()
    out = subprocess.run([BIN, "ensemble", "run", str(sweep), "--out", str(scratch / f"c{r}"),
                          "--threads", str(THREADS)], check=True, capture_output=True, text=True)
    rows["ensemble cli"].append(time.perf_counter() - t)
    inner["ensemble cli"].append(float(re.search(r"bot-steps in ([0-9.]+) s", out.stderr + out.stdout)[1]))
    t = time.perf_counter()
    summary = linkbots.ensemble(sweep, scratch / f"p{r}", threads=THREADS, progress=False)
    rows["ensemble python"].append(time.perf_counter() - t)
    inner["ensemble python"].append(summary["seconds"])
    t = time.perf_counter()
    subprocess.run([BIN, "simulate", str(wall), "--seed", str(r), "--duration", "60",
                    "--out", str(scratch / f"c{r}.h5")], check=True, capture_output=True)
    rows["simulate cli"].append(time.perf_counter() - t)
    t = time.perf_counter()
    linkbots.simulate(wall, seed=r, duration=60.0, out=scratch / f"p{r}.h5")
    rows["simulate python"].append(time.perf_counter() - t)
imports = []
for _ in range(REPEATS):
    out = subprocess.run([sys.executable, "-c", "import time; t = time.perf_counter(); "
                          "import linkbots; print(time.perf_counter() - t)"],
                         check=True, capture_output=True, text=True, cwd=scratch).stdout
    imports.append(float(out))
med = {k: statistics.median(v) for k, v in rows.items()}
print(f"{REPEATS} alternated repeats, {THREADS} thread(s); wall times (s): {rows}; runner's own: {inner}")
for what in ("ensemble", "simulate"):
    c, p = med[f"{what} cli"], med[f"{what} python"]
    print(f"{what} wall: cli {c:.3f} s, python {p:.3f} s, python / cli {p / c:.3f}")
c, p = statistics.median(inner["ensemble cli"]), statistics.median(inner["ensemble python"])
print(f"ensemble runner's own time: cli {c:.3f} s, python {p:.3f} s, python / cli {p / c:.3f}")
print(f"import linkbots: median {statistics.median(imports):.3f} s ({imports})")
