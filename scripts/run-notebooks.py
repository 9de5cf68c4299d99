"""Executes notebooks top to bottom with nbclient (a fresh kernel each, working directory the
repository root) and fails on the first cell that raises. Also fails on a notebook committed
with outputs: they are stripped in git. `--strip` instead removes the outputs and execution
counts of the notebooks named (after running one by hand), and executes nothing."""

import sys
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[1]

args = sys.argv[1:]
if args[:1] == ["--strip"]:
    for name in args[1:]:
        nb = nbformat.read(name, as_version=4)
        for c in nb.cells:
            if c.cell_type == "code":
                c.outputs, c.execution_count = [], None
        nbformat.write(nb, name)
        print(f"stripped {name}")
    sys.exit(0)

for name in args:
    path = Path(name)
    nb = nbformat.read(path, as_version=4)
    stored = [c for c in nb.cells if c.cell_type == "code" and (c.get("outputs") or c.get("execution_count"))]
    if stored:
        sys.exit(f"{path}: {len(stored)} code cell(s) committed with outputs; strip them (see examples/notebooks/README.md)")
    t = time.perf_counter()
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(ROOT)}}).execute()
    print(f"=== notebook {path}: {len(nb.cells)} cells ran in {time.perf_counter() - t:.1f} s")
