"""Parameter studies of the closed loop, cut into batch chunks and run in
process or on Ray (optional extras: ``pip install 'hyperplate[sweep]'`` for
Parquet output, ``'hyperplate[ray]'`` for Ray).

A study has two levels:

- **groups**: what one :func:`~hyperplate.run_batch` call shares: the goal,
  the object's shape and mass, the sensor model, the actuator limits, the
  tolerance and the μ the controller assumes;
- **runs** inside each group: the start pose and the plant's μ (and a
  sensor noise seed per run).

Each level is a ``grid`` (the Cartesian product of the listed values) or
``random`` (``count`` seeded draws). A parameter is a number (fixed), a list
(grid axis, or a uniform choice in random mode), ``{low, high}`` (uniform,
random mode) or ``{low, high, num}`` (evenly spaced, grid mode). Every
value is drawn up front from the study's seed, in sorted parameter order, so
the study is the same table of runs wherever it runs.

With ``study.kind = "simulate"`` the study is open loop instead: a group
is a :class:`~hyperplate.Sinusoid` plate motion, shape and mass
(:data:`OPEN_LOOP_GROUP_PARAMS`), each chunk one
:func:`~hyperplate.simulate_batch` call, and the outcomes are the final
state and its change (:data:`OPEN_LOOP_OUTCOME_COLUMNS`).

A group's runs are cut into chunks of at most ``chunk_size``; each chunk is
one ``run_batch`` call. Every run is bit-identical to :func:`~hyperplate.run`
with its inputs whatever the batch it is in, so the results are identical
bit for bit whatever the chunking, the backend and the number of workers.

Backends: ``"threads"`` (in process, each chunk on all cores through the
Rust batch), ``"ray"`` (one task per chunk; ``address=None`` starts a local
instance unless one is connected, ``"auto"`` or ``"ray://host:port"`` joins a
cluster whose nodes have hyperplate installed), ``"auto"`` (Ray if it is
installed and initialised, else threads). A Ray worker that dies costs a
retry of its chunk. Each finished chunk is written at once as a part file
next to the output (``OUT.parts/``), so a sweep that is stopped resumes from
what was done; at the end the parts are joined into one Parquet file, one
row per run with every input and outcome (:data:`INPUT_COLUMNS`,
:data:`OUTCOME_COLUMNS`) and the spec and package version in its metadata.

Spec (TOML or the same as a dict)::

    [study]
    seed = 7
    duration = 0.5          # s per run
    stop_after_done = 0.5   # s inside the tolerance before a run stops (omit: run the whole duration)
    axes = "all"
    chunk_size = 1000

    [groups]
    mode = "grid"
    goal_x = [0.05, 0.06]
    sensor_rate_hz = [100.0, 1000.0]
    shape = [{kind = "disk", radius = 0.034}]

    [runs]
    mode = "random"
    count = 500              # per group
    start_x = {low = 0.03, high = 0.07}
    mu = {low = 0.5, high = 0.7}

Command line: ``python -m hyperplate.sweep SPEC.toml --out results.parquet``.
"""

from __future__ import annotations

import argparse
import hashlib
import importlib
import itertools
import json
import math
import os
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _native
from ._errors import PlateTypeError
from ._progress import Bar
from .control import Goal, Limits, SensorModel, Tolerance, run_batch
from .model import Disk, Model, Object, Plate, Polygon, Rectangle, Shape
from .simulate import simulate_batch
from .trajectory import Sinusoid

__all__ = [
    "GROUP_PARAMS",
    "OPEN_LOOP_GROUP_PARAMS",
    "RUN_PARAMS",
    "OPEN_LOOP_OUTCOME_COLUMNS",
    "INPUT_COLUMNS",
    "OUTCOME_COLUMNS",
    "Study",
    "load_spec",
    "plan_study",
    "run_chunk",
    "run_sweep",
    "main",
]

_L = Limits()
_S = SensorModel()
_T = Tolerance()
_M = Model.paper_disk()

GROUP_PARAMS: dict[str, Any] = {
    "goal_x": 0.07, "goal_y": 0.0, "goal_theta": 0.0,
    "shape": {"kind": "disk", "radius": 0.034}, "mass": _M.object.mass,
    "sensor_rate_hz": _S.rate_hz, "sensor_latency": _S.latency, "sensor_sigma_position": _S.sigma_position,
    "sensor_sigma_angle": _S.sigma_angle, "sensor_dropout": _S.dropout_probability,
    "x_stroke": _L.x_stroke, "x_speed": _L.x_speed, "x_accel": _L.x_accel,
    "theta_stroke": _L.theta_stroke, "theta_speed": _L.theta_speed, "theta_accel": _L.theta_accel,
    "tolerance_position": _T.position, "tolerance_angle": _T.angle,
    "controller_mu": _M.object.mu,
}
"""Parameters shared by a group (one batch call), with their defaults (SI)."""

OPEN_LOOP_GROUP_PARAMS: dict[str, Any] = {
    "shape": {"kind": "disk", "radius": 0.034}, "mass": _M.object.mass,
    "x_amplitude": 0.008, "theta_amplitude": -0.20943951023931956, "frequency": 5.0,
    "x_phase": 0.0, "theta_phase": 0.0, "dt": 0.001,
}
"""Group parameters of an open-loop study (``study.kind = "simulate"``): one
:func:`~hyperplate.simulate_batch` call of a :class:`~hyperplate.Sinusoid`
plate motion per chunk (default: the paper's rotation experiment)."""

RUN_PARAMS: dict[str, float] = {"start_x": 0.04, "start_y": 0.0, "start_theta": 0.0, "mu": _M.object.mu}
"""Parameters of each run, with their defaults (SI)."""

INPUT_COLUMNS: tuple[str, ...] = (
    ("run", "group", "chunk") + tuple(k for k in GROUP_PARAMS if k != "shape")
    + ("shape", "shape_kind") + tuple(RUN_PARAMS) + ("sensor_seed", "duration")
)
"""Input columns of the output table (``shape`` is the shape as JSON)."""

OUTCOME_COLUMNS: tuple[str, ...] = (
    "success", "settled_time", "fell", "faulted", "ticks", "cycles",
    "final_x", "final_y", "final_theta", "final_vx", "final_vy", "final_omega",
    "final_error_position", "final_error_angle",
)
OPEN_LOOP_OUTCOME_COLUMNS: tuple[str, ...] = (
    "fell", "final_x", "final_y", "final_theta", "final_vx", "final_vy", "final_omega",
    "displacement_x", "displacement_y", "rotation",
)
"""Outcome columns of an open-loop study: the final state and its change
from the start (``rotation`` = final θ − start θ, unwrapped)."""
"""Outcome columns: ``success`` (ended inside the tolerance), ``settled_time``
[s] (NaN if not), ``final_error_position`` [m] and ``final_error_angle``
[rad] (wrapped) of the final true pose to the goal; a ``mu_estimate`` column
is added when the batch results carry one."""


def _shape_of(d: Any) -> Shape:
    if isinstance(d, Shape):
        return d
    if not isinstance(d, Mapping) or "kind" not in d:
        raise PlateTypeError(f"shape: expected a table with 'kind' ('disk', 'rectangle', 'polygon'), got {d!r}")
    kind = d["kind"]
    if kind == "disk":
        return Disk(float(d["radius"]))
    if kind == "rectangle":
        return Rectangle(float(d["length"]), float(d["width"]))
    if kind == "polygon":
        return Polygon(tuple((float(x), float(y)) for x, y in d["vertices"]))
    raise PlateTypeError(f"shape: unknown kind {kind!r} (expected 'disk', 'rectangle' or 'polygon')")


def _shape_json(d: Any) -> str:
    if isinstance(d, Disk):
        d = {"kind": "disk", "radius": d.radius}
    elif isinstance(d, Rectangle):
        d = {"kind": "rectangle", "length": d.length, "width": d.width}
    elif isinstance(d, Polygon):
        d = {"kind": "polygon", "vertices": [list(v) for v in d.vertices]}
    return json.dumps(d, sort_keys=True)


def _axis(name: str, v: Any, mode: str) -> list[Any] | None:
    """The values of a grid axis, or None for a fixed value (grid mode)."""
    if name == "shape" and isinstance(v, Mapping):
        return None
    if isinstance(v, Mapping):
        if mode != "grid" or "num" not in v:
            raise PlateTypeError(f"{name}: {{low, high, num}} is a grid axis; use {{low, high}} in random mode")
        return [float(x) for x in np.linspace(float(v["low"]), float(v["high"]), int(v["num"]))]
    if isinstance(v, (list, tuple)):
        if not v:
            raise PlateTypeError(f"{name}: empty list")
        return list(v)
    return None


def _level(table: Mapping[str, Any], defaults: Mapping[str, Any], rng: np.random.Generator,
           what: str) -> list[dict[str, Any]]:
    """Expands one level (groups or runs) into a list of parameter dicts."""
    mode = str(table.get("mode", "grid"))
    if mode not in ("grid", "random"):
        raise PlateTypeError(f"{what}.mode: expected 'grid' or 'random', got {mode!r}")
    params = {k: v for k, v in table.items() if k not in ("mode", "count", "repeat")}
    unknown = sorted(set(params) - set(defaults))
    if unknown:
        raise PlateTypeError(f"{what}: unknown parameters {unknown}; known: {sorted(defaults)}")
    names = sorted(params)
    if mode == "grid":
        axes = {k: _axis(k, params[k], mode) for k in names}
        grid = [k for k in names if axes[k] is not None]
        fixed = {k: params[k] for k in names if axes[k] is None}
        repeat = int(table.get("repeat", 1))
        if repeat < 1:
            raise PlateTypeError(f"{what}.repeat: expected >= 1, got {repeat}")
        out: list[dict[str, Any]] = []
        for combo in itertools.product(*[axes[k] or [] for k in grid]):
            row = {**defaults, **fixed, **dict(zip(grid, combo))}
            out.extend(dict(row) for _ in range(repeat))
        return out
    count = int(table.get("count", 1))
    if count < 1:
        raise PlateTypeError(f"{what}.count: expected >= 1, got {count}")
    rows: list[dict[str, Any]] = [dict(defaults) for _ in range(count)]
    for k in names:
        v = params[k]
        if isinstance(v, Mapping) and not (k == "shape"):
            if "num" in v:
                raise PlateTypeError(f"{k}: {{low, high, num}} is a grid axis; use {{low, high}} in random mode")
            vals: list[Any] = list(rng.uniform(float(v["low"]), float(v["high"]), count))
        elif isinstance(v, (list, tuple)):
            idx = rng.integers(len(v), size=count)
            vals = [v[int(i)] for i in idx]
        else:
            vals = [v] * count
        for r, x in zip(rows, vals):
            r[k] = x
    return rows


@dataclass(frozen=True)
class Study:
    """A study expanded into its runs (see :func:`plan_study`).

    Attributes:
        spec: the normalised spec (JSON-able).
        groups: the parameters of each group.
        group: group index of each run ``(N,)``; start ``(N, 3)``; mu ``(N,)``;
            seed: sensor seed ``(N,)``.
        chunks: ``(group, first run, end run)`` of each chunk, in order.
    """

    spec: dict[str, Any]
    groups: list[dict[str, Any]]
    group: NDArray[np.int64]
    start: NDArray[np.float64]
    mu: NDArray[np.float64]
    seed: NDArray[np.uint64]
    chunks: list[tuple[int, int, int]]

    def __len__(self) -> int:
        return len(self.group)

    @property
    def fingerprint(self) -> str:
        """A hash of the spec (what a resumed sweep checks its parts against)."""
        return hashlib.sha256(json.dumps(self.spec, sort_keys=True).encode()).hexdigest()[:16]


def _normalise(spec: Mapping[str, Any]) -> dict[str, Any]:
    s = json.loads(json.dumps(spec))  # a plain, JSON-able copy
    study = s.setdefault("study", {})
    study.setdefault("kind", "run")
    if study["kind"] not in ("run", "simulate"):
        raise PlateTypeError(f"study.kind: expected 'run' (closed loop) or 'simulate' (open loop), got {study['kind']!r}")
    study.setdefault("seed", 0)
    study.setdefault("duration", 5.0)
    study.setdefault("stop_after_done", 0.5)
    study.setdefault("axes", "all")
    study.setdefault("chunk_size", 1000)
    s.setdefault("groups", {})
    s.setdefault("runs", {"mode": "random", "count": 1})
    extra = sorted(set(s) - {"study", "groups", "runs"})
    if extra:
        raise PlateTypeError(f"spec: unknown tables {extra}; expected study, groups, runs")
    return dict(s)


def plan_study(spec: Mapping[str, Any]) -> Study:
    """Expands a spec into its groups, runs and chunks (deterministic: the
    draws come from ``study.seed`` only)."""
    s = _normalise(spec)
    st = s["study"]
    ss = np.random.SeedSequence(int(st["seed"]))
    g_seq, r_seq, seed_seq = ss.spawn(3)
    defaults = OPEN_LOOP_GROUP_PARAMS if st["kind"] == "simulate" else GROUP_PARAMS
    groups = _level(s["groups"], defaults, np.random.default_rng(g_seq), "groups")
    g_idx, starts, mus = [], [], []
    run_rngs = r_seq.spawn(len(groups))
    for gi, g in enumerate(groups):
        _shape_of(g["shape"])
        rows = _level(s["runs"], RUN_PARAMS, np.random.default_rng(run_rngs[gi]), "runs")
        g_idx += [gi] * len(rows)
        starts += [[float(r["start_x"]), float(r["start_y"]), float(r["start_theta"])] for r in rows]
        mus += [float(r["mu"]) for r in rows]
    n = len(g_idx)
    seeds = np.random.default_rng(seed_seq).integers(0, 2**63, size=n, dtype=np.uint64)
    size = int(st["chunk_size"])
    if size < 1:
        raise PlateTypeError(f"study.chunk_size: expected >= 1, got {size}")
    gi_arr = np.asarray(g_idx, dtype=np.int64)
    chunks = []
    for gi in range(len(groups)):
        where = np.flatnonzero(gi_arr == gi)
        lo, hi = int(where[0]), int(where[-1]) + 1
        for a in range(lo, hi, size):
            chunks.append((gi, a, min(a + size, hi)))
    return Study(s, groups, gi_arr, np.asarray(starts, dtype=np.float64).reshape(n, 3),
                 np.asarray(mus, dtype=np.float64), seeds, chunks)


def load_spec(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Reads a TOML spec."""
    try:
        import tomllib
    except ImportError:  # Python 3.10
        import tomli as tomllib  # type: ignore[no-redef,import-not-found,unused-ignore]
    with open(path, "rb") as f:
        return dict(tomllib.load(f))


def run_chunk(spec: Mapping[str, Any], group: Mapping[str, Any], runs: NDArray[np.int64],
              start: NDArray[np.float64], mu: NDArray[np.float64], seed: NDArray[np.uint64],
              threads: int | None = None) -> dict[str, NDArray[Any]]:
    """Runs one chunk (one :func:`~hyperplate.run_batch` call) and returns
    its columns (:data:`INPUT_COLUMNS` and :data:`OUTCOME_COLUMNS`)."""
    st = spec["study"]
    g = group
    shape = _shape_of(g["shape"])
    if st.get("kind", "run") == "simulate":
        return _open_loop_chunk(st, g, shape, runs, start, mu, threads)
    model = Model(object=Object(shape=shape, mass=float(g["mass"]), mu=float(g["controller_mu"])), plate=Plate(),
                  cells_across=_M.cells_across)
    limits = Limits(**{k: float(g[k]) for k in ("x_stroke", "x_speed", "x_accel", "theta_stroke", "theta_speed",
                                                  "theta_accel")})
    sensor = SensorModel(rate_hz=float(g["sensor_rate_hz"]), latency=float(g["sensor_latency"]),
                         sigma_position=float(g["sensor_sigma_position"]), sigma_angle=float(g["sensor_sigma_angle"]),
                         dropout_probability=float(g["sensor_dropout"]))
    tol = Tolerance(position=float(g["tolerance_position"]), angle=float(g["tolerance_angle"]))
    goal = Goal(float(g["goal_x"]), float(g["goal_y"]), float(g["goal_theta"]))
    stop = st.get("stop_after_done")
    b = run_batch(model, goal, start, mu=mu, seed=seed, limits=limits, tolerance=tol, axes=st["axes"],
                  sensor=sensor, duration=float(st["duration"]), stop_after_done=None if stop is None else float(stop),
                  controller_mu=float(g["controller_mu"]), threads=threads)
    k = len(runs)
    cols: dict[str, NDArray[Any]] = {"run": np.asarray(runs, dtype=np.int64)}
    for name in GROUP_PARAMS:
        if name != "shape":
            cols[name] = np.full(k, float(g[name]))
    cols["shape"] = np.array([_shape_json(g["shape"])] * k, dtype=object)
    cols["shape_kind"] = np.array([shape.kind] * k, dtype=object)
    cols["start_x"], cols["start_y"], cols["start_theta"] = start[:, 0].copy(), start[:, 1].copy(), start[:, 2].copy()
    cols["mu"] = np.asarray(mu, dtype=np.float64)
    cols["sensor_seed"] = np.asarray(seed, dtype=np.uint64)
    cols["duration"] = np.full(k, float(st["duration"]))
    cols["success"] = b.reached
    cols["settled_time"] = b.settled_time
    cols["fell"] = b.fell
    cols["faulted"] = b.faulted
    cols["ticks"] = b.ticks.astype(np.int64)
    cols["cycles"] = b.cycles.astype(np.int64)
    for i, name in enumerate(("final_x", "final_y", "final_theta", "final_vx", "final_vy", "final_omega")):
        cols[name] = b.final[:, i].copy()
    cols["final_error_position"] = np.hypot(b.final[:, 0] - goal.x, b.final[:, 1] - goal.y)
    cols["final_error_angle"] = np.abs(np.mod(b.final[:, 2] - goal.theta + np.pi, 2 * np.pi) - np.pi)
    est = getattr(b, "mu_estimate", None)
    if est is not None:
        cols["mu_estimate"] = np.asarray(est, dtype=np.float64)
    return cols


def _open_loop_chunk(st: Mapping[str, Any], g: Mapping[str, Any], shape: Shape, runs: NDArray[np.int64],
                     start: NDArray[np.float64], mu: NDArray[np.float64], threads: int | None) -> dict[str, NDArray[Any]]:
    model = Model(object=Object(shape=shape, mass=float(g["mass"]), mu=float(mu[0]) if len(mu) else _M.object.mu),
                  plate=Plate(), cells_across=_M.cells_across)
    motion = Sinusoid(x_amplitude=float(g["x_amplitude"]), theta_amplitude=float(g["theta_amplitude"]),
                      frequency=float(g["frequency"]), x_phase=float(g["x_phase"]), theta_phase=float(g["theta_phase"]))
    b = simulate_batch(model, motion, start, mu=mu, dt=float(g["dt"]), duration=float(st["duration"]),
                       threads=threads, keep_trajectories=False)
    k = len(runs)
    cols: dict[str, NDArray[Any]] = {"run": np.asarray(runs, dtype=np.int64)}
    for name in OPEN_LOOP_GROUP_PARAMS:
        if name != "shape":
            cols[name] = np.full(k, float(g[name]))
    cols["shape"] = np.array([_shape_json(g["shape"])] * k, dtype=object)
    cols["shape_kind"] = np.array([shape.kind] * k, dtype=object)
    cols["start_x"], cols["start_y"], cols["start_theta"] = start[:, 0].copy(), start[:, 1].copy(), start[:, 2].copy()
    cols["mu"] = np.asarray(mu, dtype=np.float64)
    cols["duration"] = np.full(k, float(st["duration"]))
    fin = b.final
    cols["fell"] = b.fell
    for i, name in enumerate(("final_x", "final_y", "final_theta", "final_vx", "final_vy", "final_omega")):
        cols[name] = fin[:, i].copy()
    cols["displacement_x"] = fin[:, 0] - start[:, 0]
    cols["displacement_y"] = fin[:, 1] - start[:, 1]
    cols["rotation"] = fin[:, 2] - start[:, 2]
    return cols


def _chunk_args(study: Study, c: int) -> tuple[dict[str, Any], NDArray[np.int64], NDArray[np.float64],
                                                NDArray[np.float64], NDArray[np.uint64]]:
    gi, a, b = study.chunks[c]
    return (study.groups[gi], np.arange(a, b, dtype=np.int64), study.start[a:b], study.mu[a:b], study.seed[a:b])


def _pa() -> Any:
    try:
        pa = importlib.import_module("pyarrow")
        importlib.import_module("pyarrow.parquet")
    except ImportError as e:
        raise ImportError("hyperplate.sweep writes Parquet through pyarrow: pip install 'hyperplate[sweep]'") from e
    return pa


def _table(cols: Mapping[str, NDArray[Any]], chunk: int, group: int) -> Any:
    pa = _pa()
    k = len(cols["run"])
    data = {"run": cols["run"], "group": np.full(k, group, dtype=np.int64), "chunk": np.full(k, chunk, dtype=np.int64)}
    data.update({c: v for c, v in cols.items() if c != "run"})
    order = [c for c in INPUT_COLUMNS if c in data] + [c for c in data if c not in INPUT_COLUMNS]
    return pa.table({c: pa.array(data[c]) for c in order})


def _metadata(study: Study) -> dict[bytes, bytes]:
    from . import __version__

    return {
        b"hyperplate.spec": json.dumps(study.spec, sort_keys=True).encode(),
        b"hyperplate.version": str(__version__).encode(),
        b"hyperplate.native_version": str(_native.__version__).encode(),
        b"hyperplate.fingerprint": study.fingerprint.encode(),
        b"hyperplate.runs": str(len(study)).encode(),
    }


def _parts_dir(out: Path) -> Path:
    return out.with_name(out.name + ".parts")


def _done_parts(parts: Path, study: Study) -> dict[int, Path]:
    """Finished chunks of an earlier, interrupted run of the same study."""
    pa = _pa()
    done: dict[int, Path] = {}
    if not parts.is_dir():
        return done
    for p in sorted(parts.glob("chunk-*.parquet")):
        try:
            md = pa.parquet.read_schema(p).metadata or {}
            c = int(p.stem.split("-")[1])
        except Exception:  # a part cut short by a crash: redo it
            continue
        if md.get(b"hyperplate.fingerprint") == study.fingerprint.encode() and 0 <= c < len(study.chunks):
            done[c] = p
    return done


def _write_part(parts: Path, c: int, table: Any, study: Study) -> None:
    pa = _pa()
    tmp = parts / f".chunk-{c:06d}.parquet.tmp"
    pa.parquet.write_table(table.replace_schema_metadata(_metadata(study)), tmp)
    os.replace(tmp, parts / f"chunk-{c:06d}.parquet")  # atomic: a part is whole or absent


def _ray_runner(address: str | None, num_cpus: int | None, max_retries: int,
                runtime_env: dict[str, Any] | None) -> tuple[Any, Any]:
    ray = importlib.import_module("ray")

    if not ray.is_initialized():
        kw: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False}
        if address is not None:
            kw["address"] = address
        elif num_cpus is not None:
            kw["num_cpus"] = num_cpus
        if runtime_env is not None:
            kw["runtime_env"] = runtime_env
        ray.init(**kw)
    remote = ray.remote(num_cpus=1, max_retries=max_retries, retry_exceptions=False)(_remote_chunk)
    return ray, remote


def _remote_chunk(spec: dict[str, Any], group: dict[str, Any], runs: NDArray[np.int64], start: NDArray[np.float64],
                  mu: NDArray[np.float64], seed: NDArray[np.uint64]) -> dict[str, NDArray[Any]]:
    # One CPU per task: the batch runs on one thread (the result does not depend on it).
    return run_chunk(spec, group, runs, start, mu, seed, threads=1)


def run_sweep(
    spec: Mapping[str, Any] | Study,
    out: str | os.PathLike[str],
    *,
    backend: str = "auto",
    address: str | None = None,
    num_cpus: int | None = None,
    threads: int | None = None,
    max_retries: int = 3,
    runtime_env: dict[str, Any] | None = None,
    resume: bool = True,
    progress: bool | None = None,
    on_chunk: Callable[[int], None] | None = None,
) -> Any:
    """Runs a study and writes it to ``out`` (Parquet); returns the
    :class:`pyarrow.Table` (rows in run order).

    Args:
        spec: a spec dict (see the module docs) or a planned :class:`Study`.
        out: the Parquet file; finished chunks go to ``OUT.parts/`` first.
        backend: ``"threads"``, ``"ray"`` or ``"auto"`` (Ray when installed
            and ``address`` is given or Ray is initialised, else threads).
        address: a Ray cluster (``"auto"``, ``"ray://host:10001"``); ``None``
            starts a local instance (with ``num_cpus``) unless connected.
        threads: Rust threads per chunk for the thread backend (default all cores).
        max_retries: Ray retries of a chunk whose worker died.
        runtime_env: passed to ``ray.init`` (e.g. to install hyperplate on a cluster).
        resume: reuse finished chunks of an interrupted run of the same spec.
        progress: a tqdm bar over the runs (see :mod:`hyperplate._progress`).
        on_chunk: called with each chunk index as it is written (for monitoring).
    """
    pa = _pa()
    study = spec if isinstance(spec, Study) else plan_study(spec)
    out = Path(out)
    parts = _parts_dir(out)
    parts.mkdir(parents=True, exist_ok=True)
    done = _done_parts(parts, study) if resume else {}
    if not resume:
        for p in parts.glob("chunk-*.parquet"):
            p.unlink()
    todo = [c for c in range(len(study.chunks)) if c not in done]
    size = {c: study.chunks[c][2] - study.chunks[c][1] for c in range(len(study.chunks))}
    if backend == "auto":
        try:
            ray = importlib.import_module("ray")
            backend = "ray" if (address is not None or ray.is_initialized()) else "threads"
        except ImportError:
            backend = "threads"
    if backend not in ("threads", "ray"):
        raise PlateTypeError(f"backend: expected 'threads', 'ray' or 'auto', got {backend!r}")
    spec_d = study.spec
    with Bar(len(study), "sweep", "run", progress, initial=sum(size[c] for c in done)) as bar:
        def finish(c: int, cols: dict[str, NDArray[Any]]) -> None:
            _write_part(parts, c, _table(cols, c, study.chunks[c][0]), study)
            bar.update(size[c])
            if on_chunk is not None:
                on_chunk(c)

        if backend == "threads":
            for c in todo:
                finish(c, run_chunk(spec_d, *_chunk_args(study, c), threads=threads))
        else:
            ray, remote = _ray_runner(address, num_cpus, max_retries, runtime_env)
            spec_ref = ray.put(spec_d)
            pending = {remote.remote(spec_ref, *_chunk_args(study, c)): c for c in todo}
            while pending:
                ready, _ = ray.wait(list(pending), num_returns=1)
                for ref in ready:
                    c = pending.pop(ref)
                    finish(c, ray.get(ref))
    tables = [pa.parquet.read_table(parts / f"chunk-{c:06d}.parquet") for c in range(len(study.chunks))]
    table = pa.concat_tables([t.replace_schema_metadata(None) for t in tables], promote_options="default")
    table = table.sort_by("run").replace_schema_metadata(_metadata(study))
    tmp = out.with_name(out.name + ".tmp")
    pa.parquet.write_table(table, tmp)
    os.replace(tmp, out)
    for p in parts.glob("chunk-*.parquet"):
        p.unlink()
    try:
        parts.rmdir()
    except OSError:
        pass
    return table


def read_spec(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The spec stored in a sweep's Parquet output."""
    md = _pa().parquet.read_schema(path).metadata or {}
    spec: dict[str, Any] = json.loads(md[b"hyperplate.spec"])
    return spec


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m hyperplate.sweep SPEC.toml --out results.parquet``."""
    ap = argparse.ArgumentParser(prog="python -m hyperplate.sweep", description="Run a hyperplate parameter study.")
    ap.add_argument("spec", help="the study spec (TOML)")
    ap.add_argument("--out", required=True, help="the Parquet output (finished chunks in OUT.parts/ until done)")
    ap.add_argument("--backend", default="auto", choices=["auto", "threads", "ray"])
    ap.add_argument("--address", default=None, help="a Ray cluster address ('auto', 'ray://host:10001')")
    ap.add_argument("--num-cpus", type=int, default=None, help="CPUs of a local Ray instance")
    ap.add_argument("--threads", type=int, default=None, help="Rust threads per chunk (thread backend)")
    ap.add_argument("--no-resume", action="store_true", help="redo chunks finished by an earlier run")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = ap.parse_args(argv)
    spec = load_spec(args.spec)
    t0 = time.perf_counter()
    table = run_sweep(spec, args.out, backend=args.backend, address=args.address, num_cpus=args.num_cpus,
                      threads=args.threads, resume=not args.no_resume, progress=False if args.no_progress else None)
    wall = time.perf_counter() - t0
    n = table.num_rows
    ok = float(np.mean(table.column("success").to_numpy(zero_copy_only=False))) if n else math.nan
    print(f"{n} runs in {wall:.1f} s -> {args.out} (success rate {ok:.3f})", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
