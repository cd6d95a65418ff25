"""Fitting the friction coefficient μ (and μ_s where the data tell it) to
logged plate motion and observed object poses.

The fit itself is plate-core's (``plate_core::fit``; the same code as
``plate-ctl fit-friction LOG``): the model is replayed under the logged plate
motion from rest at the observed pose, in windows cut at the plate's rests,
and compared with every observed pose at its capture tick. μ maximises the
Gaussian likelihood of the poses with both noise levels (position, heading)
estimated from the residuals; its confidence interval is the
likelihood-ratio one. The replays run in Rust, in parallel batches, with the
GIL released.

::

    fit = hyperplate.fit_friction("runs/paper.mcap", hyperplate.Model.paper_disk())
    fit.mu, fit.mu_interval      # the estimate and its 95 % interval
    print(fit)                   # the same report as plate-ctl fit-friction
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _native
from ._conv import float_array, integer, real
from ._errors import OutOfRangeError, PlateTypeError
from .model import Model

__all__ = ["FitData", "FrictionFit", "fit_friction"]

# the keywords' defaults are plate-core's (FitOptions::default())
_D = _native.fit_defaults()


@dataclass(frozen=True, eq=False)
class FitData:
    """Plate motion and observed poses, as arrays.

    Attributes:
        plate: the plate's state at the END of each step, shape ``(n, 6)``
            (X, Ẋ, Ẍ, Θ, Θ̇, Θ̈ in SI, as :data:`hyperplate.PLATE_FIELDS`):
            row ``k`` drives the step from ``k·dt`` to ``(k+1)·dt``. For a
            :class:`hyperplate.Rollout` ``r`` that is ``r.plate[1:]``.
        tick: the capture tick of each observed pose, shape ``(m,)``,
            non-decreasing, each at most ``n``: pose ``i`` shows the object
            at time ``tick[i]·dt``.
        pose: observed (x [m], y [m], θ [rad]), shape ``(m, 3)``.
        dt: the step [s] (1 ms for a control-binary log).
    """

    plate: NDArray[np.float64]
    tick: NDArray[np.uint64]
    pose: NDArray[np.float64]
    dt: float = 1e-3

    def __post_init__(self) -> None:
        plate = float_array("FitData.plate", self.plate, 2, 6)
        pose = float_array("FitData.pose", self.pose, 2, 3)
        tick = np.asarray(self.tick)
        if tick.ndim != 1 or not np.issubdtype(tick.dtype, np.integer):
            raise PlateTypeError(f"FitData.tick: expected a 1-D integer array, got {tick.dtype} of shape {tick.shape}")
        if len(tick) and tick.min() < 0:
            i = int(np.argmin(tick))
            err = OutOfRangeError(f"FitData.tick[{i}] = {tick[i]} is out of range: expected a tick >= 0")
            err.name, err.value, err.expected = "FitData.tick", float(tick[i]), "a tick >= 0"
            raise err
        if len(tick) != len(pose):
            raise PlateTypeError(f"FitData: {len(tick)} ticks but {len(pose)} poses; give one tick per pose")
        object.__setattr__(self, "plate", plate)
        object.__setattr__(self, "pose", pose)
        object.__setattr__(self, "tick", np.ascontiguousarray(tick, dtype=np.uint64))
        object.__setattr__(self, "dt", real("FitData.dt", self.dt))


@dataclass(frozen=True, eq=False)
class FrictionFit:
    """The fitted friction.

    Attributes:
        mu: the kinetic coefficient μ.
        mu_interval: its likelihood-ratio interval ``(low, high)`` at
            :attr:`confidence`.
        confidence: the interval's level (0.95 by default).
        static: ``"fitted"`` (the data show μ_s > μ), ``"not_separable"``
            (they cannot tell μ_s from μ) or ``"not_searched"``.
        mu_static: μ_s when ``static == "fitted"``, else ``None``.
        mu_static_interval: its interval, or ``None``.
        mu_static_upper_bound: the largest μ_s the data allow (``None``:
            no break-away from rest bounds it).
        static_improvement: how much −2 log L falls with the best μ_s
            against μ_s = μ.
        sigma_position: position noise estimated from the residuals [m].
        sigma_angle: heading noise estimated from the residuals [rad].
        rms_position, rms_angle: RMS residual of the fitted replay [m], [rad].
        residuals: observed − replayed for every pose, ``(m, 3)`` (each
            replay window's constant offset removed).
        frames, windows, slip_steps, steps, replays: poses compared, replay
            windows, sliding steps of the fitted replay, plate steps, and
            replays the search ran.
        summary: the printed report (as ``plate-ctl fit-friction``).
    """

    mu: float
    mu_interval: tuple[float, float]
    confidence: float
    static: str
    mu_static: float | None
    mu_static_interval: tuple[float, float] | None
    mu_static_upper_bound: float | None
    static_improvement: float | None
    sigma_position: float
    sigma_angle: float
    rms_position: float
    rms_angle: float
    residuals: NDArray[np.float64]
    frames: int
    windows: int
    slip_steps: int
    steps: int
    replays: int
    summary: str

    def __str__(self) -> str:
        return self.summary

    def __repr__(self) -> str:
        lo, hi = self.mu_interval
        return f"FrictionFit(mu={self.mu:.4f}, mu_interval=({lo:.4f}, {hi:.4f}), static={self.static!r})"


def fit_friction(
    data: str | os.PathLike[str] | FitData,
    model: Model,
    *,
    mu_range: tuple[float, float] = tuple(_D["mu_range"]),
    confidence_threshold: float = float(_D["confidence_threshold"]),
    min_quiet_steps: int = int(_D["min_quiet_steps"]),
    fit_static: bool = bool(_D["fit_static"]),
    threads: int | None = None,
) -> FrictionFit:
    """Fit μ (and μ_s where the data can tell it) of ``model``'s object.

    Args:
        data: a control-binary MCAP log (path), or :class:`FitData` arrays.
        model: the plant; everything but its μ (shape, mass, COM height,
            plate, gravity, resolution) is taken as known.
        mu_range: the μ searched ``(min, max)``; μ_s is searched up to max.
        confidence_threshold: the likelihood-ratio threshold of the interval
            (the χ²₁ quantile: 3.84 for 95 %).
        min_quiet_steps: shortest plate rest (level and still) at which the
            log is cut into a new replay window [steps].
        fit_static: whether to look for μ_s > μ.
        threads: replays run in parallel (default: all cores); the result
            does not depend on it.

    Returns:
        A :class:`FrictionFit`.

    Raises:
        FitError: the data cannot tell μ (no sliding, too small an effect
            against the noise, an interval open on one side, too few poses,
            inconsistent arrays); ``err.kind`` says which, the message why.
        LogError, LogNotFoundError: the file is not a readable log.
        PlateTypeError, OutOfRangeError: a bad argument.
    """
    if not isinstance(model, Model):
        raise PlateTypeError(f"model: expected a hyperplate.Model, got {type(model).__name__}")
    if not (isinstance(mu_range, tuple) and len(mu_range) == 2):
        raise PlateTypeError(f"mu_range: expected a (min, max) tuple, got {mu_range!r}")
    rng = (real("mu_range[0]", mu_range[0]), real("mu_range[1]", mu_range[1]))
    c = real("confidence_threshold", confidence_threshold)
    quiet = integer("min_quiet_steps", min_quiet_steps)
    if quiet < 1:
        err = OutOfRangeError(f"min_quiet_steps = {quiet} is out of range: expected at least 1")
        err.name, err.value, err.expected = "min_quiet_steps", float(quiet), "at least 1"
        raise err
    if not isinstance(fit_static, bool):
        raise PlateTypeError(f"fit_static: expected a bool, got {type(fit_static).__name__}")
    n_threads = _native.default_threads() if threads is None else integer("threads", threads)
    n_threads = max(1, n_threads)
    out: dict[str, Any]
    if isinstance(data, FitData):
        out = _native.fit_friction_arrays(
            model, data.plate, data.tick, data.pose, data.dt, rng, c, quiet, fit_static, n_threads
        )
    elif isinstance(data, (str, os.PathLike)):
        out = _native.fit_friction_log(model, os.fspath(data), rng, c, quiet, fit_static, n_threads)
    else:
        raise PlateTypeError(
            f"data: expected a log path or a hyperplate.FitData, got {type(data).__name__}"
        )
    return FrictionFit(**out)

