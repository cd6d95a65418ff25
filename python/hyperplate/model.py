"""Objects, the plate and the plant model: the parameters of a simulation.

All values are SI (metres, kilograms, radians). Frames follow the project's
design notes: Σm is fixed to the plate, its origin on the bar axis at the
plate's edge, x along the bar, z normal to the plate; an object's pose
(x, y, θ) is its centre of mass and heading in Σm, θ counter-clockwise seen
from +z.

Every class validates itself when it is built (the value rules are the Rust
core's, so the messages are the same as in Rust), is immutable, and has an
``eval``-able ``repr``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _native
from ._conv import float_array, float_nd, fmt, i64, real
from ._errors import PlateTypeError

__all__ = [
    "STANDARD_GRAVITY",
    "Shape",
    "Disk",
    "Rectangle",
    "Polygon",
    "Object",
    "Plate",
    "Model",
    "ObjectState",
]

STANDARD_GRAVITY: float = _native.STANDARD_GRAVITY
"""Standard gravity [m/s²], the default of :attr:`Model.gravity`."""


class Shape:
    """Base class of the object outlines (a thin flat object of uniform density).

    Subclasses: :class:`Disk`, :class:`Rectangle`, :class:`Polygon`. All
    geometry is in the object's body frame, about its centroid."""

    kind: ClassVar[str] = ""

    def area(self) -> float:
        """Area [m²]."""
        return float(_native.shape_area(self))

    def bounding_radius(self) -> float:
        """Largest distance from the centroid to the boundary [m]."""
        return float(_native.shape_bounding_radius(self))

    def outline(self) -> NDArray[np.float64]:
        """Boundary points in the body frame about the centroid, shape ``(n, 2)``
        [m], counter-clockwise (a disk gives 64 points). For drawing."""
        return _native.shape_outline(self)

    def contains(self, points: ArrayLike) -> NDArray[np.bool_]:
        """Whether each body-frame point (about the centroid) lies in the shape.

        ``points`` has shape ``(2,)`` or ``(n, 2)`` [m]; the result has shape
        ``()`` or ``(n,)``."""
        arr = np.asarray(points) if not isinstance(points, (str, bytes)) else points
        single = isinstance(arr, np.ndarray) and arr.ndim == 1
        pts = float_array("points", np.atleast_2d(arr) if single else arr, ndim=2, last=2)
        out = _native.shape_contains(self, pts)
        return out[0] if single else out


@dataclass(frozen=True, repr=False)
class Disk(Shape):
    """A disk of radius ``radius`` [m] (> 0)."""

    radius: float
    kind: ClassVar[str] = "disk"

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", real("Disk.radius", self.radius))
        _native.check_shape(self)

    def __repr__(self) -> str:
        return f"Disk(radius={fmt(self.radius)})"


@dataclass(frozen=True, repr=False)
class Rectangle(Shape):
    """A rectangle ``length`` [m] along the body x axis by ``width`` [m]
    along the body y axis (both > 0)."""

    length: float
    width: float
    kind: ClassVar[str] = "rectangle"

    def __post_init__(self) -> None:
        object.__setattr__(self, "length", real("Rectangle.length", self.length))
        object.__setattr__(self, "width", real("Rectangle.width", self.width))
        _native.check_shape(self)

    def __repr__(self) -> str:
        return f"Rectangle(length={fmt(self.length)}, width={fmt(self.width)})"


@dataclass(frozen=True, repr=False)
class Polygon(Shape):
    """A convex polygon given by its vertices ``[(x, y), ...]`` [m], in either
    winding. The core re-centres it on its centroid: :meth:`outline` returns
    the vertices about the centroid, counter-clockwise."""

    vertices: tuple[tuple[float, float], ...]
    kind: ClassVar[str] = "polygon"

    def __post_init__(self) -> None:
        arr = float_array("Polygon.vertices", self.vertices, ndim=2, last=2)
        object.__setattr__(self, "vertices", tuple((float(a), float(b)) for a, b in arr))
        _native.check_shape(self)

    def __repr__(self) -> str:
        verts = ", ".join(f"({fmt(a)}, {fmt(b)})" for a, b in self.vertices)
        return f"Polygon(vertices=({verts}))"


def _check_shape_type(name: str, shape: Any) -> Shape:
    if not isinstance(shape, Shape) or not shape.kind:
        raise PlateTypeError(
            f"{name}: expected hyperplate.Disk, Rectangle or Polygon, got {type(shape).__name__}"
        )
    return shape


@dataclass(frozen=True, repr=False)
class Object:
    """The manipulated object: a thin flat rigid body of uniform density.

    Args:
        shape: its outline (:class:`Disk`, :class:`Rectangle`, :class:`Polygon`).
        mass: mass [kg] (> 0).
        mu: Coulomb friction coefficient between object and plate [-] (≥ 0):
            the kinetic one, of sliding.
        mu_static: static friction coefficient [-] (≥ ``mu``) that an object
            at rest must overcome to start sliding (eq. 1: ``|Ẍ| > mu_static g``,
            eq. 2: ``|Θ| > atan mu_static``). Default ``None``: equal to ``mu``
            (the paper's model).
        com_height: height of the centre of mass above the contact plane [m]
            (≥ 0; default 0, the paper's thin object). The in-plane force of
            the contact then shifts the pressure (load transfer), an edge may
            lift, and a tip-over is reported as ``ContactStatus.LIFT_OFF``.
    """

    shape: Shape
    mass: float
    mu: float
    mu_static: float | None = None
    com_height: float = 0.0

    def __post_init__(self) -> None:
        _check_shape_type("Object.shape", self.shape)
        object.__setattr__(self, "mass", real("Object.mass", self.mass))
        object.__setattr__(self, "mu", real("Object.mu", self.mu))
        if self.mu_static is not None:
            object.__setattr__(self, "mu_static", real("Object.mu_static", self.mu_static))
        object.__setattr__(self, "com_height", real("Object.com_height", self.com_height))
        _native.check_object(self)

    def __repr__(self) -> str:
        extra = "" if self.mu_static is None else f", mu_static={fmt(self.mu_static)}"
        if self.com_height != 0.0:
            extra += f", com_height={fmt(self.com_height)}"
        return f"Object(shape={self.shape!r}, mass={fmt(self.mass)}, mu={fmt(self.mu)}{extra})"

    def inertia_z(self) -> float:
        """Moment of inertia about the vertical axis through the centre of mass [kg m²]."""
        return float(_native.object_inertia(self, np.zeros(1))[0][0])

    def inertia(self, theta: ArrayLike) -> dict[str, NDArray[np.float64]]:
        """Second moments of mass about the centre, in Σm, at heading ``theta`` [rad].

        Returns a dict with ``"i_z"``, ``"i_x"`` (about the axis parallel to
        x_m: the paper's I_x(θ) of eq. 6), ``"i_y"`` and ``"i_xy"`` [kg m²],
        each an array shaped like ``theta``."""
        th = float_nd("theta", theta)
        flat = np.ravel(th)
        i_z, i_x, i_y, i_xy = _native.object_inertia(self, flat)
        shape = np.shape(th)
        return {
            "i_z": i_z.reshape(shape),
            "i_x": i_x.reshape(shape),
            "i_y": i_y.reshape(shape),
            "i_xy": i_xy.reshape(shape),
        }


@dataclass(frozen=True, repr=False)
class Plate:
    """The plate's extent in Σm [m]: ``x_min < x_max``, ``y_min < y_max``.

    The default is the paper's plate, x ∈ [0, 0.1], y ∈ [-0.05, 0.05]."""

    x_min: float = 0.0
    x_max: float = 0.1
    y_min: float = -0.05
    y_max: float = 0.05

    def __post_init__(self) -> None:
        for name in ("x_min", "x_max", "y_min", "y_max"):
            object.__setattr__(self, name, real(f"Plate.{name}", getattr(self, name)))
        _native.check_plate(self)

    def __repr__(self) -> str:
        return (
            f"Plate(x_min={fmt(self.x_min)}, x_max={fmt(self.x_max)}, "
            f"y_min={fmt(self.y_min)}, y_max={fmt(self.y_max)})"
        )

    @property
    def centre(self) -> tuple[float, float]:
        """The plate's centre (x, y) [m]."""
        return (0.5 * (self.x_min + self.x_max), 0.5 * (self.y_min + self.y_max))


def _default_cells() -> int:
    return int(_native.default_cells_across())


@dataclass(frozen=True, repr=False)
class Model:
    """The plant: object, plate, gravity and the contact patch's resolution.

    Args:
        object: the manipulated :class:`Object`.
        plate: the plate's extent (default: the paper's plate).
        gravity: gravitational acceleration [m/s²] (> 0; default standard gravity).
        cells_across: cells across the object's contact patch (the friction
            integral's resolution; default: the core's default).
    """

    object: Object
    plate: Plate = field(default_factory=Plate)
    gravity: float = STANDARD_GRAVITY
    cells_across: int = field(default_factory=_default_cells)

    def __post_init__(self) -> None:
        if not isinstance(self.object, Object):
            raise PlateTypeError(f"Model.object: expected hyperplate.Object, got {type(self.object).__name__}")
        if not isinstance(self.plate, Plate):
            raise PlateTypeError(f"Model.plate: expected hyperplate.Plate, got {type(self.plate).__name__}")
        object.__setattr__(self, "gravity", real("Model.gravity", self.gravity))
        object.__setattr__(self, "cells_across", i64("Model.cells_across", self.cells_across))
        _native.check_model(self)

    def __repr__(self) -> str:
        return (
            f"Model(object={self.object!r}, plate={self.plate!r}, "
            f"gravity={fmt(self.gravity)}, cells_across={self.cells_across})"
        )

    @classmethod
    def paper_disk(cls) -> Model:
        """The paper's experiment: a disk of 48 g, r = 34 mm, μ = 0.6, on the
        default plate, under standard gravity."""
        p = _native.paper_disk()
        return cls(
            object=Object(shape=Disk(radius=p["radius"]), mass=p["mass"], mu=p["mu"]),
            plate=Plate(x_min=p["x_min"], x_max=p["x_max"], y_min=p["y_min"], y_max=p["y_max"]),
            gravity=p["gravity"],
            cells_across=int(p["cells_across"]),
        )

    def with_mu(self, mu: float) -> Model:
        """A copy with another (kinetic) friction coefficient μ; a static
        coefficient, if set, is kept."""
        o = self.object
        return Model(
            object=Object(
                shape=o.shape, mass=o.mass, mu=mu, mu_static=o.mu_static, com_height=o.com_height
            ),
            plate=self.plate,
            gravity=self.gravity,
            cells_across=self.cells_across,
        )


@dataclass(frozen=True, repr=False)
class ObjectState:
    """The object's state: pose in Σm and velocity *relative to the plate*.

    Args:
        x, y: centre of mass [m].
        theta: heading [rad], counter-clockwise seen from +z.
        vx, vy: velocity of the centre relative to the plate [m/s].
        omega: angular velocity relative to the plate [rad/s].
    """

    x: float
    y: float
    theta: float = 0.0
    vx: float = 0.0
    vy: float = 0.0
    omega: float = 0.0

    def __post_init__(self) -> None:
        for name in ("x", "y", "theta", "vx", "vy", "omega"):
            object.__setattr__(self, name, real(f"ObjectState.{name}", getattr(self, name)))

    def __repr__(self) -> str:
        return (
            f"ObjectState(x={fmt(self.x)}, y={fmt(self.y)}, theta={fmt(self.theta)}, "
            f"vx={fmt(self.vx)}, vy={fmt(self.vy)}, omega={fmt(self.omega)})"
        )

    def as_array(self) -> NDArray[np.float64]:
        """``[x, y, theta, vx, vy, omega]`` as a float64 array."""
        return np.array([self.x, self.y, self.theta, self.vx, self.vy, self.omega])

    @classmethod
    def coerce(cls, value: ObjectState | Sequence[float] | ArrayLike, name: str = "initial") -> ObjectState:
        """Accept an :class:`ObjectState` or a sequence of 3 (pose) or 6 floats."""
        if isinstance(value, ObjectState):
            return value
        arr = float_array(name, value, ndim=1)
        if arr.shape[0] not in (3, 6):
            raise PlateTypeError(
                f"{name}: expected an ObjectState or a sequence of 3 (x, y, theta) or 6 floats, "
                f"got length {arr.shape[0]}"
            )
        return cls(*(float(v) for v in arr))
