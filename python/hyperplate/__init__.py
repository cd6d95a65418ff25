"""hyperplate: dynamic non-prehensile manipulation on a two-DOF "hyper plate".

A flat plate at the tip of a bar moves a thin object to any pose on itself
with two motions: X (push/pull along the bar) and Θ (roll about the bar)
(Higashimori, Utsumi, Kaneko, "Dexterous hyper plate inspired by pizza
manipulation"). This package is the Python face of the Rust core:

- parameters: :class:`Disk`, :class:`Rectangle`, :class:`Polygon`,
  :class:`Object`, :class:`Plate`, :class:`Model`, :class:`ObjectState`;
- open loop: :class:`Sinusoid`, :class:`SampledTrajectory`,
  :class:`ConstantPlate`, :func:`simulate`, :func:`simulate_batch`;
- closed loop: :class:`Goal`, :class:`Limits`, :class:`SensorModel`,
  :class:`Tolerance`, :func:`run`, :func:`plan`, :func:`run_batch`,
  :func:`primitive` (one planned cycle of eq. 13, 14 or 15);
- friction from data: :func:`fit_friction` (μ and μ_s fitted to a log or
  to :class:`FitData` arrays, with a confidence interval);
- logs: :func:`read_log` (the control binary's MCAP logs into numpy, or
  pandas with ``as_pandas=True``);
- tidy tables: ``.to_pandas()`` / ``.to_arrow()`` on runs, rollouts and
  batches (:mod:`hyperplate.tidy`); optional modules
  :mod:`hyperplate.gym` (Gymnasium environments) and
  :mod:`hyperplate.sweep` (parameter studies, Ray, Parquet);
- errors: :class:`PlateError` and its subclasses;
- figures: :mod:`hyperplate.plot`.

Units are SI everywhere (m, kg, s, rad); the plots show mm and degrees.
"""

from __future__ import annotations

from ._errors import (
    ControlError,
    ControlParamError,
    FitError,
    GoalNotFiniteError,
    GoalUnreachableError,
    InitialStateOffPlateError,
    InvalidPolygonError,
    InvalidTrajectoryError,
    LimitsTooLowError,
    LogError,
    LogNotFoundError,
    NonFiniteError,
    OutOfRangeError,
    PlateError,
    PlateTypeError,
    PlateValueError,
    SolverDivergedError,
)
from .control import (
    FAULT_NAMES,
    TICK_S,
    BatchRun,
    ControllerKind,
    Goal,
    Limits,
    Mode,
    Primitive,
    Run,
    RunEvents,
    SensorModel,
    Tolerance,
    plan,
    primitive,
    run,
    tuning_defaults,
)
from .fit import FitData, FrictionFit, fit_friction
from .log import Channel, LogData, Transforms, read_log
from .model import (
    STANDARD_GRAVITY,
    Disk,
    Model,
    Object,
    ObjectState,
    Plate,
    Polygon,
    Rectangle,
    Shape,
)
from .simulate import (
    OBJECT_FIELDS,
    BatchRollout,
    ContactStatus,
    Events,
    Rollout,
    default_threads,
    simulate,
)
from .trajectory import PLATE_FIELDS, ConstantPlate, SampledTrajectory, Sinusoid

__version__ = "0.1.0"

from . import tidy as _tidy  # noqa: E402, F401  (attaches .to_pandas()/.to_arrow() to the results)
from ._batching import progress_run_batch, progress_simulate_batch  # noqa: E402
from .control import run_batch as _run_batch  # noqa: E402
from .simulate import simulate_batch as _simulate_batch  # noqa: E402

# The batch calls with a progress= keyword (a tqdm bar on long batches).
run_batch = progress_run_batch(_run_batch)
simulate_batch = progress_simulate_batch(_simulate_batch)
del progress_run_batch, progress_simulate_batch

__all__ = [
    "STANDARD_GRAVITY",
    "PLATE_FIELDS",
    "OBJECT_FIELDS",
    "Shape",
    "Disk",
    "Rectangle",
    "Polygon",
    "Object",
    "Plate",
    "Model",
    "ObjectState",
    "Sinusoid",
    "SampledTrajectory",
    "ConstantPlate",
    "ContactStatus",
    "Events",
    "Rollout",
    "BatchRollout",
    "simulate",
    "simulate_batch",
    "default_threads",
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
    "TICK_S",
    "FAULT_NAMES",
    "Mode",
    "Limits",
    "SensorModel",
    "Tolerance",
    "Goal",
    "Run",
    "RunEvents",
    "BatchRun",
    "run",
    "plan",
    "run_batch",
    "tuning_defaults",
    "ControllerKind",
    "Primitive",
    "primitive",
    "read_log",
    "fit_friction",
    "FitData",
    "FrictionFit",
    "FitError",
    "LogData",
    "Channel",
    "Transforms",
]
