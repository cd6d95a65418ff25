"""Closed loop: the paper's goal-set scheme (Fig. 9: rotate, then x, then y,
with feedback and re-entry) run by the core's deterministic 1 kHz controller
against the plant model and a vision sensor model.

- :func:`run`: one closed-loop run towards a goal → :class:`Run` (the
  trajectory, the controller's mode per tick, whether and when the goal was
  reached, the frames the controller saw, the events);
- :func:`plan`: the same with an ideal sensor by default, for planning: the
  commanded plate motion is :meth:`Run.plate_trajectory`, a
  :class:`~hyperplate.SampledTrajectory` that :func:`~hyperplate.simulate`
  can replay;
- :func:`run_batch`: many runs (a Monte Carlo over the plant's μ, the start
  and the sensor's noise seed) in parallel in Rust → :class:`BatchRun`.

Everything is SI (m, rad, s). Each controller tick is 1 ms; sample ``k`` of a
run is the state at the *end* of tick ``k`` (time ``(k + 1) · 1 ms``).
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _native
from ._conv import float_array, fmt, i64, integer, real
from ._errors import PlateTypeError
from .model import Model, ObjectState
from .simulate import (
    ContactStatus,
    _Columns,
    _initial_batch,
    _mu_batch,
    default_threads,
)
from .trajectory import SampledTrajectory

__all__ = [
    "Mode",
    "Limits",
    "SensorModel",
    "Tolerance",
    "Goal",
    "Axes",
    "RunEvents",
    "Run",
    "BatchRun",
    "run",
    "plan",
    "run_batch",
    "Primitive",
    "primitive",
]

_D = _native.control_defaults()
TICK_S: float = float(_D["dt"])
"""The controller's tick [s] (1 ms)."""

Axes = Literal["all", "x", "y", "theta"]

#: Which goal-set controller a run uses: ``"predictive"`` plans each plate
#: segment on its own copy of the model and estimates μ online
#: (``plate_core::control::PredictiveController``); ``"paper"`` is the
#: paper's Fig. 9 scheme (``plate_core::control::Controller``).
ControllerKind = Literal["predictive", "paper"]


def tuning_defaults(controller: ControllerKind = "paper") -> dict[str, float]:
    """Every tuning field of a controller and its default, by the Rust field
    name (``PredictiveTuning`` for ``"predictive"``, with the input-check,
    goal-region and fault-braking fields it shares with the paper's
    ``Tuning``; ``Tuning`` for ``"paper"``). Pass a dict of overrides as
    ``tuning=`` to :func:`run`, :func:`plan` or :func:`run_batch`.

    Raises:
        PlateTypeError: an unknown controller.
    """
    if not isinstance(controller, str):
        raise PlateTypeError(f"controller: expected 'predictive' or 'paper', got {type(controller).__name__}")
    return dict(_native.tuning_defaults(controller))
"""Which axes a goal drives: ``"all"`` (the Fig. 9 scheme), or one alone
(``"x"``: the Fig. 13 experiment, ``"y"``: Fig. 15, ``"theta"``)."""


_MODE_CODE: dict[str, int] = {name: code for code, name in enumerate(_native.MODE_NAMES)}
"""plate-core's mode codes (``Mode::code``/``Mode::name``), the one table."""


class Mode(enum.IntEnum):
    """The controller's mode (the codes in :attr:`Run.mode`); wraps
    ``plate_core::control::Mode``, whose ``code()`` gives the values."""

    IDLE = _MODE_CODE["idle"]
    """No goal: the plate is held level at rest."""
    ROTATE = _MODE_CODE["rotate"]
    """Fig. 9 step 1: a rotation cycle (eq. 15)."""
    TRANSLATE_X = _MODE_CODE["translate_x"]
    """Fig. 9 step 2: an x-translation cycle (eq. 13)."""
    TRANSLATE_Y = _MODE_CODE["translate_y"]
    """Fig. 9 step 3: a y-translation cycle (eq. 14)."""
    HOLD = _MODE_CODE["hold"]
    """Between cycles: plate level at rest while the pose estimate settles."""
    DONE = _MODE_CODE["done"]
    """The estimate is inside the goal tolerance; the pose is watched."""
    FAULT = _MODE_CODE["fault"]
    """Latched fault: the plate returns to level and rest (see :attr:`Run.fault`)."""


FAULT_NAMES: tuple[str, ...] = tuple(_native.FAULT_NAMES)
"""Fault reason names by code (:attr:`Run.fault`); code 0 is no fault."""


def _check_fields(obj: Any, names: Sequence[str]) -> None:
    cls = type(obj).__name__
    for n in names:
        object.__setattr__(obj, n, real(f"{cls}.{n}", getattr(obj, n)))


@dataclass(frozen=True, repr=False)
class Limits:
    """Actuator limits of the plate's two axes (magnitudes, SI). The
    controller never commands beyond them. Defaults are the core's (an
    assumption of paper-like hardware: the paper gives none).

    Args:
        x_stroke: largest |X| [m]. x_speed: largest |Ẋ| [m/s].
        x_accel: largest |Ẍ| [m/s²] (must exceed μg for x-sliding, eq. 1).
        theta_stroke: largest |Θ| [rad] (must exceed atan μ for y-sliding, eq. 2).
        theta_speed: largest |Θ̇| [rad/s]. theta_accel: largest |Θ̈| [rad/s²].
    """

    x_stroke: float = float(_D["x_stroke"])
    x_speed: float = float(_D["x_speed"])
    x_accel: float = float(_D["x_accel"])
    theta_stroke: float = float(_D["theta_stroke"])
    theta_speed: float = float(_D["theta_speed"])
    theta_accel: float = float(_D["theta_accel"])

    _FIELDS = ("x_stroke", "x_speed", "x_accel", "theta_stroke", "theta_speed", "theta_accel")

    def __post_init__(self) -> None:
        _check_fields(self, self._FIELDS)
        _native.check_limits(self)

    def __repr__(self) -> str:
        return "Limits(" + ", ".join(f"{n}={fmt(getattr(self, n))}" for n in self._FIELDS) + ")"


@dataclass(frozen=True, repr=False)
class SensorModel:
    """The vision sensor: pose frames at a rate, with latency, Gaussian
    noise and dropouts, drawn from an explicit seed (bit-identical runs).

    Args:
        rate_hz: frame rate [Hz] (≤ 1000, the tick rate).
        latency: capture-to-delivery delay [s] (rounded to whole ticks).
        sigma_position: standard deviation of the x, y noise [m].
        sigma_angle: standard deviation of the heading noise [rad].
        dropout_probability: probability that a frame is lost, in [0, 1).
        seed: seed of the noise and dropout generator (0 ≤ seed < 2⁶⁴).
    """

    rate_hz: float = float(_D["rate_hz"])
    latency: float = float(_D["latency"])
    sigma_position: float = float(_D["sigma_position"])
    sigma_angle: float = float(_D["sigma_angle"])
    dropout_probability: float = float(_D["dropout_probability"])
    seed: int = int(_D["seed"])

    _FIELDS = ("rate_hz", "latency", "sigma_position", "sigma_angle", "dropout_probability")

    def __post_init__(self) -> None:
        _check_fields(self, self._FIELDS)
        seed = integer("SensorModel.seed", self.seed)
        if not 0 <= seed < 2**64:
            from ._errors import ControlParamError

            err = ControlParamError(f"sensor seed = {seed} is out of range: allowed 0 ..= 2**64 - 1")
            err.name, err.value, err.min, err.max = "sensor seed", float(seed), 0.0, float(2**64 - 1)
            err.expected = "0 ..= 2**64 - 1"
            raise err
        object.__setattr__(self, "seed", seed)
        _native.check_sensor(self)

    @classmethod
    def ideal(cls, seed: int = int(_D["seed"])) -> SensorModel:
        """A perfect sensor: a frame every tick, no latency, no noise, no dropouts."""
        return cls(rate_hz=1.0 / TICK_S, latency=0.0, sigma_position=0.0, sigma_angle=0.0, seed=seed)

    def __repr__(self) -> str:
        return "SensorModel(" + ", ".join(f"{n}={fmt(getattr(self, n))}" for n in self._FIELDS) + f", seed={self.seed})"


@dataclass(frozen=True, repr=False)
class Tolerance:
    """Goal tolerance: the goal counts as reached when |x − x_G|, |y − y_G|
    ≤ ``position`` [m] and |θ − θ_G| ≤ ``angle`` [rad] on every driven axis."""

    position: float = float(_D["tolerance_position"])
    angle: float = float(_D["tolerance_angle"])

    def __post_init__(self) -> None:
        _check_fields(self, ("position", "angle"))

    def __repr__(self) -> str:
        return f"Tolerance(position={fmt(self.position)}, angle={fmt(self.angle)})"


@dataclass(frozen=True, repr=False)
class Goal:
    """A goal pose: centre of mass (x, y) [m] and heading θ [rad] in Σm
    (θ is compared modulo 2π)."""

    x: float
    y: float
    theta: float = 0.0

    def __post_init__(self) -> None:
        _check_fields(self, ("x", "y", "theta"))

    @classmethod
    def from_mm_deg(cls, x_mm: float, y_mm: float, theta_deg: float = 0.0) -> Goal:
        """A goal in the paper's units, e.g. ``Goal.from_mm_deg(70, 20, 120)``."""
        return cls(real("x_mm", x_mm) * 1e-3, real("y_mm", y_mm) * 1e-3, np.deg2rad(real("theta_deg", theta_deg)))

    def __repr__(self) -> str:
        return f"Goal(x={fmt(self.x)}, y={fmt(self.y)}, theta={fmt(self.theta)})"


@dataclass(frozen=True)
class RunEvents:
    """Events of a run, in tick order (arrays of equal length).

    Attributes:
        tick: tick index at whose end the event was seen.
        t: the time [s] (``(tick + 1) · 1 ms``).
        kind: ``"reached"``, ``"left"``, ``"fell"``, ``"lift_off"``,
            ``"fault"`` or ``"mode"``.
        detail: the new mode's name for ``"mode"``, the fault reason for
            ``"fault"``, else empty.
    """

    tick: NDArray[np.uint64]
    t: NDArray[np.float64]
    kind: NDArray[np.str_]
    detail: NDArray[np.str_]

    def __len__(self) -> int:
        return len(self.tick)

    def of(self, kind: str) -> NDArray[np.float64]:
        """Times [s] of the events of one kind."""
        t: NDArray[np.float64] = self.t[self.kind == kind]
        return t


def _str_array(v: list[str]) -> NDArray[np.str_]:
    return np.asarray(v, dtype=str) if len(v) else np.zeros(0, dtype="<U1")


@dataclass(frozen=True, repr=False, eq=False)
class Run(_Columns):
    """One closed-loop run.

    Attributes:
        goal: the goal; initial: the initial object state.
        tick: tick index of each sample, shape ``(n,)``.
        t: time at the end of each tick [s].
        plate: plate state the plant used (= the set-point: ideal actuators),
            shape ``(n, 6)``, columns :data:`~hyperplate.PLATE_FIELDS`.
        object: true object state at the end of each tick, ``(n, 6)``.
        mode: :class:`Mode` code per tick; fault: fault code per tick
            (index into :data:`FAULT_NAMES`, 0 = none).
        status: :class:`~hyperplate.ContactStatus` code per tick.
        frames_tick, frames_capture_tick, frames: the vision frames the
            controller received: delivery tick, capture tick, and (x, y, θ),
            shape ``(f, 3)``.
        events: :class:`RunEvents`.
        ticks: ticks run; settled_tick: first tick from which the true state
            stayed inside the tolerance to the end, or ``None``.
        final: final true object state ``(6,)``; cycles: primitive cycles
            (paper scheme) or segments (predictive) started.
        mu_estimate: the controller's own estimate of μ at the end;
            mu_estimates: the same after each tick, shape ``(n,)``.
    """

    goal: Goal
    initial: ObjectState
    tick: NDArray[np.uint64]
    t: NDArray[np.float64]
    plate: NDArray[np.float64]
    object: NDArray[np.float64]
    mode: NDArray[np.uint8]
    fault: NDArray[np.uint8]
    status: NDArray[np.uint8]
    frames_tick: NDArray[np.uint64]
    frames_capture_tick: NDArray[np.uint64]
    frames: NDArray[np.float64]
    events: RunEvents
    ticks: int
    settled_tick: int | None
    final: NDArray[np.float64]
    cycles: int
    mu_estimate: float
    mu_estimates: NDArray[np.float64]

    @property
    def reached(self) -> bool:
        """Whether the true state ended inside the goal tolerance (and stayed from :attr:`settled_time`)."""
        return self.settled_tick is not None

    @property
    def settled_time(self) -> float | None:
        """Time [s] from which the true state stayed inside the tolerance, or ``None``."""
        return None if self.settled_tick is None else (self.settled_tick + 1) * TICK_S

    @property
    def duration(self) -> float:
        """Simulated time run [s]."""
        return self.ticks * TICK_S

    @property
    def fell(self) -> bool:
        """Whether the object fell off the plate."""
        return bool(np.any(self.status == ContactStatus.FELL))

    @property
    def mode_names(self) -> NDArray[np.str_]:
        """The mode per tick as names (``"rotate"``, ``"translate_x"``, ...)."""
        names: NDArray[np.str_] = np.asarray(_native.MODE_NAMES)[self.mode]
        return names

    def phases(self) -> list[tuple[float, float, str]]:
        """Contiguous spans of one mode: ``(t_start, t_end, mode name)``."""
        if len(self.t) == 0:
            return []
        cut = np.flatnonzero(self.mode[1:] != self.mode[:-1]) + 1
        starts = np.concatenate([[0], cut])
        ends = np.concatenate([cut, [len(self.mode)]]) - 1
        names = _native.MODE_NAMES
        return [(float(self.t[a]) - TICK_S, float(self.t[b]), names[self.mode[a]]) for a, b in zip(starts, ends)]

    def series(self) -> Any:
        """The :class:`hyperplate.plot.Series` of this run (mode names included)."""
        from .plot import Series

        return Series(
            t=self.t, plate_x=self.plate_x, plate_theta=self.plate_theta, x=self.x, y=self.y, theta=self.theta,
            mode=self.mode_names,
        )

    def plate_trajectory(self) -> SampledTrajectory:
        """The commanded plate motion from t = 0 (plate level at rest) as a
        :class:`~hyperplate.SampledTrajectory` of full states every 1 ms
        (the set-points' own derivatives, no finite differences), for
        replaying the plan with :func:`~hyperplate.simulate`."""
        states = np.vstack([np.zeros((1, 6)), self.plate])
        return SampledTrajectory.from_states(states, dt=TICK_S)

    def __repr__(self) -> str:
        x, y, th = self.final[:3]
        reached = f"reached at {self.settled_time:.3f} s" if self.reached else "not reached"
        return (
            f"Run(goal={self.goal!r}, {reached}, {self.ticks} ticks, cycles={self.cycles}, final x={x * 1e3:.2f} mm, "
            f"y={y * 1e3:.2f} mm, theta={np.rad2deg(th):.2f} deg)"
        )


def _run_from(d: dict[str, Any], goal: Goal, initial: ObjectState) -> Run:
    ev_tick = d["event_tick"]
    return Run(
        goal=goal,
        initial=initial,
        tick=d["tick"],
        t=d["t"],
        plate=d["plate"],
        object=d["object"],
        mode=d["mode"],
        fault=d["fault"],
        status=d["status"],
        frames_tick=d["obs_tick"],
        frames_capture_tick=d["obs_capture_tick"],
        frames=d["obs"],
        events=RunEvents(
            tick=ev_tick,
            t=(ev_tick.astype(np.float64) + 1.0) * TICK_S,
            kind=_str_array(d["event_kind"]),
            detail=_str_array(d["event_detail"]),
        ),
        ticks=int(d["ticks"]),
        settled_tick=None if d["settled_tick"] is None else int(d["settled_tick"]),
        final=np.asarray(d["final"], dtype=np.float64),
        cycles=int(d["cycles"]),
        mu_estimate=float(d["mu_estimate"]),
        mu_estimates=d["mu_estimates"],
    )


@dataclass(frozen=True)
class _RunSpec:
    """Everything a closed-loop run needs besides the model and the initial
    state, checked: the one typed argument the native ``run`` and
    ``run_batch`` read (by attribute) instead of ten positional ones."""

    limits: Limits
    tolerance: Tolerance
    axes: str
    sensor: SensorModel
    goal: Goal
    max_ticks: int
    stop_after: int
    controller_mu: float | None
    controller: str
    tuning: dict[str, float] | None


def _ticks(name: str, seconds: Any) -> int:
    s = real(name, seconds)
    if not (np.isfinite(s) and 0 <= s <= 1e4):
        from ._errors import OutOfRangeError

        err = OutOfRangeError(f"{name} [s] = {s!r} is out of range: expected a time in [0, 1e4] s")
        err.name, err.value, err.expected = f"{name} [s]", s, "a time in [0, 1e4] s"
        raise err
    return int(round(s / TICK_S))


def _common(
    model: Any,
    goal: Any,
    limits: Limits | None,
    tolerance: Tolerance | None,
    axes: Any,
    sensor: SensorModel | None,
    duration: float,
    stop_after_done: float | None,
    controller_mu: float | None,
    controller: Any = "paper",
    tuning: Any = None,
) -> _RunSpec:
    if not isinstance(model, Model):
        raise PlateTypeError(f"model: expected hyperplate.Model, got {type(model).__name__}")
    if isinstance(goal, Goal):
        g = goal
    else:
        arr = float_array("goal", goal, ndim=1)
        if arr.shape != (3,):
            raise PlateTypeError(f"goal: expected a hyperplate.Goal or (x, y, theta), got shape {arr.shape}")
        g = Goal(*(float(v) for v in arr))
    lim = Limits() if limits is None else limits
    tol = Tolerance() if tolerance is None else tolerance
    sen = SensorModel() if sensor is None else sensor
    for name, val, cls in (("limits", lim, Limits), ("tolerance", tol, Tolerance), ("sensor", sen, SensorModel)):
        if not isinstance(val, cls):
            raise PlateTypeError(f"{name}: expected hyperplate.{cls.__name__}, got {type(val).__name__}")
    if not isinstance(axes, str):
        raise PlateTypeError(f"axes: expected 'all', 'x', 'y' or 'theta', got {type(axes).__name__}")
    max_ticks = _ticks("duration", duration)
    stop = -1 if stop_after_done is None else _ticks("stop_after_done", stop_after_done)
    cmu = None if controller_mu is None else real("controller_mu", controller_mu)
    if not isinstance(controller, str):
        raise PlateTypeError(f"controller: expected 'predictive' or 'paper', got {type(controller).__name__}")
    if tuning is not None and not isinstance(tuning, dict):
        raise PlateTypeError(f"tuning: expected a dict of field name -> number, got {type(tuning).__name__}")
    return _RunSpec(lim, tol, axes, sen, g, max_ticks, stop, cmu, controller, tuning)


def run(
    model: Model,
    goal: Goal | Sequence[float],
    initial: ObjectState | Sequence[float] | ArrayLike,
    *,
    limits: Limits | None = None,
    tolerance: Tolerance | None = None,
    axes: Axes = "all",
    sensor: SensorModel | None = None,
    duration: float = 20.0,
    stop_after_done: float | None = 0.5,
    controller_mu: float | None = None,
    controller: ControllerKind = "paper",
    tuning: dict[str, float] | None = None,
) -> Run:
    """Run the closed loop (plant + sensor + 1 kHz controller) towards a goal.

    Args:
        model: the plant; its μ is also what the controller assumes unless
            ``controller_mu`` is given.
        goal: a :class:`Goal` or ``(x, y, θ)`` [m, m, rad].
        initial: the object's initial state (3 or 6 floats or an :class:`~hyperplate.ObjectState`).
        limits, tolerance, sensor: defaults :class:`Limits`, :class:`Tolerance`, :class:`SensorModel`.
        axes: which axes to drive (:data:`Axes`).
        duration: longest run [s].
        stop_after_done: stop once the true state has been inside the
            tolerance and the controller done for this long [s]; ``None``
            runs the whole ``duration``.
        controller_mu: the μ the controller assumes (default: the model's);
            the predictive controller starts from it and estimates μ itself.
        controller: :data:`ControllerKind`.
        tuning: overrides of the controller's tuning by field name
            (:func:`tuning_defaults` lists them).

    Returns:
        A :class:`Run`.

    Raises:
        PlateTypeError: wrong types or shapes.
        ControlError subclasses: bad limits/sensor/tolerance, limits too low
            for a needed primitive, a goal off the reachable region, an
            initial state off the plate.
        PlateValueError subclasses: the plant rejected its parameters.
    """
    c = _common(model, goal, limits, tolerance, axes, sensor, duration, stop_after_done, controller_mu, controller,
                tuning)
    init = ObjectState.coerce(initial)
    d = _native.run(model, c, init.as_array())
    return _run_from(d, c.goal, init)


def plan(
    model: Model,
    goal: Goal | Sequence[float],
    initial: ObjectState | Sequence[float] | ArrayLike,
    *,
    limits: Limits | None = None,
    tolerance: Tolerance | None = None,
    axes: Axes = "all",
    sensor: SensorModel | None = None,
    duration: float = 20.0,
    stop_after_done: float | None = 0.5,
    controller_mu: float | None = None,
    controller: ControllerKind = "paper",
    tuning: dict[str, float] | None = None,
) -> Run:
    """Plan a goal set: :func:`run` with an ideal sensor unless one is given.

    The plan is the plate motion the controller commanded,
    :meth:`Run.plate_trajectory`; the run shows what the plant model
    predicts it does (for ``controller="predictive"``, the segments it
    planned on its own model, chained). Every argument means what it means for :func:`run`,
    ``controller_mu`` included (the μ the controller plans with; default
    the model's).

    Raises:
        The exceptions of :func:`run`.
    """
    return run(
        model, goal, initial, limits=limits, tolerance=tolerance, axes=axes,
        sensor=SensorModel.ideal() if sensor is None else sensor, duration=duration, stop_after_done=stop_after_done,
        controller_mu=controller_mu, controller=controller, tuning=tuning,
    )


@dataclass(frozen=True, repr=False, eq=False)
class BatchRun:
    """Many closed-loop runs towards one goal.

    Attributes:
        goal: the goal.
        mu: the plant's μ per run ``(N,)``; seed: the sensor seed per run.
        settled_tick: first tick from which run ``i`` stayed inside the
            tolerance, ``-1`` if it did not end inside it, ``int64 (N,)``.
        ticks: ticks run ``(N,)``; fell, faulted: ``bool (N,)``.
        cycles: primitive cycles or segments started ``(N,)``.
        mu_estimate: the controller's final μ estimate per run ``(N,)``.
        final: final true object states ``(N, 6)``.
        runs: the full :class:`Run` of each, when ``record=True``.
    """

    goal: Goal
    mu: NDArray[np.float64]
    seed: NDArray[np.uint64]
    settled_tick: NDArray[np.int64]
    ticks: NDArray[np.uint64]
    fell: NDArray[np.bool_]
    faulted: NDArray[np.bool_]
    cycles: NDArray[np.uint32]
    mu_estimate: NDArray[np.float64]
    final: NDArray[np.float64]
    runs: list[Run] | None = field(default=None)

    def __len__(self) -> int:
        return len(self.mu)

    @property
    def reached(self) -> NDArray[np.bool_]:
        """Whether each run ended inside the tolerance."""
        r: NDArray[np.bool_] = self.settled_tick >= 0
        return r

    @property
    def settled_time(self) -> NDArray[np.float64]:
        """Settling time [s] of each run; NaN for a run that did not reach the goal."""
        return np.where(self.reached, (self.settled_tick + 1) * TICK_S, np.nan)

    @property
    def success_rate(self) -> float:
        """Fraction of runs that reached the goal."""
        return float(np.mean(self.reached)) if len(self) else float("nan")

    def __repr__(self) -> str:
        return f"BatchRun(N={len(self)}, reached={int(np.sum(self.reached))}, fell={int(np.sum(self.fell))})"


def run_batch(
    model: Model,
    goal: Goal | Sequence[float],
    initial: ArrayLike,
    *,
    mu: ArrayLike | None = None,
    seed: ArrayLike | None = None,
    limits: Limits | None = None,
    tolerance: Tolerance | None = None,
    axes: Axes = "all",
    sensor: SensorModel | None = None,
    duration: float = 20.0,
    stop_after_done: float | None = 0.5,
    controller_mu: float | None = None,
    controller: ControllerKind = "paper",
    tuning: dict[str, float] | None = None,
    threads: int | None = None,
    record: bool = False,
) -> BatchRun:
    """Many closed-loop runs in parallel in Rust, with the GIL released.

    Run ``i`` starts from ``initial[i]`` with plant friction ``mu[i]`` and
    sensor seed ``seed[i]``; the controller assumes ``controller_mu``
    (default: the model's μ, i.e. the nominal value: a Monte Carlo over
    ``mu`` perturbs the plant, not the controller's knowledge). Each run is
    bit-identical to :func:`run` with the same inputs, whatever ``threads``.

    Args:
        initial: initial states ``(N, 3)`` or ``(N, 6)``.
        mu: plant μ per run ``(N,)`` (default: the model's).
        seed: sensor seed per run ``(N,)`` (default ``sensor.seed + i``).
        controller, tuning: as for :func:`run`.
        threads: worker threads (default :func:`~hyperplate.default_threads`).
        record: also return every full :class:`Run` (memory: ~200 bytes per tick and run).
        The others: as for :func:`run`.
    """
    c = _common(model, goal, limits, tolerance, axes, sensor, duration, stop_after_done, controller_mu, controller,
                tuning)
    init = _initial_batch(initial)
    n = len(init)
    mus = _mu_batch(mu, model, n)
    if seed is None:
        seeds = (np.uint64(c.sensor.seed) + np.arange(n, dtype=np.uint64)).astype(np.uint64)
    else:
        if isinstance(seed, (str, bytes)):
            raise PlateTypeError("seed: expected an array of non-negative integers")
        s = np.asarray(seed)
        if s.ndim != 1 or len(s) != n or not np.issubdtype(s.dtype, np.integer):
            raise PlateTypeError(f"seed: expected {n} non-negative integers (one per run), got {s.dtype} {s.shape}")
        if np.any(s < 0):
            raise PlateTypeError("seed: expected non-negative integers")
        seeds = s.astype(np.uint64)
    th = default_threads() if threads is None else i64("threads", threads)
    if not isinstance(record, (bool, np.bool_)):
        raise PlateTypeError(f"record: expected a bool, got {type(record).__name__}")
    d = _native.run_batch(model, c, init, mus, np.ascontiguousarray(seeds), th, bool(record))
    runs = None
    if record:
        runs = [_run_from(r, c.goal, ObjectState(*(float(v) for v in init[i]))) for i, r in enumerate(d["runs"])]
    return BatchRun(
        goal=c.goal, mu=mus, seed=seeds, settled_tick=d["settled_tick"], ticks=d["ticks"], fell=d["fell"],
        faulted=d["faulted"], cycles=d["cycles"], mu_estimate=d["mu_estimate"], final=d["final"], runs=runs,
    )


@dataclass(frozen=True, repr=False, eq=False)
class Primitive:
    """One cycle of a motion primitive, planned as the controller would plan
    it (without its feedback gain and adaptation).

    Attributes:
        kind: the axis it drives, as in :data:`Axes`: ``"x"`` (eq. 13),
            ``"y"`` (eq. 14) or ``"theta"`` (rotation, eq. 15).
        trajectory: the plate motion from rest at t = 0 (full states every
            1 ms), to replay with :func:`~hyperplate.simulate`.
        predicted: the change of the driven coordinate the core's predictor
            expects [m or rad, signed].
        amplitude: the primitive's scheduled amplitude (x: peak speed of the
            pull [m/s]; y: tilt [rad]; theta: Θ amplitude [rad]).
        motion_time: how long the plate moves [s]; total_time: with the wait
            for the object to stop [s].
    """

    kind: str
    trajectory: SampledTrajectory
    predicted: float
    amplitude: float
    motion_time: float
    total_time: float

    def __repr__(self) -> str:
        return (
            f"Primitive({self.kind!r}, predicted={self.predicted:.5g}, amplitude={self.amplitude:.5g}, "
            f"motion {self.motion_time:.3f} s of {self.total_time:.3f} s)"
        )


def primitive(
    model: Model,
    kind: Literal["x", "y", "theta", "rotate"],
    amount: float,
    *,
    y: float = 0.0,
    limits: Limits | None = None,
) -> Primitive | None:
    """Plan one cycle of a motion primitive of the paper's Sec. V-D.

    Args:
        model: the object and plate (μ, g and the object's size size the cycle).
        kind: ``"x"``: move by ``amount`` [m] along x (eq. 13: |Ẍ| just above
            μg, asymmetric); ``"y"``: move by ``amount`` [m] along y (eq. 14:
            tilt just beyond atan μ); ``"theta"``: turn by ``amount`` [rad],
            counter-clockwise positive (eq. 15: X and Θ in anti-phase for
            CCW, in phase for CW). The kinds are the axis names of
            :data:`Axes`; ``"rotate"`` (the mode's name) is accepted for
            ``"theta"``.
        amount: signed, non-zero; |distance| ≤ 0.1 m, |angle| ≤ π.
        y: the object's y [m] (for y and rotation: sizes the lift-off cap on Θ̈).
        limits: actuator limits (default :class:`Limits`).

    Returns:
        A :class:`Primitive`, or ``None`` when no cycle fits the limits.
    """
    if not isinstance(model, Model):
        raise PlateTypeError(f"model: expected hyperplate.Model, got {type(model).__name__}")
    lim = Limits() if limits is None else limits
    if not isinstance(lim, Limits):
        raise PlateTypeError(f"limits: expected hyperplate.Limits, got {type(lim).__name__}")
    if not isinstance(kind, str):
        raise PlateTypeError(f"kind: expected 'x', 'y' or 'theta', got {type(kind).__name__}")
    if kind == "rotate":
        kind = "theta"
    d = _native.primitive(model, lim, kind, real("amount", amount), real("y", y))
    if d is None:
        return None
    states = np.vstack([np.zeros((1, 6)), d["setpoints"]])
    return Primitive(
        kind=kind,
        trajectory=SampledTrajectory.from_states(states, dt=TICK_S),
        predicted=float(d["predicted"]),
        amplitude=float(d["amplitude"]),
        motion_time=int(d["motion_ticks"]) * TICK_S,
        total_time=int(d["total_ticks"]) * TICK_S,
    )
