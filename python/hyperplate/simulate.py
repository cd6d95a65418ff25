"""Open-loop simulation: a plate trajectory in, the object's trajectory and
its contact events out, as numpy arrays. The step loop runs in Rust
(plate-core's implicit stick-slip integrator); batches run in parallel in
Rust with the GIL released, and their results do not depend on the number of
threads.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _native
from ._conv import float_array, i64, real
from ._errors import OutOfRangeError, PlateTypeError
from .model import Model, ObjectState
from .trajectory import SampledTrajectory, Trajectory, coerce_trajectory

__all__ = [
    "ContactStatus",
    "OBJECT_FIELDS",
    "Events",
    "Rollout",
    "BatchRollout",
    "simulate",
    "simulate_batch",
    "default_threads",
]

OBJECT_FIELDS = ("x", "y", "theta", "vx", "vy", "omega")
"""Column names of an object-state array ``(..., 6)``: pose x, y [m], θ [rad]
in Σm, and velocity relative to the plate vx, vy [m/s], ω [rad/s]."""


class ContactStatus(enum.IntEnum):
    """The contact's state after a step (the codes in ``Rollout.status``)."""

    STICK = 0
    """The object moves with the plate (friction holds it)."""
    SLIP = 1
    """The object slides on the plate."""
    LIFT_OFF = 2
    """Some of the patch would need negative pressure: the object lifts or tips."""
    FELL = 3
    """The centre of mass left the plate; the state is frozen from then on."""


assert tuple(s.name.lower() for s in ContactStatus) == tuple(_native.CONTACT_STATUS_NAMES)


@dataclass(frozen=True)
class Events:
    """Changes of contact status along a rollout (computed without a Python loop).

    Attributes:
        index: sample index at which the new status starts, shape ``(k,)``.
        t: its time [s].
        status: the new :class:`ContactStatus` code.
        previous: the status code before it.
    """

    index: NDArray[np.int64]
    t: NDArray[np.float64]
    status: NDArray[np.uint8]
    previous: NDArray[np.uint8]

    def __len__(self) -> int:
        return len(self.index)

    def first(self, status: ContactStatus) -> float | None:
        """Time [s] of the first change *to* ``status``, or ``None``."""
        hits = np.flatnonzero(self.status == int(status))
        return float(self.t[hits[0]]) if len(hits) else None

    def __repr__(self) -> str:
        items = ", ".join(
            f"{self.t[i]:.3f}s:{ContactStatus(int(self.status[i])).name.lower()}" for i in range(min(len(self), 6))
        )
        more = ", ..." if len(self) > 6 else ""
        return f"Events([{items}{more}])"


def _events(t: NDArray[np.float64], status: NDArray[np.uint8]) -> Events:
    change = np.flatnonzero(status[1:] != status[:-1]) + 1
    return Events(index=change.astype(np.int64), t=t[change], status=status[change], previous=status[change - 1])


class _Columns:
    """Named views of the plate/object columns shared by runs and rollouts."""

    t: NDArray[np.float64]
    plate: NDArray[np.float64]
    object: NDArray[np.float64]

    @property
    def plate_x(self) -> NDArray[np.float64]:
        """Plate displacement X [m]."""
        return self.plate[..., 0]

    @property
    def plate_theta(self) -> NDArray[np.float64]:
        """Plate angle Θ [rad]."""
        return self.plate[..., 3]

    @property
    def x(self) -> NDArray[np.float64]:
        """Object x [m] in Σm."""
        return self.object[..., 0]

    @property
    def y(self) -> NDArray[np.float64]:
        """Object y [m] in Σm."""
        return self.object[..., 1]

    @property
    def theta(self) -> NDArray[np.float64]:
        """Object heading θ [rad], counter-clockwise seen from +z."""
        return self.object[..., 2]

    @property
    def vx(self) -> NDArray[np.float64]:
        """Object x velocity relative to the plate [m/s]."""
        return self.object[..., 3]

    @property
    def vy(self) -> NDArray[np.float64]:
        """Object y velocity relative to the plate [m/s]."""
        return self.object[..., 4]

    @property
    def omega(self) -> NDArray[np.float64]:
        """Object angular velocity relative to the plate [rad/s]."""
        return self.object[..., 5]


@dataclass(frozen=True, repr=False, eq=False)
class Rollout(_Columns):
    """One open-loop rollout.

    Attributes:
        t: sample times [s], shape ``(n,)``; ``t[0]`` is the initial state.
        plate: plate states, shape ``(n, 6)``, columns :data:`PLATE_FIELDS`.
        object: object states, shape ``(n, 6)``, columns :data:`OBJECT_FIELDS`.
        status: :class:`ContactStatus` codes, shape ``(n,)``.
    """

    t: NDArray[np.float64]
    plate: NDArray[np.float64]
    object: NDArray[np.float64]
    status: NDArray[np.uint8]

    @property
    def events(self) -> Events:
        """The contact-status changes (slip starts, sticks, lift-off, fall)."""
        return _events(self.t, self.status)

    @property
    def fell(self) -> bool:
        """Whether the object fell off the plate."""
        return bool(np.any(self.status == ContactStatus.FELL))

    def __len__(self) -> int:
        return len(self.t)

    def __repr__(self) -> str:
        x, y, th = self.object[-1, :3]
        return (
            f"Rollout(n={len(self.t)}, t_end={self.t[-1]:.4g} s, final x={x * 1e3:.2f} mm, "
            f"y={y * 1e3:.2f} mm, theta={np.rad2deg(th):.2f} deg, events={len(self.events)})"
        )


@dataclass(frozen=True, repr=False, eq=False)
class BatchRollout(_Columns):
    """Many open-loop rollouts of the same plate trajectory.

    Attributes:
        t: sample times [s], shape ``(n,)``.
        plate: plate states, shape ``(n, 6)`` (common to all rollouts).
        object: object states, shape ``(N, n, 6)``, or ``(N, 1, 6)`` holding
            only the final state when ``keep_trajectories=False``.
        status: status codes, shape ``(N, n)`` or ``(N, 1)``.
        mu: the friction coefficient of each rollout, shape ``(N,)``.
    """

    t: NDArray[np.float64]
    plate: NDArray[np.float64]
    object: NDArray[np.float64]
    status: NDArray[np.uint8]
    mu: NDArray[np.float64]

    def __len__(self) -> int:
        return int(self.object.shape[0])

    @property
    def final(self) -> NDArray[np.float64]:
        """Final object state of each rollout, shape ``(N, 6)``."""
        return self.object[:, -1, :]

    @property
    def fell(self) -> NDArray[np.bool_]:
        """Whether each rollout's object fell, shape ``(N,)``."""
        fell: NDArray[np.bool_] = self.status[:, -1] == ContactStatus.FELL
        return fell

    def __getitem__(self, i: int) -> Rollout:
        if self.object.shape[1] != len(self.t):
            raise IndexError("this batch kept only final states (keep_trajectories=False)")
        return Rollout(t=self.t, plate=self.plate, object=self.object[i], status=self.status[i])

    def __repr__(self) -> str:
        t_end = f"{self.t[-1]:.4g} s" if len(self.t) else "-"
        return f"BatchRollout(N={len(self)}, n={len(self.t)}, t_end={t_end})"


def default_threads() -> int:
    """The number of worker threads a batch uses by default (the machine's
    available parallelism)."""
    return int(_native.default_threads())


def _out_of_range(name: str, value: float, expected: str) -> OutOfRangeError:
    err = OutOfRangeError(f"{name} = {value!r} is out of range: expected {expected}")
    err.name, err.value, err.expected = name, value, expected
    return err


def _steps(trajectory: Trajectory, dt: float, duration: float | None, steps: int | None) -> int:
    if not (np.isfinite(dt) and dt > 0):
        # Checked here only because a step count is derived from it; the
        # core checks its full range (0, 0.01] s when it steps.
        raise _out_of_range("dt [s]", dt, "a finite step > 0 s")
    if duration is not None and steps is not None:
        raise PlateTypeError("give at most one of duration (s) or steps")
    if steps is not None:
        return i64("steps", steps)
    if duration is None:
        if isinstance(trajectory, SampledTrajectory):
            duration = trajectory.duration
        else:
            raise PlateTypeError(f"a {type(trajectory).__name__} never ends: give duration (s) or steps")
    d = real("duration", duration)
    if not np.isfinite(d) or d < 0:
        raise _out_of_range("duration [s]", d, "a finite duration >= 0 s")
    n = d / dt
    if n > _native.MAX_STEPS:
        raise _out_of_range("duration [s]", d, f"at most {_native.MAX_STEPS} steps of dt = {dt!r} s")
    return int(round(n))


def simulate(
    model: Model,
    trajectory: Trajectory | tuple[Any, ArrayLike, ArrayLike],
    initial: ObjectState | Sequence[float] | ArrayLike,
    *,
    dt: float = 1e-3,
    duration: float | None = None,
    steps: int | None = None,
) -> Rollout:
    """Roll the object out on the plate under a given plate trajectory.

    Args:
        model: the plant (:class:`hyperplate.Model`).
        trajectory: a :class:`Sinusoid`, a :class:`SampledTrajectory`, or a
            tuple ``(t_or_dt, X, Θ)`` (times [s] or a step [s], X [m], Θ [rad]).
        initial: the object's initial state: an :class:`ObjectState` or 3
            (x, y, θ) or 6 floats; velocities are relative to the plate.
        dt: integration step h [s] (the plate state is taken at the end of each step).
        duration: simulated time [s]; for a sampled trajectory it defaults
            to the trajectory's length.
        steps: number of steps, instead of ``duration``.

    Returns:
        A :class:`Rollout` with ``steps + 1`` samples (the initial one first).

    Raises:
        PlateTypeError: an argument has the wrong type or shape.
        OutOfRangeError, NonFiniteError, InvalidPolygonError, InvalidTrajectoryError:
            a value the core rejects (its message says what is allowed).
        SolverDivergedError: the friction solver did not converge (never
            expected for valid input).
    """
    if not isinstance(model, Model):
        raise PlateTypeError(f"model: expected hyperplate.Model, got {type(model).__name__}")
    traj = coerce_trajectory(trajectory)
    state = ObjectState.coerce(initial).as_array()
    h = real("dt", dt)
    n = _steps(traj, h, duration, steps)
    out = _native.simulate(model, traj, state, h, n)
    return Rollout(t=out["t"], plate=out["plate"], object=out["object"], status=out["status"])


def simulate_batch(
    model: Model,
    trajectory: Trajectory | tuple[Any, ArrayLike, ArrayLike],
    initial: ArrayLike,
    *,
    mu: ArrayLike | None = None,
    dt: float = 1e-3,
    duration: float | None = None,
    steps: int | None = None,
    threads: int | None = None,
    keep_trajectories: bool = True,
) -> BatchRollout:
    """Many open-loop rollouts of one plate trajectory, in parallel in Rust.

    Rollout ``i`` starts from ``initial[i]`` with friction coefficient
    ``mu[i]``; each is exactly what :func:`simulate` returns for the same
    inputs (bit for bit), whatever ``threads`` is.

    Args:
        model: the plant; its μ is used where ``mu`` is not given.
        trajectory: as for :func:`simulate`.
        initial: initial states, shape ``(N, 3)`` or ``(N, 6)``.
        mu: friction coefficient per rollout, shape ``(N,)`` (default: the model's).
        dt, duration, steps: as for :func:`simulate`.
        threads: worker threads (default :func:`default_threads`; ≥ 1).
        keep_trajectories: keep every sample (``True``) or only the final
            state and status (``False``, for large Monte Carlo runs).

    Returns:
        A :class:`BatchRollout`.
    """
    if not isinstance(model, Model):
        raise PlateTypeError(f"model: expected hyperplate.Model, got {type(model).__name__}")
    traj = coerce_trajectory(trajectory)
    init = _initial_batch(initial)
    mus = _mu_batch(mu, model, len(init))
    h = real("dt", dt)
    n = _steps(traj, h, duration, steps)
    th = default_threads() if threads is None else i64("threads", threads)
    if not isinstance(keep_trajectories, (bool, np.bool_)):
        raise PlateTypeError(f"keep_trajectories: expected a bool, got {type(keep_trajectories).__name__}")
    out = _native.simulate_batch(model, traj, init, mus, h, n, th, bool(keep_trajectories))
    return BatchRollout(t=out["t"], plate=out["plate"], object=out["object"], status=out["status"], mu=mus)


def _initial_batch(initial: ArrayLike) -> NDArray[np.float64]:
    arr = float_array("initial", initial, ndim=2)
    if arr.shape[1] == 3:
        arr = np.hstack([arr, np.zeros((arr.shape[0], 3))])
    elif arr.shape[1] != 6:
        raise PlateTypeError(f"initial: expected shape (N, 3) or (N, 6), got {arr.shape}")
    return np.ascontiguousarray(arr)


def _mu_batch(mu: ArrayLike | None, model: Model, n: int) -> NDArray[np.float64]:
    if mu is None:
        return np.full(n, model.object.mu)
    arr = float_array("mu", mu, ndim=1)
    if len(arr) != n:
        raise PlateTypeError(f"mu: expected {n} values (one per initial state), got {len(arr)}")
    return arr
