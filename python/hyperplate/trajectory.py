"""Plate trajectories X(t), Θ(t): the paper's sinusoid primitive and sampled
trajectories given as numpy arrays.

SI units: X in metres, Θ in radians, time in seconds. Θ is a right-hand
rotation about x_m, 0 when the plate is horizontal.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _native
from ._conv import float_array, fmt, real
from ._errors import InvalidTrajectoryError, PlateTypeError

__all__ = ["Sinusoid", "SampledTrajectory", "ConstantPlate", "Trajectory", "PLATE_FIELDS", "coerce_trajectory"]

PLATE_FIELDS = ("X", "X_dot", "X_ddot", "Theta", "Theta_dot", "Theta_ddot")
"""Column names of a plate-state array ``(n, 6)``: X [m], Ẋ [m/s], Ẍ [m/s²],
Θ [rad], Θ̇ [rad/s], Θ̈ [rad/s²]."""


class _TrajectoryBase:
    kind: ClassVar[str] = ""
    def states(self, t: ArrayLike) -> NDArray[np.float64]:
        """The plate's state at times ``t`` [s] (shape ``(n,)``), as an array
        ``(n, 6)`` with columns :data:`PLATE_FIELDS`."""
        tt = float_array("t", np.atleast_1d(np.asarray(t)) if not isinstance(t, (str, bytes)) else t, ndim=1)
        return _native.trajectory_states(self, tt)


@dataclass(frozen=True, repr=False)
class Sinusoid(_TrajectoryBase):
    """X = A sin(2πft + φx), Θ = B sin(2πft + φθ).

    Args:
        x_amplitude: A [m].
        theta_amplitude: B [rad].
        frequency: f [Hz] (> 0).
        x_phase: φx [rad].
        theta_phase: φθ [rad].

    The paper's rotation experiment (Fig. 17) is
    ``Sinusoid(x_amplitude=0.008, theta_amplitude=-np.deg2rad(12), frequency=5)``.
    """

    x_amplitude: float
    theta_amplitude: float
    frequency: float
    x_phase: float = 0.0
    theta_phase: float = 0.0
    kind: ClassVar[str] = "sinusoid"

    def __post_init__(self) -> None:
        for name in ("x_amplitude", "theta_amplitude", "frequency", "x_phase", "theta_phase"):
            object.__setattr__(self, name, real(f"Sinusoid.{name}", getattr(self, name)))
        _native.check_trajectory(self)

    def __repr__(self) -> str:
        return (
            f"Sinusoid(x_amplitude={fmt(self.x_amplitude)}, theta_amplitude={fmt(self.theta_amplitude)}, "
            f"frequency={fmt(self.frequency)}, x_phase={fmt(self.x_phase)}, theta_phase={fmt(self.theta_phase)})"
        )


@dataclass(frozen=True, repr=False, eq=False)
class SampledTrajectory(_TrajectoryBase):
    """X and Θ sampled every ``dt`` seconds from t = 0.

    Derivatives come from finite differences in the core. Give either ``dt``
    or the sample times ``t`` (uniformly spaced, starting at 0).

    Args:
        x: X samples [m], shape ``(n,)``.
        theta: Θ samples [rad], shape ``(n,)``.
        dt: sample interval [s] (> 0).
        t: sample times [s], shape ``(n,)``, instead of ``dt``.
    """

    x: NDArray[np.float64]
    theta: NDArray[np.float64]
    dt: float
    states_: NDArray[np.float64] | None
    kind: ClassVar[str] = "sampled"

    def __init__(self, x: ArrayLike, theta: ArrayLike, dt: float | None = None, t: ArrayLike | None = None) -> None:
        xa = float_array("x", x, ndim=1)
        ta = float_array("theta", theta, ndim=1)
        if (dt is None) == (t is None):
            raise PlateTypeError("SampledTrajectory: give exactly one of dt (the sample interval) or t (the sample times)")
        if t is not None:
            tt = float_array("t", t, ndim=1)
            dt = _dt_from_times(tt, len(xa))
        step = real("SampledTrajectory.dt", dt)
        xa.setflags(write=False)
        ta.setflags(write=False)
        object.__setattr__(self, "x", xa)
        object.__setattr__(self, "theta", ta)
        object.__setattr__(self, "dt", step)
        object.__setattr__(self, "states_", None)
        _native.check_trajectory(self)

    @classmethod
    def from_states(cls, states: ArrayLike, dt: float) -> SampledTrajectory:
        """Full plate states every ``dt`` seconds from t = 0, shape ``(n, 6)``
        with columns :data:`PLATE_FIELDS`: the derivatives are taken as given
        (no finite differences), e.g. a controller's commanded set-points."""
        st = float_array("states", states, ndim=2, last=6)
        self = cls.__new__(cls)
        st.setflags(write=False)
        object.__setattr__(self, "x", st[:, 0])
        object.__setattr__(self, "theta", st[:, 3])
        object.__setattr__(self, "dt", real("SampledTrajectory.dt", dt))
        object.__setattr__(self, "states_", st)
        _native.check_trajectory(self)
        return self

    def __repr__(self) -> str:
        return f"SampledTrajectory(<{len(self.x)} samples>, dt={fmt(self.dt)})"

    @property
    def duration(self) -> float:
        """Time of the last sample [s]."""
        return (len(self.x) - 1) * self.dt


@dataclass(frozen=True, repr=False)
class ConstantPlate(_TrajectoryBase):
    """The plate held still at displacement ``x`` [m] and tilt ``theta`` [rad]
    (all rates zero), e.g. to test the slope threshold of eq. (2)."""

    x: float = 0.0
    theta: float = 0.0
    kind: ClassVar[str] = "constant"

    def __post_init__(self) -> None:
        object.__setattr__(self, "x", real("ConstantPlate.x", self.x))
        object.__setattr__(self, "theta", real("ConstantPlate.theta", self.theta))
        _native.check_trajectory(self)

    def __repr__(self) -> str:
        return f"ConstantPlate(x={fmt(self.x)}, theta={fmt(self.theta)})"


def _dt_from_times(t: NDArray[np.float64], n: int) -> float:
    """The uniform spacing of ``t``, checked (a conversion, not physics)."""
    if len(t) != n:
        raise InvalidTrajectoryError(f"t has {len(t)} samples but x has {n}; they must be equal")
    if len(t) < 2:
        raise InvalidTrajectoryError(f"t needs at least 2 samples to give a time step, got {len(t)}")
    if not np.all(np.isfinite(t)):
        raise InvalidTrajectoryError("t contains non-finite values; all times must be finite")
    if t[0] != 0.0:
        raise InvalidTrajectoryError(f"t must start at 0 s, got t[0] = {t[0]!r} s")
    dt = (t[-1] - t[0]) / (len(t) - 1)
    if not dt > 0:
        raise InvalidTrajectoryError(f"t must increase; got a mean step of {dt!r} s")
    # 1e-6 of a step: float rounding of t = k*dt stays far below this, a real
    # jitter or a dropped sample far above it.
    if np.max(np.abs(np.diff(t) - dt)) > 1e-6 * dt:
        raise InvalidTrajectoryError(
            "t is not uniformly spaced (steps differ by more than 1e-6 of the mean step); resample it to a fixed dt"
        )
    return float(dt)


Trajectory = Sinusoid | SampledTrajectory | ConstantPlate
"""A plate trajectory accepted by :func:`hyperplate.simulate`."""


def coerce_trajectory(value: Any, name: str = "trajectory") -> Trajectory:
    """Accept a :class:`Sinusoid`, :class:`SampledTrajectory`, :class:`ConstantPlate`, or a tuple
    ``(t_or_dt, X, Θ)`` of a float ``dt`` or an array of times, and two arrays."""
    if isinstance(value, (Sinusoid, SampledTrajectory, ConstantPlate)):
        return value
    if isinstance(value, tuple) and len(value) == 3:
        first, x, theta = value
        if np.ndim(first) == 0:
            return SampledTrajectory(x, theta, dt=first)
        return SampledTrajectory(x, theta, t=first)
    raise PlateTypeError(
        f"{name}: expected a Sinusoid, SampledTrajectory, ConstantPlate or a tuple (t or dt, X, Theta), "
        f"got {type(value).__name__}"
    )
