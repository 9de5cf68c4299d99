"""linkbots from Python: the engine, ensembles, tables, claims and figures of the linkbots CLI.

Every call runs the same library function as the matching ``linkbots`` command (not the binary),
so the same scene, parameters and seed give the same numbers and the same file bytes.

    >>> import linkbots
    >>> run = linkbots.simulate("pipelines/scenes/wall.toml", seed=1, duration=5.0)
    >>> run.positions.shape            # (frames, bots, 2), cm
    >>> summary = linkbots.ensemble("pipelines/sweeps/wall-theta-c.toml", out="runs/wtc", seeds=16)
    >>> tables = linkbots.analyze("runs/wtc")     # polars DataFrames: tables["points"], ...

Units are those of the scene files: cm, s and degrees at the interface (headings come back in
radians, unwrapped, as the run files hold them). Errors are ``LinkbotsError`` subclasses whose
message is the CLI's one line (``file:line: field: message``, with the allowed range).

polars is imported on the first call that returns a table, so ``import linkbots`` stays fast.
"""

from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable, Mapping, Optional, Sequence, Union

from . import _native
from ._native import (
    AnalysisError,
    ClaimsError,
    EnsembleError,
    FigureError,
    LinkbotsError,
    RunFileError,
    SceneError,
    SimulationError,
    SweepError,
)

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np
    import polars as pl

__version__: str = _native.__version__

__all__ = [
    "Run",
    "Tables",
    "simulate",
    "load",
    "ensemble",
    "analyze",
    "claims",
    "figure",
    "figures",
    "params",
    "validate",
    "LinkbotsError",
    "SceneError",
    "SweepError",
    "EnsembleError",
    "SimulationError",
    "RunFileError",
    "AnalysisError",
    "ClaimsError",
    "FigureError",
]

PathLike = Union[str, "os.PathLike[str]"]
SceneLike = Union[PathLike, Mapping[str, Any]]


@dataclass
class Run:
    """One run: every bot and object at every recorded frame.

    Attributes:
        times: (frames,) s.
        positions: (frames, bots, 2) cm, bots in scene order (chain after chain).
        headings: (frames, bots) rad, unwrapped.
        objects: (frames, objects, 3): x, y (cm) and angle (rad) of each passive object.
        dt: time step (s).
        seed: engine seed (``simulate``), or the run's seed index in its point (``load``).
        failure: ``None``, or the run's failure event: ``kind`` (e.g. "non-finite"), ``step``,
            ``time`` (s) and ``bot``; frames stop at the last finite one.
        info: everything else the call returned (scene text, replica, chain lengths, file).
    """

    times: "np.ndarray"
    positions: "np.ndarray"
    headings: "np.ndarray"
    objects: "np.ndarray"
    dt: float
    seed: int
    failure: Optional[dict] = None
    info: dict = field(default_factory=dict)

    @property
    def frames(self) -> int:
        """Number of recorded frames."""
        return int(self.times.shape[0])

    @property
    def bots(self) -> int:
        """Number of bots."""
        return int(self.positions.shape[1])

    @property
    def events(self) -> list:
        """The run's events: its failure, if any (an empty list for a clean run). Passage and
        crossing events are ensemble records (a sweep's ``[events]``), read by ``analyze``."""
        return [] if self.failure is None else [dict(self.failure, event="failure")]

    @classmethod
    def _from(cls, d: dict) -> "Run":
        keys = ("times", "positions", "headings", "objects", "dt", "seed", "failure")
        info = {k: v for k, v in d.items() if k not in keys}
        return cls(
            times=d["times"],
            positions=d["positions"],
            headings=d["headings"],
            objects=d["objects"],
            dt=d["dt"],
            seed=d["seed"],
            failure=d.get("failure"),
            info=info,
        )


def simulate(
    scene: SceneLike,
    seed: int,
    *,
    replica: int = 0,
    duration: Optional[float] = None,
    dt: Optional[float] = None,
    record_every: Optional[int] = None,
    scheme: Optional[str] = None,
    out: Optional[PathLike] = None,
) -> Run:
    """One run, as ``linkbots simulate SCENE --seed SEED [...] --out OUT``.

    Args:
        scene: a scene file (TOML), or a dict holding what the file would (validated by the
            same reader: ``{"linkbot": [{"n": 7, "theta_c": 40.0}], "wall": [...]}``).
        seed: engine seed; ``replica``: replica within the seed (run k of an ensemble point is
            replica k of the point's base seed).
        duration, dt, record_every, scheme: the CLI's overrides (s, s, steps,
            "consistent" | "paper" | "substep"), checked against the same ranges.
        out: also write the run file (H5MD), byte for byte what the CLI writes.

    Returns a :class:`Run`. A run that goes unstable returns its frames up to the failure
    with ``failure`` set (and warns); the CLI writes the same frames and exits non-zero.

    Raises:
        SceneError: the scene or an override is invalid (``e.file``, ``e.line``, ``e.field``).
        SimulationError: no non-overlapping initial condition.
    """
    d = _native.simulate(
        _scene_arg(scene), seed, replica, duration, dt, record_every, scheme,
        None if out is None else os.fspath(out),
    )
    run = Run._from(d)
    if run.failure is not None:
        import warnings

        f = run.failure
        warnings.warn(
            f"run went unstable ({f['kind']}) at step {f['step']} (t = {f['time']:.4g} s), "
            f"first offending bot {f['bot']}: {run.frames} frames before it returned",
            RuntimeWarning,
            stacklevel=2,
        )
    return run


def load(
    path: PathLike,
    *,
    point: Optional[int] = None,
    seed: Optional[int] = None,
    resimulate: bool = False,
) -> Run:
    """Opens a run: a ``simulate`` run file, or run ``seed`` of point ``point`` of an ensemble
    directory (its recorded full tracks, or simulated again bit-identically beyond them or with
    ``resimulate``), as ``linkbots export`` reads them.

    Raises:
        RunFileError: not a run file, or the point or seed is not in the directory.
    """
    return Run._from(_native.load(os.fspath(path), point, seed, resimulate))


class _Bar:
    """A progress line on stderr (``\\r``-rewritten; Jupyter shows it in place too)."""

    def __init__(self) -> None:
        self.last = 0.0

    def __call__(self, done: int, total: int, bot_steps: int, elapsed: float) -> None:
        now = time.monotonic()
        if done < total and now - self.last < 0.2:
            return
        self.last = now
        rate = done / max(elapsed, 1e-9)
        eta = (total - done) / max(rate, 1e-12)
        width = 30
        filled = int(width * done / max(total, 1))
        sys.stderr.write(
            f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} runs "
            f"{rate:.1f} runs/s {bot_steps / max(elapsed, 1e-9):.3e} bot-steps/s ETA {eta:.0f} s"
        )
        if done >= total:
            sys.stderr.write("\n")
        sys.stderr.flush()


def ensemble(
    sweep: Union[PathLike, Mapping[str, Any]],
    out: PathLike,
    *,
    seeds: Optional[int] = None,
    threads: Optional[int] = None,
    progress: Union[bool, Callable[[int, int, int, float], Any]] = True,
) -> dict:
    """Every (point, seed) of a sweep into ``out``, as ``linkbots ensemble run SWEEP --out OUT``:
    one HDF5 point file per point, resuming whatever a previous call (or the CLI) left there.

    The runs go on Rust threads with the GIL released. ``progress=True`` shows a bar (tqdm's
    notebook or terminal bar when tqdm is installed, else a line on stderr); a callable gets
    ``(runs_done, runs_total, bot_steps, seconds)``; ``False`` shows nothing. Ctrl-C stops
    cleanly: blocks in flight are written, ``KeyboardInterrupt`` is raised, and the next call
    resumes with bit-identical results.

    Args:
        sweep: a sweep file (TOML), or a dict holding what the file would (its ``scene`` path
            relative to the working directory).
        seeds: seeds per point (overrides the sweep); ``threads``: worker threads (all cores).

    Returns the summary: ``runs_done``, ``runs_skipped``, ``blocks_run``, ``blocks_skipped``,
    ``bot_steps``, ``seconds``, ``failed`` (one dict per failed run) and ``points_written``.

    Raises:
        SweepError: the sweep or its scene is invalid.
        EnsembleError: the directory holds another sweep, a stale block, or a write failed.
    """
    cb: Optional[Callable[[int, int, int, float], Any]]
    if progress is True:
        cb = _progress_bar()
    elif progress is False or progress is None:
        cb = None
    else:
        cb = progress
    sw = dict(sweep) if isinstance(sweep, Mapping) else os.fspath(sweep)
    try:
        return _native.ensemble(sw, os.fspath(out), seeds, threads, cb)
    finally:
        close = getattr(cb, "close", None)
        if callable(close):
            close()


def _progress_bar() -> Callable[[int, int, int, float], Any]:
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return _Bar()

    class _Tqdm:
        def __init__(self) -> None:
            self.bar = None

        def __call__(self, done: int, total: int, bot_steps: int, elapsed: float) -> None:
            if self.bar is None:
                self.bar = tqdm(total=total, unit="run", desc="ensemble")
            self.bar.update(done - self.bar.n)
            self.bar.set_postfix_str(f"{bot_steps / max(elapsed, 1e-9):.3e} bot-steps/s")

        def close(self) -> None:
            if self.bar is not None:
                self.bar.close()

    return _Tqdm()


class Tables(dict):
    """The tables of one ensemble, by name (``points``, ``runs``, ``msd``, ``survival``,
    ``shape_modes``, ``phase``: those the scene's analyses produce), as polars DataFrames with
    the columns and types of the Parquet files ``linkbots analyze`` writes (``linkbots
    columns`` lists them). ``notes`` says which analyses were skipped and why; ``points`` and
    ``runs`` count what was read (as attributes ``n_points``, ``n_runs``)."""

    notes: list
    n_points: int
    n_runs: int

    def to_pandas(self) -> dict:
        """Every table as a pandas DataFrame (needs pandas and pyarrow)."""
        return {k: v.to_pandas() for k, v in self.items()}


def analyze(
    dir: PathLike,
    *,
    lags: int = 30,
    only: Optional[Sequence[str]] = None,
) -> Tables:
    """The tables of the ensemble in ``dir``, in memory: what ``linkbots analyze DIR`` writes
    as Parquet, handed to polars as Arrow (no file is written or read back).

    Args:
        lags: log-spaced MSD lags; ``only``: some of "msd", "gait", "escape", "transport",
            "shape" (default: every analysis the scene allows).

    Raises:
        AnalysisError: no point files, an unreadable one, or an analysis that does not apply.
    """
    import io

    import polars as pl

    d = _native.analyze(os.fspath(dir), lags, None if only is None else list(only))
    t = Tables({k: pl.read_ipc_stream(io.BytesIO(v)) for k, v in d["tables"].items()})
    t.notes = list(d["notes"])
    t.n_points = d["points"]
    t.n_runs = d["runs"]
    return t


def claims(
    *,
    manifest: PathLike = "pipelines/paper.toml",
    profile: str = "paper",
    only: Optional[Sequence[str]] = None,
) -> "pl.DataFrame":
    """The verdict table of the paper's claims over a profile's tables, as ``linkbots claims``
    evaluates them: one row per claim and reading (column ``reading``: "default", "literal"),
    the columns of ``reports/claims.csv``. Writes nothing.

    Raises:
        ClaimsError: the manifest, profile, claims file or a table is missing or malformed.
    """
    import io

    import polars as pl

    rows = _native.claims(os.fspath(manifest), profile, None if only is None else list(only))
    frames = [
        pl.read_csv(io.StringIO(csv), infer_schema_length=None).with_columns(
            pl.lit(label).alias("reading"), pl.lit(source).alias("tables")
        )
        for label, source, csv in rows
    ]
    if not frames:
        return pl.DataFrame()
    df = pl.concat(frames, how="diagonal_relaxed")
    return df.select(["reading", *[c for c in df.columns if c != "reading"]])


def figure(
    name: str,
    inputs: Sequence[PathLike],
    *,
    out: Optional[PathLike] = None,
) -> dict:
    """One figure of the study from its inputs (the tables and ensemble directories its stage
    declares), as ``linkbots figure NAME --input ... --out DIR``: returns ``digest`` (the
    figure's value as text, what the snapshot tests compare) and, with ``out``, the paths of
    ``png``, ``svg`` and ``caption`` written there.

    Raises:
        FigureError: unknown name (see :func:`figures`), or a missing or malformed input.
    """
    return _native.figure(
        name, [os.fspath(p) for p in inputs], None if out is None else os.fspath(out)
    )


def figures() -> list:
    """The names :func:`figure` knows."""
    return list(_native.figures())


def params() -> list:
    """Every parameter as a dict: section, key, unit, default, allowed range and meaning (the
    table ``linkbots params`` prints and ``docs/model.md`` holds)."""
    names = ("section", "key", "unit", "default", "allowed", "meaning")
    return [dict(zip(names, p)) for p in _native.params()]


def validate(scene: SceneLike) -> dict:
    """Checks a scene (file or dict) as ``linkbots validate`` does: ``bots``, ``kernels``,
    ``dt``, ``dt_max`` (the stability limit), ``limited_by`` and ``steps``.

    Raises:
        SceneError: the scene is invalid.
    """
    return _native.validate(_scene_arg(scene))


def _scene_arg(scene: SceneLike) -> Any:
    return dict(scene) if isinstance(scene, Mapping) else os.fspath(scene)
