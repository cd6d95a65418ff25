"""Type stub of the private native module ``hyperplate._native``
(crates/plate-py). Use the public API in :mod:`hyperplate` instead: these
functions take the public classes (duck-typed by attribute), already
type-checked arrays, and return plain dicts of numpy arrays.

Every function raises the classes of :mod:`hyperplate._errors`."""

from typing import Any, Final

import numpy as np
from numpy.typing import NDArray

STANDARD_GRAVITY: Final[float]
CONTACT_STATUS_NAMES: Final[list[str]]
MODE_NAMES: Final[list[str]]
FAULT_NAMES: Final[list[str]]
__version__: Final[str]
MAX_STEPS: Final[int]

# shapes, objects, models (the argument is a hyperplate.Disk/Rectangle/Polygon,
# Object, Plate or Model; validated by the core)
def check_shape(shape: Any, /) -> None: ...
def shape_area(shape: Any, /) -> float: ...
def shape_bounding_radius(shape: Any, /) -> float: ...
def shape_outline(shape: Any, /) -> NDArray[np.float64]: ...
def shape_contains(shape: Any, points: NDArray[np.float64], /) -> NDArray[np.bool_]: ...
def check_object(object: Any, /) -> None: ...
def object_inertia(
    object: Any, theta: NDArray[np.float64], /
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...
def check_plate(plate: Any, /) -> None: ...
def check_model(model: Any, /) -> None: ...
def check_trajectory(trajectory: Any, /) -> None: ...
def paper_disk() -> dict[str, float]: ...  # plus "cells_across": int
def default_cells_across() -> int: ...
def default_threads() -> int: ...

# open loop: returns {"t", "plate", "object", "status"}
def simulate(
    model: Any, trajectory: Any, initial: list[float] | NDArray[np.float64], h: float, steps: int, /
) -> dict[str, NDArray[Any]]: ...
def simulate_batch(
    model: Any,
    trajectory: Any,
    initial: NDArray[np.float64],
    mu: NDArray[np.float64],
    h: float,
    steps: int,
    threads: int,
    keep: bool,
    /,
) -> dict[str, NDArray[Any]]: ...
def trajectory_states(trajectory: Any, t: NDArray[np.float64], /) -> NDArray[np.float64]: ...

# logs: {"channels": {topic: {...}}, "metadata", "complete", "stopped_early", "messages"}
def read_log(path: str, /) -> dict[str, Any]: ...
def read_transforms(path: str, topic: str, /) -> dict[str, Any]: ...

# friction fit (plate_core::fit): returns the fields of hyperplate.FrictionFit;
# mu_range = (min, max), threshold = the likelihood-ratio threshold
def fit_friction_arrays(
    model: Any,
    plate: NDArray[np.float64],
    tick: NDArray[np.uint64],
    pose: NDArray[np.float64],
    dt: float,
    mu_range: tuple[float, float],
    threshold: float,
    min_quiet_steps: int,
    fit_static: bool,
    threads: int,
    /,
) -> dict[str, Any]: ...
def fit_defaults() -> dict[str, Any]: ...
def fit_friction_log(
    model: Any,
    path: str,
    mu_range: tuple[float, float],
    threshold: float,
    min_quiet_steps: int,
    fit_static: bool,
    threads: int,
    /,
) -> dict[str, Any]: ...

# closed loop (spec: hyperplate.control._RunSpec with limits, tolerance,
# axes, sensor, goal, max_ticks, stop_after (-1 = no early stop), controller_mu)
def control_defaults() -> dict[str, float]: ...
def check_limits(limits: Any, /) -> None: ...
def check_sensor(sensor: Any, /) -> None: ...
def run(model: Any, spec: Any, initial: NDArray[np.float64], /) -> dict[str, Any]: ...
def run_batch(
    model: Any,
    spec: Any,
    initial: NDArray[np.float64],
    mu: NDArray[np.float64],
    seed: NDArray[np.uint64],
    threads: int,
    record: bool,
    /,
) -> dict[str, Any]: ...
def tuning_defaults(controller: str, /) -> dict[str, float]: ...
def primitive(
    model: Any, limits: Any, kind: str, amount: float, y: float, /
) -> dict[str, Any] | None: ...

# environments (hyperplate.gym): N plants stepped together, GIL released
class EnvBatch:
    def __init__(
        self, n: int, models: list[Any], limits: Any, sensor: Any, dt: float, substeps: int, threads: int, /
    ) -> None: ...
    def __len__(self) -> int: ...
    def reset(
        self,
        index: NDArray[np.int64],
        initial: NDArray[np.float64],
        model_index: NDArray[np.int64],
        mu: NDArray[np.float64],
        seed: NDArray[np.uint64],
        /,
    ) -> None: ...
    # {"object", "plate", "frame", "frame_capture_tick", "tick", "status", "clipped"}
    def step(self, action: NDArray[np.float64], /) -> dict[str, NDArray[Any]]: ...

def env_limit(
    limits: Any, plate: list[float] | NDArray[np.float64], action: list[float] | NDArray[np.float64], dt: float, /
) -> tuple[list[float], bool]: ...
