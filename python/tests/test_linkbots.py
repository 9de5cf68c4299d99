"""The Python bindings against the CLI, run against the installed wheel (scripts/python-test.sh):
the same seeds give the same bytes, tables have the Parquet files' schemas, every exception
type carries the CLI's message, and Ctrl-C stops an ensemble that then resumes bit for bit.

Run from the repository root with LINKBOTS_BIN pointing at the release `linkbots` binary."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import h5py
import numpy as np
import polars as pl
import pytest

import linkbots

ROOT = Path(__file__).resolve().parents[2]
BIN = os.environ.get("LINKBOTS_BIN", str(ROOT / "target/release/linkbots"))
WALL = ROOT / "pipelines/scenes/wall.toml"


def cli(*args: str) -> str:
    r = subprocess.run([BIN, *args], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def h5_items(path: Path) -> dict:
    """Every dataset's values and every attribute of an HDF5 file, except the `created` time
    stamp (the one thing that differs between two writes of the same run)."""
    out: dict = {}
    with h5py.File(path, "r") as f:
        for k, v in f.attrs.items():
            if k != "created":
                out[f"@/{k}"] = v

        def visit(name, obj):
            for k, v in obj.attrs.items():
                out[f"@{name}/{k}"] = v
            if isinstance(obj, h5py.Dataset):
                out[name] = obj[()]

        f.visititems(visit)
    return out


def assert_same_h5(a: Path, b: Path) -> None:
    ia, ib = h5_items(a), h5_items(b)
    assert sorted(ia) == sorted(ib)
    for k in ia:
        va, vb = np.asarray(ia[k]), np.asarray(ib[k])
        assert va.shape == vb.shape, k
        if va.dtype.kind == "f":
            # Bit for bit, NaN included.
            assert va.tobytes() == vb.tobytes(), k
        else:
            assert np.array_equal(va, vb), k


def sweep_file(tmp: Path, seeds: int, duration: float, thetas=(30, 50)) -> Path:
    p = tmp / "sweep.toml"
    p.write_text(
        textwrap.dedent(
            f"""
            description = "python bindings test"
            scene = "{WALL}"
            seeds = {seeds}
            base_seed = 7
            duration = {duration}
            record_every = 100
            full_tracks = 2

            [grid]
            linkbot.0.theta_c = [{", ".join(str(t) for t in thetas)}]

            [events]
            touch_distance = 0.1
            leave_distance = 1.0
            boundary_radius = 20
            """
        )
    )
    return p


# --- runs -------------------------------------------------------------------------------------


def test_simulate_equals_the_cli_bit_for_bit(tmp_path: Path) -> None:
    a, b = tmp_path / "cli.h5", tmp_path / "py.h5"
    cli("simulate", str(WALL), "--seed", "3", "--duration", "4", "--out", str(a))
    run = linkbots.simulate(WALL, seed=3, duration=4.0, out=b)
    assert_same_h5(a, b)
    # The arrays are the file's: the chain group holds x, y per bot and frame.
    with h5py.File(a, "r") as f:
        pos = f["particles/linkbot0/position/value"][()]
    assert run.positions.shape == (run.frames, run.bots, 2)
    assert run.positions.tobytes() == pos[:, :, :2].astype(np.float64).tobytes()
    assert run.failure is None and run.events == []
    # Reading the CLI's file gives the same arrays.
    back = linkbots.load(a)
    for name in ("times", "positions", "headings", "objects"):
        assert getattr(back, name).tobytes() == getattr(run, name).tobytes(), name


def test_simulate_from_a_dict_equals_the_file(tmp_path: Path) -> None:
    import tomllib

    with open(WALL, "rb") as f:
        doc = tomllib.load(f)
    r1 = linkbots.simulate(WALL, seed=5, duration=2.0)
    r2 = linkbots.simulate(doc, seed=5, duration=2.0)
    assert r1.positions.tobytes() == r2.positions.tobytes()
    assert r1.headings.tobytes() == r2.headings.tobytes()


def test_arrays_are_numpy_and_owned() -> None:
    run = linkbots.simulate(WALL, seed=1, duration=1.0)
    assert run.positions.dtype == np.float64 and run.positions.flags["C_CONTIGUOUS"]
    assert run.headings.shape == (run.frames, run.bots)
    assert run.times[0] == 0.0 and np.all(np.diff(run.times) > 0)


# --- ensembles and tables ---------------------------------------------------------------------


def test_ensemble_equals_the_cli_and_tables_match_parquet(tmp_path: Path) -> None:
    sw = sweep_file(tmp_path, seeds=16, duration=3.0)
    a, b = tmp_path / "cli", tmp_path / "py"
    cli("ensemble", "run", str(sw), "--out", str(a), "--threads", "1")
    s = linkbots.ensemble(sw, b, threads=2, progress=False)
    assert s["runs_done"] == 32 and s["failed"] == []
    files = sorted(p.name for p in a.glob("point-*.h5"))
    assert files == sorted(p.name for p in b.glob("point-*.h5")) and len(files) == 2
    for name in files:
        assert_same_h5(a / name, b / name)
    # A second call finds everything on disk.
    again = linkbots.ensemble(sw, b, progress=False)
    assert again["runs_done"] == 0 and again["runs_skipped"] == 32
    # The tables: the same schema and values as the Parquet files `linkbots analyze` writes.
    cli("analyze", str(a), "--out", str(tmp_path / "tables"))
    t = linkbots.analyze(b)
    written = sorted(p.stem for p in (tmp_path / "tables").glob("*.parquet"))
    assert sorted(t) == written and "points" in t and "runs" in t
    for name, df in t.items():
        pq = pl.read_parquet(tmp_path / "tables" / f"{name}.parquet")
        assert df.schema == pq.schema, name
        assert df.equals(pq, null_equal=True), name
    assert t.n_runs == 32 and t.n_points == 2


def test_ensemble_releases_the_gil(tmp_path: Path) -> None:
    """A Python thread keeps running while an ensemble computes: it would stand still for the
    whole call if the GIL were held."""
    import threading
    import time

    sw = sweep_file(tmp_path, seeds=256, duration=12.0, thetas=(40,))
    ticks, stop = [0], threading.Event()

    def count() -> None:
        while not stop.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    t0 = time.perf_counter()
    linkbots.ensemble(sw, tmp_path / "e", threads=1, progress=False)
    seconds = time.perf_counter() - t0
    stop.set()
    t.join()
    # Sleeping 1 ms per tick, a free thread ticks several hundred times a second; a thread
    # starved by a held GIL would tick about ten times (once per 100 ms progress poll).
    assert seconds > 0.2 and ticks[0] > 100 * seconds, (ticks[0], seconds)


def test_tables_to_pandas(tmp_path: Path) -> None:
    pytest.importorskip("pandas")
    pytest.importorskip("pyarrow")
    sw = sweep_file(tmp_path, seeds=8, duration=2.0, thetas=(40,))
    linkbots.ensemble(sw, tmp_path / "e", progress=False)
    t = linkbots.analyze(tmp_path / "e")
    pd_tables = t.to_pandas()
    assert list(pd_tables["runs"].columns) == t["runs"].columns
    assert len(pd_tables["runs"]) == 8


def test_progress_bar_reaches_the_end(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    sw = sweep_file(tmp_path, seeds=8, duration=1.0, thetas=(40,))
    linkbots.ensemble(sw, tmp_path / "e", progress=True)
    assert "8/8" in capsys.readouterr().err


CHILD = """
import sys, linkbots
def cb(done, total, bot_steps, seconds):
    print("progress", done, total, flush=True)
try:
    linkbots.ensemble(sys.argv[1], sys.argv[2], threads=1, progress=cb)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(130)
print("finished", flush=True)
"""


def test_ctrl_c_stops_cleanly_and_the_next_call_resumes_bit_for_bit(tmp_path: Path) -> None:
    sw = sweep_file(tmp_path, seeds=256, duration=12.0)
    out = tmp_path / "py"
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(sw), str(out)],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert child.stdout is not None
    first = child.stdout.readline().split()
    assert first[:1] == ["progress"], first
    total = int(first[2])
    child.send_signal(signal.SIGINT)
    rest, err = child.communicate(timeout=120)
    assert child.returncode == 130, (rest, err)
    assert "interrupted" in rest
    # Stopped part of the way: some blocks are on disk, not all.
    again = linkbots.ensemble(sw, out, threads=2, progress=False)
    assert 0 < again["runs_skipped"] < total, again
    assert again["runs_done"] + again["runs_skipped"] == total
    # The resumed ensemble is the uninterrupted CLI's, bit for bit.
    ref = tmp_path / "cli"
    cli("ensemble", "run", str(sw), "--out", str(ref))
    for p in sorted(ref.glob("point-*.h5")):
        assert_same_h5(p, out / p.name)


# --- claims and figures -----------------------------------------------------------------------


def test_claims_equal_the_committed_report() -> None:
    df = linkbots.claims(profile="paper")
    assert set(df["reading"].unique()) >= {"default"}
    committed = pl.read_csv(ROOT / "reports/claims.csv", infer_schema_length=None)
    mine = df.filter(pl.col("reading") == df["reading"][0]).drop(["reading", "tables"])
    assert mine.columns == committed.columns
    assert mine.equals(committed, null_equal=True)


def test_figure_digest_equals_the_cli(tmp_path: Path) -> None:
    inputs = ["reports/tables/gaits-phase"]
    expected = cli("figure", "gait-phase", "--input", *inputs, "--digest")
    f = linkbots.figure("gait-phase", [ROOT / i for i in inputs], out=tmp_path)
    assert f["digest"] == expected
    for k in ("png", "svg", "caption"):
        assert Path(f[k]).is_file()
    assert "gait-phase" in linkbots.figures()


# --- bad input: one case per exception type ---------------------------------------------------


def test_scene_error_names_the_field_and_the_range() -> None:
    with pytest.raises(linkbots.SceneError) as e:
        linkbots.simulate({"linkbot": [{"n": 4}]}, seed=1)
    assert e.value.field == "linkbot[0].n" and e.value.file == "<dict>" and e.value.line is None
    assert str(e.value).startswith("<dict>: linkbot[0].n: ") and "allowed: odd integers in [3, 31]" in str(e.value)
    with pytest.raises(linkbots.SceneError) as e:
        linkbots.simulate(WALL, seed=1, dt=1.0)
    assert "dt" in str(e.value)
    with pytest.raises(linkbots.SceneError) as e:
        linkbots.simulate(ROOT / "no-such-scene.toml", seed=1)
    assert "no-such-scene.toml" in str(e.value)


def test_cli_and_python_say_the_same_line(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text(WALL.read_text().replace("dt = 1e-3", "dt = -1"))
    r = subprocess.run([BIN, "validate", str(bad)], capture_output=True, text=True)
    with pytest.raises(linkbots.SceneError) as e:
        linkbots.validate(bad)
    assert str(e.value) in r.stderr
    assert e.value.file == str(bad) and e.value.line is not None


def test_sweep_ensemble_runfile_analysis_claims_figure_errors(tmp_path: Path) -> None:
    with pytest.raises(linkbots.SweepError) as e:
        linkbots.ensemble({"scene": str(WALL), "seeds": 0}, tmp_path / "x", progress=False)
    assert "seeds" in str(e.value)
    sw = sweep_file(tmp_path, seeds=8, duration=1.0, thetas=(40,))
    linkbots.ensemble(sw, tmp_path / "e", progress=False)
    (tmp_path / "o").mkdir()
    other = sweep_file(tmp_path / "o", seeds=8, duration=2.0, thetas=(40,))
    with pytest.raises(linkbots.EnsembleError) as e:
        linkbots.ensemble(other, tmp_path / "e", progress=False)
    assert str(tmp_path / "e") in str(e.value)
    junk = tmp_path / "junk.h5"
    junk.write_bytes(b"not hdf5")
    with pytest.raises(linkbots.RunFileError):
        linkbots.load(junk)
    with pytest.raises(linkbots.RunFileError) as e:
        linkbots.simulate(WALL, seed=1, duration=0.1, out=tmp_path / "no-such-dir" / "run.h5")
    assert "no-such-dir" in str(e.value)
    with pytest.raises(linkbots.RunFileError):
        linkbots.load(tmp_path / "e", point=0, seed=99)
    with pytest.raises(linkbots.AnalysisError):
        linkbots.analyze(tmp_path / "empty-dir-that-is-not-there")
    with pytest.raises(linkbots.ClaimsError) as e:
        linkbots.claims(profile="no-such-profile")
    assert "no-such-profile" in str(e.value)
    with pytest.raises(linkbots.FigureError):
        linkbots.figure("no-such-figure", [])
    with pytest.raises(ValueError):
        linkbots.ensemble(sw, tmp_path / "e", threads=0, progress=False)
    with pytest.raises(ValueError):
        linkbots.simulate(WALL, seed=1, scheme="rk4")
    with pytest.raises(TypeError):
        linkbots.simulate({"linkbot": [{"n": {1, 2}}]}, seed=1)
    for cls in (
        linkbots.SceneError,
        linkbots.SweepError,
        linkbots.EnsembleError,
        linkbots.SimulationError,
        linkbots.RunFileError,
        linkbots.AnalysisError,
        linkbots.ClaimsError,
        linkbots.FigureError,
    ):
        assert issubclass(cls, linkbots.LinkbotsError)


# --- packaging --------------------------------------------------------------------------------


def test_import_is_light() -> None:
    """`import linkbots` loads neither polars nor pandas (they come with the first table); its
    time is a benchmark (docs/performance.md), not asserted here beyond a generous bound."""
    code = (
        "import sys, time; t = time.perf_counter(); import linkbots; "
        "print(time.perf_counter() - t, 'polars' in sys.modules, 'pandas' in sys.modules)"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    secs, polars_loaded, pandas_loaded = r.stdout.split()
    assert polars_loaded == "False" and pandas_loaded == "False"
    assert float(secs) < 2.0


def test_one_abi3_wheel_for_cpython_3_9_and_later() -> None:
    """The compiled module is the stable-ABI build (one wheel for every CPython >= 3.9), and the
    Python half parses with 3.9's grammar (only 3.11 is installed here to run it)."""
    import ast

    assert Path(linkbots._native.__file__).name.endswith(".abi3.so"), linkbots._native.__file__
    for f in Path(linkbots.__file__).parent.glob("*.py*"):
        if f.suffix in (".py", ".pyi"):
            ast.parse(f.read_text(), filename=str(f), feature_version=(3, 9))


def test_every_public_call_is_documented() -> None:
    for name in linkbots.__all__:
        obj = getattr(linkbots, name)
        assert obj.__doc__ and len(obj.__doc__) > 20, name


def test_the_readme_example_runs_as_written(tmp_path: Path) -> None:
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## Python") :]
    code = section[section.index("```python") + len("```python") : section.index("```\n", section.index("```python") + 9)]
    assert 8 <= len(code.strip().splitlines()) <= 14
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "SceneError" not in r.stderr and "linkbot" in r.stdout
