"""The exception tree of :mod:`hyperplate`.

Every error that the package raises on purpose derives from :class:`PlateError`.
Where the cause is a bad *value* the class also derives from :class:`ValueError`
(through :class:`PlateValueError`), where it is a wrong *type* from
:class:`TypeError`, so callers may catch either the package's own tree or the
built-in category. The message is the Rust core's own: it says what is wrong
and what is allowed.

The variants of plate-core's ``PlateError`` enum map one to one onto
:class:`OutOfRangeError`, :class:`NonFiniteError`, :class:`InvalidPolygonError`,
:class:`InvalidTrajectoryError` and :class:`SolverDivergedError`; their fields
are attributes of the exception (``err.name``, ``err.value``, ...). The native
module raises these very classes (see ``crates/plate-py/src/errors.rs``).

::

    PlateError (Exception)
    ├── PlateValueError (ValueError)
    │   ├── OutOfRangeError          name, value, expected
    │   ├── NonFiniteError           name, value
    │   ├── InvalidPolygonError      index, reason
    │   ├── InvalidTrajectoryError   reason
    │   └── ControlError             (controller, planner, sensor model, closed loop)
    │       ├── ControlParamError          (also OutOfRangeError) name, value, min, max
    │       ├── LimitsTooLowError          primitive, quantity, needed, limit
    │       ├── GoalNotFiniteError         (also NonFiniteError) x, y, theta
    │       ├── GoalUnreachableError       x, y, x_min, x_max, y_min, y_max
    │       └── InitialStateOffPlateError  x, y
    │   └── FitError                 kind (+ the case's fields)
    ├── PlateTypeError (TypeError)
    ├── SolverDivergedError (RuntimeError)  iterations, residual
    └── LogError (OSError)
        └── LogNotFoundError (FileNotFoundError)
"""

from __future__ import annotations

__all__ = [
    "PlateError",
    "PlateValueError",
    "OutOfRangeError",
    "NonFiniteError",
    "InvalidPolygonError",
    "InvalidTrajectoryError",
    "ControlError",
    "ControlParamError",
    "LimitsTooLowError",
    "GoalNotFiniteError",
    "GoalUnreachableError",
    "InitialStateOffPlateError",
    "PlateTypeError",
    "SolverDivergedError",
    "LogError",
    "LogNotFoundError",
    "FitError",
]


class PlateError(Exception):
    """Base class of every error raised by :mod:`hyperplate`."""


class PlateValueError(PlateError, ValueError):
    """An argument has the right type but a value that is not allowed."""


class OutOfRangeError(PlateValueError):
    """A scalar parameter is outside its allowed range.

    Attributes: ``name`` (with its unit), ``value``, ``expected`` (in words)."""

    name: str
    value: float
    expected: str


class NonFiniteError(PlateValueError):
    """A value that must be finite is NaN or infinite.

    Attributes: ``name`` (with its unit), ``value``."""

    name: str
    value: float


class InvalidPolygonError(PlateValueError):
    """A polygon cannot be an object's shape (too few vertices, not convex,
    repeated vertices, zero area, non-finite coordinates).

    Attributes: ``index`` (of the first offending vertex), ``reason``."""

    index: int
    reason: str


class InvalidTrajectoryError(PlateValueError):
    """A sampled plate trajectory is unusable (too few samples, unequal
    lengths, non-uniform time stamps, non-finite samples, ...).

    Attribute: ``reason``."""

    reason: str


class ControlError(PlateValueError):
    """The controller, planner or sensor model rejected its inputs (a goal
    off the plate, inconsistent limits, a bad tolerance, ...)."""


class ControlParamError(ControlError, OutOfRangeError):
    """A controller, limit, tolerance or sensor parameter is non-finite or
    out of range. Attributes: ``name``, ``value``, ``min``, ``max``, ``expected``."""

    min: float
    max: float


class LimitsTooLowError(ControlError):
    """The actuator limits cannot produce a primitive the scheme needs (e.g.
    the X acceleration limit is below μg, so eq. (1) can never hold).
    Attributes: ``primitive``, ``quantity``, ``needed``, ``limit``."""

    primitive: str
    quantity: str
    needed: float
    limit: float


class GoalNotFiniteError(ControlError, NonFiniteError):
    """The goal has a NaN or infinite coordinate. Attributes: ``x``, ``y``, ``theta``."""

    x: float
    y: float
    theta: float


class GoalUnreachableError(ControlError):
    """The goal's centre is off the plate or outside the reachable region
    (the plate shrunk by the controller's goal margin). Attributes: ``x``,
    ``y``, ``x_min``, ``x_max``, ``y_min``, ``y_max``."""

    x: float
    y: float
    x_min: float
    x_max: float
    y_min: float
    y_max: float


class InitialStateOffPlateError(ControlError):
    """The initial object centre of a closed-loop run is not on the plate
    (or not finite). Attributes: ``x``, ``y``."""

    x: float
    y: float


class PlateTypeError(PlateError, TypeError):
    """An argument has the wrong type or shape (for example a string where a
    float is needed, or an array of shape ``(n, 2)`` where ``(n, 6)`` is needed)."""


class SolverDivergedError(PlateError, RuntimeError):
    """The friction step's Newton iteration did not converge. Never expected
    for valid input; please report it with the inputs.

    Attributes: ``iterations``, ``residual``."""

    iterations: int
    residual: float


class LogError(PlateError, OSError):
    """An MCAP log could not be read: missing file, not an MCAP file, an
    unknown channel schema, or a corrupt record."""


class LogNotFoundError(LogError, FileNotFoundError):
    """The log file does not exist."""


class FitError(PlateValueError):
    """:func:`hyperplate.fit_friction` cannot tell μ from the data, or the
    data's arrays are inconsistent. The message says why and what data
    would do.

    Attributes: ``kind``, one of ``"no_sliding"`` (the replay never slides,
    even at the smallest μ: ``mu_min``), ``"flat"`` (the likelihood changes
    by less than the threshold over the whole range: ``mu_min``,
    ``mu_max``, ``spread``, ``threshold``), ``"unbounded"`` (one end of the
    interval lies beyond the range: ``mu``, ``side``, ``bound``),
    ``"too_few_frames"`` (``frames``, ``needed``) or ``"invalid_data"``
    (``reason``, ``index``)."""

    kind: str
