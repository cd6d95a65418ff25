"""Tidy tables of results (optional extras: ``pip install 'hyperplate[tidy]'``).

Importing :mod:`hyperplate` attaches these as methods:

- ``Run.to_pandas()`` / ``Run.to_arrow()``: one row per tick (``t``,
  ``tick``, the plate's :data:`~hyperplate.PLATE_FIELDS`, the object's
  :data:`~hyperplate.OBJECT_FIELDS`, ``mode``, ``fault``, ``status`` as names);
- ``Rollout.to_pandas()`` / ``to_arrow()``: one row per sample;
- ``BatchRun.to_pandas()`` / ``to_arrow()``: one row per run (inputs and
  outcomes: ``mu``, ``seed``, ``success``, ``settled_time``, ``fell``, ...,
  ``final_x`` ...);
- ``BatchRollout.to_pandas()`` / ``to_arrow()``: long format, one row per
  rollout and sample (``rollout``, ``t``, ``mu``, the object's fields,
  ``status``);
- ``Channel.to_pandas()`` and ``LogData.to_pandas()`` (a dict of DataFrames
  by topic), which :func:`hyperplate.read_log` returns with ``as_pandas=True``.

pandas and pyarrow are imported only when called; a missing one raises an
``ImportError`` that names the extra.
"""

from __future__ import annotations

import importlib
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _native
from .control import FAULT_NAMES, BatchRun, Run
from .log import Channel, LogData
from .simulate import OBJECT_FIELDS, BatchRollout, Rollout
from .trajectory import PLATE_FIELDS

__all__ = ["columns", "to_pandas", "to_arrow", "attach"]

_STATUS = np.asarray(_native.CONTACT_STATUS_NAMES)
_MODE = np.asarray(_native.MODE_NAMES)
_FAULT = np.asarray(FAULT_NAMES)


def _run_cols(r: Run) -> dict[str, NDArray[Any]]:
    c: dict[str, NDArray[Any]] = {"t": r.t, "tick": r.tick}
    c.update({n: r.plate[:, i] for i, n in enumerate(PLATE_FIELDS)})
    c.update({n: r.object[:, i] for i, n in enumerate(OBJECT_FIELDS)})
    c["mode"] = _MODE[r.mode]
    c["fault"] = _FAULT[r.fault]
    c["status"] = _STATUS[r.status]
    return c


def _rollout_cols(r: Rollout) -> dict[str, NDArray[Any]]:
    c: dict[str, NDArray[Any]] = {"t": r.t}
    c.update({n: r.plate[:, i] for i, n in enumerate(PLATE_FIELDS)})
    c.update({n: r.object[:, i] for i, n in enumerate(OBJECT_FIELDS)})
    c["status"] = _STATUS[r.status]
    return c


def _batch_run_cols(b: BatchRun) -> dict[str, NDArray[Any]]:
    n = len(b)
    c: dict[str, NDArray[Any]] = {
        "run": np.arange(n, dtype=np.int64),
        "goal_x": np.full(n, b.goal.x), "goal_y": np.full(n, b.goal.y), "goal_theta": np.full(n, b.goal.theta),
        "mu": b.mu, "seed": b.seed, "success": b.reached, "settled_time": b.settled_time,
        "settled_tick": b.settled_tick, "ticks": b.ticks, "fell": b.fell, "faulted": b.faulted, "cycles": b.cycles,
    }
    c.update({f"final_{k}": b.final[:, i] for i, k in enumerate(OBJECT_FIELDS)})
    est = getattr(b, "mu_estimate", None)
    if est is not None:
        c["mu_estimate"] = np.asarray(est)
    return c


def _batch_rollout_cols(b: BatchRollout) -> dict[str, NDArray[Any]]:
    n_roll, n_s = b.object.shape[0], b.object.shape[1]
    kept = n_s == len(b.t)
    t = b.t if kept else b.t[-1:] if len(b.t) else np.zeros(n_s)
    c: dict[str, NDArray[Any]] = {
        "rollout": np.repeat(np.arange(n_roll, dtype=np.int64), n_s),
        "t": np.tile(t, n_roll),
        "mu": np.repeat(b.mu, n_s),
    }
    flat = b.object.reshape(n_roll * n_s, 6)
    c.update({n: flat[:, i] for i, n in enumerate(OBJECT_FIELDS)})
    c["status"] = _STATUS[b.status.reshape(-1)]
    return c


def _channel_cols(ch: Channel) -> dict[str, NDArray[Any]]:
    c: dict[str, NDArray[Any]] = {"time_s": ch.time, "log_time_ns": ch.log_time_ns}
    c.update(dict(ch.columns))
    return c


def columns(obj: Any) -> dict[str, NDArray[Any]]:
    """The tidy columns of a :class:`~hyperplate.Run`, ``Rollout``,
    ``BatchRun``, ``BatchRollout`` or log ``Channel``, as numpy arrays."""
    if isinstance(obj, Run):
        return _run_cols(obj)
    if isinstance(obj, BatchRun):
        return _batch_run_cols(obj)
    if isinstance(obj, BatchRollout):
        return _batch_rollout_cols(obj)
    if isinstance(obj, Rollout):
        return _rollout_cols(obj)
    if isinstance(obj, Channel):
        return _channel_cols(obj)
    raise TypeError(f"no tidy table for {type(obj).__name__}")


def _pandas() -> Any:
    try:
        pandas = importlib.import_module("pandas")
    except ImportError as e:
        raise ImportError("to_pandas needs pandas: pip install 'hyperplate[tidy]'") from e
    return pandas


def _pyarrow() -> Any:
    try:
        pyarrow = importlib.import_module("pyarrow")
    except ImportError as e:
        raise ImportError("to_arrow needs pyarrow: pip install 'hyperplate[tidy]'") from e
    return pyarrow


def to_pandas(obj: Any) -> Any:
    """A :class:`pandas.DataFrame` of the tidy columns of ``obj``."""
    pd = _pandas()
    return pd.DataFrame(columns(obj))


def to_arrow(obj: Any) -> Any:
    """A :class:`pyarrow.Table` of the tidy columns of ``obj``."""
    pa = _pyarrow()
    return pa.table({k: pa.array(v) for k, v in columns(obj).items()})


def _log_to_pandas(log: LogData) -> dict[str, Any]:
    """One DataFrame per channel, by topic."""
    return {topic: to_pandas(ch) for topic, ch in log.channels.items()}


def attach() -> None:
    """Adds ``to_pandas``/``to_arrow`` to the result classes (done on import)."""
    methods: list[tuple[type, str, Any]] = [(Channel, "to_pandas", to_pandas), (LogData, "to_pandas", _log_to_pandas)]
    for kind in (Run, Rollout, BatchRun, BatchRollout):
        methods += [(kind, "to_pandas", to_pandas), (kind, "to_arrow", to_arrow)]
    for cls, name, fn in methods:
        setattr(cls, name, fn)


attach()
