"""Progress bars on the batch calls: :func:`hyperplate.run_batch` and
:func:`hyperplate.simulate_batch` take ``progress=`` (see
:mod:`hyperplate._progress`; by default a bar on a terminal when the batch
is long, about a second of work or more).

With a bar, the batch is cut into about 50 slices run one after the other
(each still on all threads, GIL released). Every run or rollout is
independent and bit-identical whatever batch it is in, so the result is the
same as one call, bit for bit.
"""

from __future__ import annotations

import functools
import inspect
from collections.abc import Callable
from dataclasses import fields, replace
from typing import Any

import numpy as np

from . import _progress
from .control import TICK_S, BatchRun, SensorModel
from .simulate import BatchRollout

# Work (plant ticks, summed over the batch) from which a bar is shown by
# default: about a second at the ~1 µs per tick of a closed-loop run.
_AUTO_TICKS = 2_000_000
_SLICES = 50


def _show(progress: bool | None, ticks: float) -> bool:
    if progress is False:
        return False
    if progress is None and ticks < _AUTO_TICKS:
        return False
    return _progress.enabled(progress)


def _bounds(n: int) -> list[tuple[int, int]]:
    step = max(1, -(-n // _SLICES))
    return [(a, min(a + step, n)) for a in range(0, n, step)]


def _merge_runs(parts: list[BatchRun]) -> BatchRun:
    first = parts[0]
    changes: dict[str, Any] = {}
    for f in fields(first):
        v = getattr(first, f.name)
        if isinstance(v, np.ndarray) and v.ndim >= 1 and len(v) == len(first):
            changes[f.name] = np.concatenate([getattr(p, f.name) for p in parts])
        elif f.name == "runs" and v is not None:
            changes[f.name] = [r for p in parts for r in (p.runs or [])]
    return replace(first, **changes)


def _merge_rollouts(parts: list[BatchRollout]) -> BatchRollout:
    first = parts[0]
    return replace(first, object=np.concatenate([p.object for p in parts]),
                   status=np.concatenate([p.status for p in parts]), mu=np.concatenate([p.mu for p in parts]))


def _add_progress(wrapper: Callable[..., Any], fn: Callable[..., Any]) -> None:
    """The wrapper's signature and docs: ``fn``'s plus ``progress``."""
    sig = inspect.signature(fn)
    extra = inspect.Parameter("progress", inspect.Parameter.KEYWORD_ONLY, default=None, annotation="bool | None")
    wrapper.__dict__["__signature__"] = sig.replace(parameters=[*sig.parameters.values(), extra])
    wrapper.__doc__ = (fn.__doc__ or "") + (
        "\n\n    progress: a tqdm progress bar over the batch (default: on a terminal for\n"
        "        a long batch; ``HYPERPLATE_PROGRESS=0`` switches bars off). The\n"
        "        result is the same bit for bit.\n"
    )


def progress_run_batch(fn: Callable[..., BatchRun]) -> Callable[..., BatchRun]:
    """``fn`` (``control.run_batch``) with a ``progress=`` keyword."""

    @functools.wraps(fn)
    def run_batch(model: Any, goal: Any, initial: Any, *, progress: bool | None = None, **kw: Any) -> BatchRun:
        init = np.asarray(initial)
        n = len(init) if init.ndim == 2 else 0
        ticks = n * float(kw.get("duration", 20.0)) / TICK_S
        if n < 2 or not _show(progress, ticks):
            return fn(model, goal, initial, **kw)
        mu = kw.pop("mu", None)
        seed = kw.pop("seed", None)
        if seed is None:  # run_batch's default, made explicit so slices keep it
            sensor = kw.get("sensor") or SensorModel()
            seed = (np.uint64(sensor.seed) + np.arange(n, dtype=np.uint64)).astype(np.uint64)
        mu_a = None if mu is None else np.asarray(mu)
        seed_a = np.asarray(seed)
        parts = []
        with _progress.Bar(n, "run_batch", "run", True) as bar:
            for a, b in _bounds(n):
                m = None if mu_a is None or mu_a.ndim == 0 else mu_a[a:b]
                parts.append(fn(model, goal, init[a:b], mu=m if m is not None else mu, seed=seed_a[a:b], **kw))
                bar.update(b - a)
        return _merge_runs(parts)

    _add_progress(run_batch, fn)
    return run_batch


def progress_simulate_batch(fn: Callable[..., BatchRollout]) -> Callable[..., BatchRollout]:
    """``fn`` (``simulate.simulate_batch``) with a ``progress=`` keyword."""

    @functools.wraps(fn)
    def simulate_batch(model: Any, trajectory: Any, initial: Any, *, progress: bool | None = None,
                       **kw: Any) -> BatchRollout:
        init = np.asarray(initial)
        n = len(init) if init.ndim == 2 else 0
        steps = kw.get("steps")
        if steps is None:
            steps = float(kw.get("duration") or 0.0) / float(kw.get("dt", TICK_S))
        if n < 2 or not _show(progress, n * float(steps)):
            return fn(model, trajectory, initial, **kw)
        mu = kw.pop("mu", None)
        mu_a = None if mu is None else np.asarray(mu)
        parts = []
        with _progress.Bar(n, "simulate_batch", "rollout", True) as bar:
            for a, b in _bounds(n):
                m = mu if mu_a is None or mu_a.ndim == 0 else mu_a[a:b]
                parts.append(fn(model, trajectory, init[a:b], mu=m, **kw))
                bar.update(b - a)
        return _merge_rollouts(parts)

    _add_progress(simulate_batch, fn)
    return simulate_batch
