"""The hyper plate in MuJoCo, for the peer benchmark (``peers.py``).

The model is written the way a careful MuJoCo user would write it:

- the plate is a 5 mm box under the plane z = 0 (its top face is the contact
  plane and contains the roll axis, as in Σm), on a body with two joints at
  the world origin: a slide along x (X) and a hinge about x (Θ). Both have a
  large armature (1e6 kg, kg m²), so the object's contact forces cannot
  disturb them, and a motor each. The plate is driven kinematically: the
  motor forces are computed in advance so that, with MuJoCo's semi-implicit
  Euler step, every step ends exactly on the trajectory's X and Θ (the
  plate's velocity in a step is the secant one, as for a kinematic body in
  rapier). The plate starts with the trajectory's exact velocity.
- the object is one body with a free joint and the exact inertia of a thin
  lamina of its shape (``<inertial>``: mass, I_xx = ∫y² dm, I_yy = ∫x² dm,
  I_zz = their sum), its centre of mass on the contact plane. Its contact
  geometry is either (a) one geom, a 2 mm thick cylinder or box with its
  bottom face on the contact plane (multi-point convex collision enabled,
  so that a flat face gets more than one contact), or (b) a grid of small
  spheres (radius 1 mm, lowest points on the contact plane, one per
  equal-area cell, about 150) so that the contact pressure can vary across
  the footprint and make a friction moment.
- contacts: condim 3 (Coulomb sliding friction), μ on both geoms (MuJoCo
  takes the larger), elliptic friction cones and impratio 10 (MuJoCo's
  documentation's advice against soft-constraint slip); everything else is
  MuJoCo's default (Newton solver, Euler integrator, contact softness
  solref 0.02 s / 1), except that a setting may make contacts stiffer
  (a shorter solref time constant).

The whole rollout runs in MuJoCo's C loop (``mujoco.rollout``), so the wall
time is the simulator's, not Python's.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

try:
    import mujoco
    from mujoco import rollout as mj_rollout

    AVAILABLE = True
    VERSION: str = mujoco.__version__
except ImportError:  # the optional 'bench' extra is not installed
    AVAILABLE = False
    VERSION = ""

GRAVITY = 9.80665
ARMATURE = 1e6
SPHERE_RADIUS = 1e-3
SPHERES = 150
THICKNESS = 2e-3
SAMPLE = 1e-3

# A plate trajectory: times [s] -> (X, Ẋ, Θ, Θ̇), each shaped like the times.
PlateMotion = Callable[[NDArray[np.float64]], tuple[NDArray[np.float64], ...]]


@dataclass(frozen=True)
class Setting:
    """One MuJoCo configuration: contact representation and time step."""

    contact: str  # "geom" or "spheres"
    dt: float  # [s]
    timeconst: float | None = (
        None  # contact solref time constant [s]; None: MuJoCo's 0.02 s
    )

    @property
    def label(self) -> str:
        what = "1 geom" if self.contact == "geom" else f"~{SPHERES} spheres r 1 mm"
        stiff = (
            "" if self.timeconst is None else f", solref {self.timeconst * 1e3:g} ms"
        )
        return f"{what}, dt {self.dt * 1e3:g} ms{stiff}"


def sphere_grid(
    shape: tuple[str, tuple[float, ...]], n: int = SPHERES
) -> NDArray[np.float64]:
    """Centres (x, y) of a square grid of about ``n`` points, one per
    equal-area cell of the footprint, symmetric about the centroid."""
    kind, dims = shape
    if kind == "disk":
        (r,) = dims
        s = np.sqrt(np.pi * r * r / n)
        k = int(np.ceil(r / s)) + 1
        best: NDArray[np.float64] | None = None
        # The cell size that gives the count closest to n (grid symmetric about 0).
        for scale in np.linspace(0.9, 1.1, 81):
            h = s * scale
            g = (np.arange(-k, k) + 0.5) * h
            xx, yy = np.meshgrid(g, g)
            pts = np.column_stack([xx.ravel(), yy.ravel()])
            pts = pts[np.hypot(pts[:, 0], pts[:, 1]) <= r - 0.5 * SPHERE_RADIUS]
            if best is None or abs(len(pts) - n) < abs(len(best) - n):
                best = pts
        assert best is not None
        return best
    length, width = dims
    nx = max(1, round(np.sqrt(n * length / width)))
    ny = max(1, round(n / nx))
    gx = (np.arange(nx) - 0.5 * (nx - 1)) * length / nx
    gy = (np.arange(ny) - 0.5 * (ny - 1)) * width / ny
    xx, yy = np.meshgrid(gx, gy)
    return np.column_stack([xx.ravel(), yy.ravel()])


def lamina_inertia(
    shape: tuple[str, tuple[float, ...]], mass: float
) -> tuple[float, float, float]:
    """(I_xx, I_yy, I_zz) of a thin uniform lamina about its centroid [kg m²]."""
    kind, dims = shape
    if kind == "disk":
        (r,) = dims
        i = mass * r * r / 4.0
        return i, i, 2.0 * i
    length, width = dims
    ixx = mass * width * width / 12.0
    iyy = mass * length * length / 12.0
    return ixx, iyy, ixx + iyy


def mjcf(
    shape: tuple[str, tuple[float, ...]], mass: float, mu: float, setting: Setting
) -> str:
    """The MJCF model of the plate and the object."""
    ixx, iyy, izz = lamina_inertia(shape, mass)
    fr = f'friction="{mu} 0 0" condim="3"'
    kind, dims = shape
    if setting.contact == "geom":
        if kind == "disk":
            geoms = f'<geom type="cylinder" size="{dims[0]} {THICKNESS / 2}" pos="0 0 {THICKNESS / 2}" {fr}/>'
        else:
            geoms = (
                f'<geom type="box" size="{dims[0] / 2} {dims[1] / 2} {THICKNESS / 2}" '
                f'pos="0 0 {THICKNESS / 2}" {fr}/>'
            )
    else:
        geoms = "\n".join(
            f'<geom type="sphere" size="{SPHERE_RADIUS}" pos="{float(x)!r} {float(y)!r} {SPHERE_RADIUS}" {fr}/>'
            for x, y in sphere_grid(shape)
        )
    multiccd = '<flag multiccd="enable"/>' if setting.contact == "geom" else ""
    solref = (
        ""
        if setting.timeconst is None
        else f'<default><geom solref="{setting.timeconst!r} 1"/></default>'
    )
    return f"""
<mujoco model="hyperplate-peer">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{setting.dt!r}" gravity="0 0 {-GRAVITY!r}" cone="elliptic" impratio="10">
    {multiccd}
  </option>
  {solref}
  <worldbody>
    <body name="plate">
      <joint name="X" type="slide" axis="1 0 0" armature="{ARMATURE}"/>
      <joint name="Theta" type="hinge" axis="1 0 0" armature="{ARMATURE}"/>
      <geom name="plate" type="box" size="0.05 0.05 0.0025" pos="0.05 0 -0.0025" mass="0.1" {fr}/>
    </body>
    <body name="object">
      <freejoint/>
      <inertial pos="0 0 0" mass="{mass!r}" diaginertia="{ixx!r} {iyy!r} {izz!r}"/>
      {geoms}
    </body>
  </worldbody>
  <actuator>
    <motor joint="X" gear="1"/>
    <motor joint="Theta" gear="1"/>
  </actuator>
</mujoco>
"""


def _quat_x(a: float) -> NDArray[np.float64]:
    return np.array([np.cos(a / 2), np.sin(a / 2), 0.0, 0.0])


def _quat_z(a: float) -> NDArray[np.float64]:
    return np.array([np.cos(a / 2), 0.0, 0.0, np.sin(a / 2)])


def _quat_mul(p: NDArray[np.float64], q: NDArray[np.float64]) -> NDArray[np.float64]:
    w1, x1, y1, z1 = p
    w2, x2, y2, z2 = q
    return np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
    )


def run(
    shape: tuple[str, tuple[float, ...]],
    mass: float,
    mu: float,
    start: tuple[float, float, float],
    motion: PlateMotion,
    duration: float,
    setting: Setting,
) -> dict[str, Any]:
    """Run one case; returns the trace every 1 ms (t, x, y, θ in Σm) and the
    wall time of the rollout [s]."""
    if not AVAILABLE:
        raise RuntimeError("mujoco is not installed (pip install '.[bench]')")
    model = mujoco.MjModel.from_xml_string(mjcf(shape, mass, mu, setting))
    data = mujoco.MjData(model)
    dt = setting.dt
    n = round(duration / dt)
    per_sample = round(SAMPLE / dt)
    t = np.arange(n + 1, dtype=np.float64) * dt
    px, pvx, pth, pvth = motion(t)
    # Plate start: exact pose and velocity.
    data.qpos[0], data.qpos[1] = px[0], pth[0]
    data.qvel[0], data.qvel[1] = pvx[0], pvth[0]
    # Object start: at rest on the plate (the plate's velocity at its position).
    x0, y0, th0 = start
    c, s = np.cos(pth[0]), np.sin(pth[0])
    pos = np.array([px[0] + x0, c * y0, s * y0])
    data.qpos[2:5] = pos
    data.qpos[5:9] = _quat_mul(_quat_x(pth[0]), _quat_z(th0))
    omega = np.array([pvth[0], 0.0, 0.0])
    data.qvel[2:5] = np.array([pvx[0], 0.0, 0.0]) + np.cross(
        omega, pos - np.array([px[0], 0.0, 0.0])
    )
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, data.qpos[5:9])
    data.qvel[5:8] = (
        rot.reshape(3, 3).T @ omega
    )  # a free joint's angular velocity is in the body frame
    mujoco.mj_forward(model, data)
    # Joint-space inertia of the two plate joints (armature + the plate).
    full = np.zeros((model.nv, model.nv))
    if hasattr(data, "qM"):  # MuJoCo 3.x
        mujoco.mj_fullM(model, full, data.qM)
    else:
        mujoco.mj_fullM(model, data, full)
    inertia = np.array([full[0, 0], full[1, 1]])
    # Semi-implicit Euler: v_{k+1} = v_k + dt u_k / M, q_{k+1} = q_k + dt v_{k+1}.
    # The secant velocities put every q_{k+1} on the trajectory.
    q = np.column_stack([px, pth])
    v = np.vstack([[pvx[0], pvth[0]], np.diff(q, axis=0) / dt])
    control = inertia * np.diff(v, axis=0) / dt
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state0 = np.zeros(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state0, spec)
    clock = time.perf_counter()
    states, _ = mj_rollout.rollout(model, data, state0[None, :], control[None, :, :])
    wall = time.perf_counter() - clock
    # states[0, k] is the state after step k + 1; FULLPHYSICS = [time, qpos, ...].
    qpos = np.vstack([state0[1 : 1 + model.nq], states[0, :, 1 : 1 + model.nq]])[
        ::per_sample
    ]
    # How closely the plate followed the trajectory (a check of the drive).
    track = float(np.max(np.abs(qpos[:, :2] - q[::per_sample][: len(qpos)])))
    return {
        "wall_s": wall,
        "plate_tracking": track,
        **_relative(qpos, np.arange(len(qpos), dtype=np.float64) * SAMPLE),
    }


def _relative(qpos: NDArray[np.float64], t: NDArray[np.float64]) -> dict[str, Any]:
    """The object's pose in Σm from the plate's joints and its free joint."""
    X, Th = qpos[:, 0], qpos[:, 1]
    pos = qpos[:, 2:5]
    w, a, b, c = qpos[:, 5], qpos[:, 6], qpos[:, 7], qpos[:, 8]
    # World-frame x axis and z axis of the object.
    ex = np.column_stack(
        [1 - 2 * (b * b + c * c), 2 * (a * b + w * c), 2 * (a * c - w * b)]
    )
    ct, st = np.cos(Th), np.sin(Th)

    def to_plate(v: NDArray[np.float64]) -> NDArray[np.float64]:
        # R_x(Θ)ᵀ v
        return np.column_stack(
            [v[:, 0], ct * v[:, 1] + st * v[:, 2], -st * v[:, 1] + ct * v[:, 2]]
        )

    p = to_plate(pos - np.column_stack([X, np.zeros_like(X), np.zeros_like(X)]))
    e = to_plate(ex)
    heading = np.unwrap(np.arctan2(e[:, 1], e[:, 0]))
    fell = bool(
        np.any(
            (p[:, 0] < 0.0)
            | (p[:, 0] > 0.1)
            | (np.abs(p[:, 1]) > 0.05)
            | (p[:, 2] < -0.005)
        )
    )
    return {
        "t": t,
        "x": p[:, 0],
        "y": p[:, 1],
        "theta": heading,
        "z": p[:, 2],
        "fell": fell,
    }
