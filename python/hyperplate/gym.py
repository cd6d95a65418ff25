"""Gymnasium environments of the hyper plate (optional extra: ``pip install 'hyperplate[gym]'``).

- :class:`PlateEnv`: one plant as a :class:`gymnasium.Env`;
- :class:`PlateVectorEnv`: N plants as a :class:`gymnasium.vector.VectorEnv`,
  stepped together in Rust with the GIL released (results independent of
  the thread count).

Both share one implementation; a vector env seeded with ``seed`` behaves as
N single envs seeded with ``seed, seed + 1, ...`` bit for bit.

**Action** ``(2,)`` in [−1, 1]: the plate's acceleration set-points
(Ẍ / ``limits.x_accel``, Θ̈ / ``limits.theta_accel``), held for the control
period (default 10 ms = 10 plant ticks of 1 ms). Values outside [−1, 1] are
clipped. Each tick a limiter changes the command only as far as needed to
keep the stroke and speed limits: it brakes (at 0.9 of the acceleration
limit, like the controller's return-to-rest law) so that the plate can
always stop inside the stroke; ``info["clipped"]`` says when it acted.

**Observation** ``(15,)`` float64, fields :data:`OBS_FIELDS` (SI):
the newest vision frame from the sensor model (x, y, cos θ, sin θ, and its
age since capture: noise, rate, latency and dropouts as configured; zeros
and age :data:`MAX_FRAME_AGE` before the first frame), the plate's state
(X, Ẋ, Ẍ, Θ, Θ̇, Θ̈) and the goal (x, y, cos θ, sin θ).

**Reward** per step, with ``d`` the distance of the true pose to the goal
set (the tolerance box)::

    d = hypot(max(0, |x − x_G| − tol), max(0, |y − y_G| − tol)) / position_scale
        + max(0, |wrap(θ − θ_G)| − tol_angle) / angle_scale
    r = −d · period − action_cost · |a|² · period
        + success_bonus (on success) − fall_penalty (on a fall)

(:class:`RewardConfig`; the return is about −∫d dt plus the bonus.)

**Termination**: success when the true pose has been inside the tolerance
for ``hold_time`` (default 0.2 s) at the ends of consecutive steps; or a fall
(the centre of mass left the plate). **Truncation**: ``max_episode_time``
(default 10 s).

**Reset** (seeded, :class:`ResetDistribution`): start and goal poses
uniform in the documented boxes (object at rest, plate level at rest), the
plant's μ uniform in ``mu``, the shape uniform among ``shapes`` (default: the
model's), and a sensor seed; all drawn from the env's generator in that
order. ``reset(options={"start": (x, y, θ), "goal": (x, y, θ), "mu": μ})``
overrides any of them (after the draws, so the stream stays the same).

``info`` holds the privileged truth: ``"object"`` (true state), ``"mu"``,
``"is_success"``, ``"fell"``, ``"clipped"``, ``"t"``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, cast

import numpy as np
from numpy.typing import NDArray

try:
    import gymnasium
    from gymnasium import spaces
    from gymnasium.utils import seeding
    from gymnasium.vector import AutoresetMode, VectorEnv
    from gymnasium.vector.utils import batch_space
except ImportError as e:  # pragma: no cover - exercised without the extra
    raise ImportError("hyperplate.gym needs gymnasium: pip install 'hyperplate[gym]'") from e

from . import _native
from ._conv import real
from ._errors import OutOfRangeError, PlateTypeError
from .control import TICK_S, Limits, Run, SensorModel, Tolerance
from .model import Model, Shape

__all__ = [
    "OBS_FIELDS",
    "MAX_FRAME_AGE",
    "ResetDistribution",
    "RewardConfig",
    "PlateEnv",
    "PlateVectorEnv",
    "PlanFollower",
    "ENV_ID",
    "limit",
]

OBS_FIELDS: tuple[str, ...] = (
    "frame_x", "frame_y", "frame_cos", "frame_sin", "frame_age",
    "plate_x", "plate_x_dot", "plate_x_ddot", "plate_theta", "plate_theta_dot", "plate_theta_ddot",
    "goal_x", "goal_y", "goal_cos", "goal_sin",
)
"""Names of the observation's entries, in order (SI: m, m/s, rad, s, ...)."""

MAX_FRAME_AGE: float = 1.0
"""Frame age [s] reported before the first frame (and the cap of the age)."""

_FELL = 3


@dataclass(frozen=True)
class ResetDistribution:
    """What a reset draws, uniformly, from the env's generator (in this order).

    Attributes:
        start_x, start_y, start_theta: (low, high) of the start pose [m, m, rad].
        goal_x, goal_y, goal_theta: (low, high) of the goal pose.
        mu: (low, high) of the plant's friction coefficient.
        shapes: candidate object shapes (uniform choice); empty: the model's.

    The default boxes sit inside the controller's reachable region of the
    paper's disk on the paper's plate (x ∈ [18, 82] mm, |y| ≤ 32 mm).
    """

    start_x: tuple[float, float] = (0.03, 0.07)
    start_y: tuple[float, float] = (-0.02, 0.02)
    start_theta: tuple[float, float] = (-np.pi, np.pi)
    goal_x: tuple[float, float] = (0.03, 0.07)
    goal_y: tuple[float, float] = (-0.02, 0.02)
    goal_theta: tuple[float, float] = (-np.pi, np.pi)
    mu: tuple[float, float] = (0.5, 0.7)
    shapes: tuple[Shape, ...] = ()

    def _bounds(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        rows = [self.start_x, self.start_y, self.start_theta, self.goal_x, self.goal_y, self.goal_theta, self.mu]
        a = np.array([[real("low", lo), real("high", hi)] for lo, hi in rows], dtype=np.float64)
        if not np.all(np.isfinite(a)) or np.any(a[:, 0] > a[:, 1]):
            raise PlateTypeError(f"ResetDistribution: every range must be finite (low, high) with low <= high, got {rows}")
        return a[:, 0].copy(), a[:, 1].copy()


@dataclass(frozen=True)
class RewardConfig:
    """Weights of the reward (see the module docs)."""

    position_scale: float = 0.01
    """Position error counted as one unit [m]."""
    angle_scale: float = float(np.deg2rad(10.0))
    """Heading error counted as one unit [rad]."""
    success_bonus: float = 10.0
    fall_penalty: float = 10.0
    action_cost: float = 0.0
    """Weight of |a|² (normalised action) per second."""


def _wrap(a: NDArray[np.float64]) -> NDArray[np.float64]:
    w: NDArray[np.float64] = np.mod(a + np.pi, 2.0 * np.pi) - np.pi
    return w


@dataclass
class _Core:
    """N plants with the goal, reward and termination bookkeeping."""

    n: int
    model: Model
    limits: Limits
    sensor: SensorModel
    tolerance: Tolerance
    control_period: float
    max_episode_time: float
    hold_time: float
    reset_dist: ResetDistribution
    reward: RewardConfig
    threads: int
    native: Any = field(init=False)
    models: list[Model] = field(init=False)
    substeps: int = field(init=False)
    max_steps: int = field(init=False)
    hold_steps: int = field(init=False)

    def __post_init__(self) -> None:
        if not isinstance(self.model, Model):
            raise PlateTypeError(f"model: expected hyperplate.Model, got {type(self.model).__name__}")
        for name, val, cls in (("limits", self.limits, Limits), ("sensor", self.sensor, SensorModel),
                               ("tolerance", self.tolerance, Tolerance)):
            if not isinstance(val, cls):
                raise PlateTypeError(f"{name}: expected hyperplate.{cls.__name__}, got {type(val).__name__}")
        period = real("control_period", self.control_period)
        k = int(round(period / TICK_S))
        if not (k >= 1 and abs(k * TICK_S - period) <= 1e-9 and k <= 100_000):
            err = OutOfRangeError(
                f"control_period = {period!r} is out of range: expected a whole number of {TICK_S} s ticks, at least one"
            )
            err.name, err.value, err.expected = "control_period", period, "a multiple of the 1 ms tick"
            raise err
        self.substeps = k
        self.control_period = k * TICK_S
        self.max_steps = max(1, int(round(real("max_episode_time", self.max_episode_time) / self.control_period)))
        self.hold_steps = max(1, int(np.ceil(real("hold_time", self.hold_time) / self.control_period - 1e-9)))
        self.low, self.high = self.reset_dist._bounds()
        shapes = self.reset_dist.shapes
        self.models = [self.model] if not shapes else [
            Model(object=type(self.model.object)(shape=s, mass=self.model.object.mass, mu=self.model.object.mu),
                  plate=self.model.plate, gravity=self.model.gravity, cells_across=self.model.cells_across)
            for s in shapes
        ]
        self.native = _native.EnvBatch(self.n, self.models, self.limits, self.sensor, TICK_S, self.substeps, self.threads)
        self.goal = np.zeros((self.n, 3))
        self.mu = np.zeros(self.n)
        self.shape_index = np.zeros(self.n, dtype=np.int64)
        self.steps = np.zeros(self.n, dtype=np.int64)
        self.held = np.zeros(self.n, dtype=np.int64)
        self.object = np.zeros((self.n, 6))
        self.plate = np.zeros((self.n, 6))
        self.frame = np.zeros((self.n, 3))
        self.frame_age = np.full(self.n, MAX_FRAME_AGE)
        self.accel = np.array([self.limits.x_accel, self.limits.theta_accel])

    def reset(
        self, idx: NDArray[np.int64], rngs: Sequence[np.random.Generator], options: dict[str, Any] | None = None
    ) -> None:
        k = len(idx)
        draws = np.zeros((k, 7))
        shape_i = np.zeros(k, dtype=np.int64)
        seeds = np.zeros(k, dtype=np.uint64)
        for j, rng in enumerate(rngs):
            draws[j] = rng.uniform(self.low, self.high)
            shape_i[j] = rng.integers(len(self.models)) if len(self.models) > 1 else 0
            seeds[j] = rng.integers(0, 2**63, dtype=np.uint64)
        for key, cols in (("start", slice(0, 3)), ("goal", slice(3, 6)), ("mu", slice(6, 7))):
            if options and options.get(key) is not None:
                v = np.asarray(options[key], dtype=np.float64)
                width = cols.stop - cols.start
                if v.shape not in ((width,), (k, width), ()) or (v.shape == () and width != 1):
                    raise PlateTypeError(f"options[{key!r}]: expected shape ({width},) or ({k}, {width}), got {v.shape}")
                draws[:, cols] = np.broadcast_to(v.reshape(-1, width) if v.ndim else v.reshape(1, 1), (k, width))
        initial = np.zeros((k, 6))
        initial[:, :3] = draws[:, :3]
        self.native.reset(idx.astype(np.int64), initial, shape_i, draws[:, 6].copy(), seeds)
        self.goal[idx] = draws[:, 3:6]
        self.mu[idx] = draws[:, 6]
        self.shape_index[idx] = shape_i
        self.steps[idx] = 0
        self.held[idx] = 0
        self.object[idx] = initial
        self.plate[idx] = 0.0
        self.frame[idx] = 0.0
        self.frame_age[idx] = MAX_FRAME_AGE

    def obs(self) -> NDArray[np.float64]:
        o = np.empty((self.n, len(OBS_FIELDS)))
        o[:, 0:2] = self.frame[:, 0:2]
        has = self.frame_age < MAX_FRAME_AGE
        o[:, 2] = np.where(has, np.cos(self.frame[:, 2]), 0.0)
        o[:, 3] = np.where(has, np.sin(self.frame[:, 2]), 0.0)
        o[:, 4] = self.frame_age
        o[:, 5:11] = self.plate
        o[:, 11:13] = self.goal[:, 0:2]
        o[:, 13] = np.cos(self.goal[:, 2])
        o[:, 14] = np.sin(self.goal[:, 2])
        return o

    def step(self, action: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                                        NDArray[np.bool_], NDArray[np.bool_], dict[str, Any]]:
        a = np.clip(np.asarray(action, dtype=np.float64).reshape(self.n, 2), -1.0, 1.0)
        d = self.native.step(np.ascontiguousarray(a))
        self.object, self.plate, self.frame = d["object"], d["plate"], d["frame"]
        cap, tick = d["frame_capture_tick"], d["tick"].astype(np.int64)
        self.frame_age = np.where(cap >= 0, np.minimum((tick - cap) * TICK_S, MAX_FRAME_AGE), MAX_FRAME_AGE)
        self.steps += 1
        tol, tol_a = self.tolerance.position, self.tolerance.angle
        e = self.object[:, :3] - self.goal
        ex = np.maximum(np.abs(e[:, 0]) - tol, 0.0)
        ey = np.maximum(np.abs(e[:, 1]) - tol, 0.0)
        ea = np.maximum(np.abs(_wrap(e[:, 2])) - tol_a, 0.0)
        inside = (ex == 0.0) & (ey == 0.0) & (ea == 0.0)
        self.held = np.where(inside, self.held + 1, 0)
        fell = d["status"] == _FELL
        success = (self.held >= self.hold_steps) & ~fell
        rc = self.reward
        dist = np.hypot(ex, ey) / rc.position_scale + ea / rc.angle_scale
        p = self.control_period
        reward = -dist * p - rc.action_cost * np.sum(a * a, axis=1) * p
        reward = reward + np.where(success, rc.success_bonus, 0.0) - np.where(fell, rc.fall_penalty, 0.0)
        terminated = success | fell
        truncated = (self.steps >= self.max_steps) & ~terminated
        info = {
            "object": self.object.copy(), "mu": self.mu.copy(), "is_success": success, "fell": fell,
            "clipped": d["clipped"], "t": self.steps * p,
        }
        return self.obs(), reward, terminated, truncated, info


def _obs_space(model: Model, limits: Limits) -> spaces.Box:
    pl = model.plate
    span = max(pl.x_max - pl.x_min, pl.y_max - pl.y_min)
    lo = np.array([
        pl.x_min - span, pl.y_min - span, -1, -1, 0,
        -limits.x_stroke, -limits.x_speed, -limits.x_accel,
        -limits.theta_stroke, -limits.theta_speed, -limits.theta_accel,
        pl.x_min, pl.y_min, -1, -1,
    ], dtype=np.float64)
    hi = np.array([
        pl.x_max + span, pl.y_max + span, 1, 1, MAX_FRAME_AGE,
        limits.x_stroke, limits.x_speed, limits.x_accel,
        limits.theta_stroke, limits.theta_speed, limits.theta_accel,
        pl.x_max, pl.y_max, 1, 1,
    ], dtype=np.float64)
    return spaces.Box(lo, hi, dtype=np.float64)


def _action_space() -> spaces.Box:
    return spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float64)


def _render(core: _Core, i: int, fig_cache: dict[str, Any]) -> NDArray[np.uint8]:
    """Top view of env ``i`` (the plate, the object's true outline, the goal
    dashed, the newest frame as a cross) as an RGB array."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

    if "fig" not in fig_cache:
        fig = Figure(figsize=(4, 4), dpi=80)
        FigureCanvasAgg(fig)
        fig_cache["fig"], fig_cache["ax"] = fig, fig.add_subplot(1, 1, 1)
    fig, ax = fig_cache["fig"], fig_cache["ax"]
    ax.clear()
    pl = core.model.plate
    ax.add_patch(Rectangle((pl.x_min * 1e3, pl.y_min * 1e3), (pl.x_max - pl.x_min) * 1e3,
                                              (pl.y_max - pl.y_min) * 1e3, fc="0.92", ec="0.3"))
    outline = np.asarray(core.models[int(core.shape_index[i])].object.shape.outline())

    def draw(pose: NDArray[np.float64], **kw: Any) -> None:
        c, s = np.cos(pose[2]), np.sin(pose[2])
        pts = (outline @ np.array([[c, s], [-s, c]]) + pose[:2]) * 1e3
        ax.fill(pts[:, 0], pts[:, 1], **kw)
        r = 0.6 * float(np.max(np.hypot(outline[:, 0], outline[:, 1])))
        ax.plot([pose[0] * 1e3, (pose[0] + c * r) * 1e3], [pose[1] * 1e3, (pose[1] + s * r) * 1e3],
                color=kw.get("ec", "k"), lw=1)

    draw(core.goal[i], fc="none", ec="tab:green", ls="--", lw=1.5)
    draw(core.object[i, :3], fc="tab:orange", ec="tab:red", alpha=0.7)
    if core.frame_age[i] < MAX_FRAME_AGE:
        ax.plot(core.frame[i, 0] * 1e3, core.frame[i, 1] * 1e3, "b+", ms=10)
    ax.set_xlim(pl.x_min * 1e3 - 5, pl.x_max * 1e3 + 5)
    ax.set_ylim(pl.y_min * 1e3 - 5, pl.y_max * 1e3 + 5)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    pp = core.plate[i]
    ax.set_title(f"t = {core.steps[i] * core.control_period:.2f} s   X = {pp[0] * 1e3:.1f} mm   "
                 f"Θ = {np.rad2deg(pp[3]):.1f}°", fontsize=8)
    fig.tight_layout()
    fig.canvas.draw()
    buf = np.asarray(fig.canvas.buffer_rgba())
    rgb: NDArray[np.uint8] = buf[:, :, :3].copy()
    return rgb


def _core_args(
    model: Model | None, limits: Limits | None, sensor: SensorModel | None, tolerance: Tolerance | None,
    control_period: float, max_episode_time: float, hold_time: float, reset: ResetDistribution | None,
    reward: RewardConfig | None,
) -> dict[str, Any]:
    return dict(
        model=Model.paper_disk() if model is None else model,
        limits=Limits() if limits is None else limits,
        sensor=SensorModel() if sensor is None else sensor,
        tolerance=Tolerance() if tolerance is None else tolerance,
        control_period=control_period, max_episode_time=max_episode_time, hold_time=hold_time,
        reset_dist=ResetDistribution() if reset is None else reset,
        reward=RewardConfig() if reward is None else reward,
    )


class PlateEnv(gymnasium.Env[NDArray[np.float64], NDArray[np.float64]]):
    """One hyper plate as a Gymnasium environment (see the module docs).

    Args:
        model: the plant (default :meth:`Model.paper_disk`); its μ is
            replaced by each reset's draw.
        limits: actuator limits (default :class:`~hyperplate.Limits`).
        sensor: the vision model (default :class:`~hyperplate.SensorModel`;
            its seed is replaced by each reset's draw).
        tolerance: the goal tolerance (default :class:`~hyperplate.Tolerance`).
        control_period: how long an action is held [s], a multiple of 1 ms.
        max_episode_time: truncation [s]. hold_time: success hold [s].
        reset: :class:`ResetDistribution`. reward: :class:`RewardConfig`.
        render_mode: ``None`` or ``"rgb_array"``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(
        self,
        model: Model | None = None,
        *,
        limits: Limits | None = None,
        sensor: SensorModel | None = None,
        tolerance: Tolerance | None = None,
        control_period: float = 0.01,
        max_episode_time: float = 10.0,
        hold_time: float = 0.2,
        reset: ResetDistribution | None = None,
        reward: RewardConfig | None = None,
        render_mode: str | None = None,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise PlateTypeError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
        self._core = _Core(n=1, threads=1, **_core_args(model, limits, sensor, tolerance, control_period,
                                                         max_episode_time, hold_time, reset, reward))
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": int(round(1.0 / self._core.control_period))}
        self.observation_space = cast("spaces.Space[NDArray[np.float64]]", _obs_space(self._core.model,
                                                                                     self._core.limits))
        self.action_space = cast("spaces.Space[NDArray[np.float64]]", _action_space())
        self._fig: dict[str, Any] = {}
        self._ready = False

    @property
    def control_period(self) -> float:
        """The control period [s]."""
        return self._core.control_period

    @property
    def goal(self) -> NDArray[np.float64]:
        """The current goal (x, y, θ)."""
        g: NDArray[np.float64] = self._core.goal[0].copy()
        return g

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float64], dict[str, Any]]:
        super().reset(seed=seed)
        self._core.reset(np.array([0]), [self.np_random], options)
        self._ready = True
        c = self._core
        return c.obs()[0], {"object": c.object[0].copy(), "mu": float(c.mu[0])}

    def step(
        self, action: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], float, bool, bool, dict[str, Any]]:
        if not self._ready:
            raise PlateTypeError("PlateEnv.step before reset")
        obs, r, term, trunc, info = self._core.step(np.asarray(action, dtype=np.float64).reshape(1, 2))
        one = {k: (v[0].item() if np.ndim(v) == 1 else v[0]) for k, v in info.items()}
        if term[0] or trunc[0]:
            self._ready = False
        return obs[0], float(r[0]), bool(term[0]), bool(trunc[0]), one

    def render(self) -> NDArray[np.uint8] | None:
        if self.render_mode != "rgb_array":
            return None
        return _render(self._core, 0, self._fig)


class PlateVectorEnv(VectorEnv[NDArray[np.float64], NDArray[np.float64], NDArray[Any]]):
    """N hyper plates stepped together in Rust (see the module docs).

    Takes the arguments of :class:`PlateEnv` plus ``num_envs`` and
    ``threads`` (default :func:`~hyperplate.default_threads`; the results do
    not depend on it). Autoreset is ``NEXT_STEP`` (Gymnasium's default): the
    step after an episode ended resets that env, ignores its action and
    returns its first observation with reward 0.

    ``reset(seed=s)`` seeds env ``i`` with ``s + i`` (or ``seed`` may be a
    list of N seeds); ``options={"reset_mask": mask}`` resets only some.
    ``info`` holds arrays over the envs.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50, "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int,
        model: Model | None = None,
        *,
        limits: Limits | None = None,
        sensor: SensorModel | None = None,
        tolerance: Tolerance | None = None,
        control_period: float = 0.01,
        max_episode_time: float = 10.0,
        hold_time: float = 0.2,
        reset: ResetDistribution | None = None,
        reward: RewardConfig | None = None,
        render_mode: str | None = None,
        threads: int | None = None,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise PlateTypeError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
        th = _native.default_threads() if threads is None else int(threads)
        self._core = _Core(n=int(num_envs), threads=th, **_core_args(
            model, limits, sensor, tolerance, control_period, max_episode_time, hold_time, reset, reward))
        self.num_envs = self._core.n
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": int(round(1.0 / self._core.control_period))}
        self.single_observation_space = _obs_space(self._core.model, self._core.limits)
        self.single_action_space = _action_space()
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._rngs: list[np.random.Generator] = []
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self._fig: dict[str, Any] = {}
        self._ready = False

    @property
    def control_period(self) -> float:
        """The control period [s]."""
        return self._core.control_period

    @property
    def goal(self) -> NDArray[np.float64]:
        """The current goals ``(N, 3)``."""
        return self._core.goal.copy()

    def reset(
        self, *, seed: int | Sequence[int] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float64], dict[str, Any]]:
        n = self.num_envs
        if seed is None:
            seeds: list[int | None] = [None] * n
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(n)]
        else:
            seeds = [None if s is None else int(s) for s in seed]
            if len(seeds) != n:
                raise PlateTypeError(f"seed: expected an int or {n} seeds, got {len(seeds)}")
        mask = np.ones(n, dtype=bool)
        if options and "reset_mask" in options:
            mask = np.asarray(options["reset_mask"], dtype=bool)
            if mask.shape != (n,):
                raise PlateTypeError(f"reset_mask: expected shape ({n},), got {mask.shape}")
        if not self._rngs:
            self._rngs = [seeding.np_random(s)[0] for s in seeds]
        else:
            for i in range(n):
                if mask[i] and seeds[i] is not None:
                    self._rngs[i] = seeding.np_random(seeds[i])[0]
        idx = np.flatnonzero(mask)
        self._core.reset(idx, [self._rngs[i] for i in idx], options)
        self._autoreset[idx] = False
        self._ready = True
        c = self._core
        return c.obs(), {"object": c.object.copy(), "mu": c.mu.copy()}

    def step(
        self, actions: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_], NDArray[np.bool_], dict[str, Any]]:
        if not self._ready:
            raise PlateTypeError("PlateVectorEnv.step before reset")
        obs, r, term, trunc, info = self._core.step(actions)
        again = np.flatnonzero(self._autoreset)
        if len(again):
            self._core.reset(again, [self._rngs[i] for i in again])
            obs[again] = self._core.obs()[again]
            r[again] = 0.0
            term[again] = False
            trunc[again] = False
            for k in ("is_success", "fell", "clipped"):
                info[k] = info[k].copy()
                info[k][again] = False
            info["object"][again] = self._core.object[again]
            info["mu"][again] = self._core.mu[again]
            info["t"] = self._core.steps * self._core.control_period
        self._autoreset = term | trunc
        return obs, r, term, trunc, info

    def render(self) -> tuple[NDArray[np.uint8], ...] | None:
        if self.render_mode != "rgb_array":
            return None
        return tuple(_render(self._core, i, self._fig) for i in range(self.num_envs))


def limit(
    plate: Sequence[float] | NDArray[np.float64], action: Sequence[float] | NDArray[np.float64],
    limits: Limits | None = None, dt: float = TICK_S,
) -> tuple[NDArray[np.float64], bool]:
    """What the envs' limiter does in one tick: from the plate state ``plate``
    (X, Ẋ, Ẍ, Θ, Θ̇, Θ̈) and a normalised action (clipped to [−1, 1]), the
    set-point at the end of a tick of ``dt`` [s], and whether the limiter
    changed the command (to keep the stroke and speed limits)."""
    lim = Limits() if limits is None else limits
    if not isinstance(lim, Limits):
        raise PlateTypeError(f"limits: expected hyperplate.Limits, got {type(lim).__name__}")
    p = np.asarray(plate, dtype=np.float64).reshape(-1)
    a = np.asarray(action, dtype=np.float64).reshape(-1)
    if p.shape != (6,) or a.shape != (2,):
        raise PlateTypeError(f"limit: expected plate (6,) and action (2,), got {p.shape} and {a.shape}")
    sp, clipped = _native.env_limit(lim, p.tolist(), np.clip(a, -1.0, 1.0).tolist(), real("dt", dt))
    return np.asarray(sp, dtype=np.float64), bool(clipped)


class PlanFollower:
    """A scripted policy that replays a planned plate motion through an env:
    the expert of imitation learning, and the check that the env's physics
    is the model's.

    ``plan`` is a :class:`~hyperplate.Run` (e.g. from :func:`~hyperplate.plan`
    or :func:`~hyperplate.run`): its plate set-points, one per 1 ms tick.
    Each call (one control period of ``m`` ticks) commands the constant
    accelerations that bring the plate's velocities to the plan's at the
    end of the period, from the plate state in the observation; after the
    plan it commands rest. With a 1 ms control period this reproduces the
    plan's accelerations to within the difference quotient of its
    velocities.

    Call :meth:`reset` at the start of each episode.
    """

    def __init__(self, plan: Run, limits: Limits | None = None, control_period: float = 0.01) -> None:
        self.setpoints = np.asarray(plan.plate, dtype=np.float64)
        self.limits = Limits() if limits is None else limits
        self.ticks = max(1, int(round(real("control_period", control_period) / TICK_S)))
        self.k = 0

    def reset(self) -> None:
        """Back to the start of the plan."""
        self.k = 0

    def __call__(self, obs: NDArray[np.float64]) -> NDArray[np.float64]:
        """The normalised action for the observation ``obs`` (fields :data:`OBS_FIELDS`)."""
        m = self.ticks
        j = (self.k + 1) * m - 1
        self.k += 1
        target = self.setpoints[j] if j < len(self.setpoints) else np.zeros(6)
        v = np.array([obs[6], obs[9]])
        a = (target[[1, 4]] - v) / (m * TICK_S)
        act: NDArray[np.float64] = np.clip(a / [self.limits.x_accel, self.limits.theta_accel], -1.0, 1.0)
        return act


ENV_ID = "hyperplate/Plate-v0"
"""The registered id: ``gymnasium.make(ENV_ID)`` (a :class:`PlateEnv`) and
``gymnasium.make_vec(ENV_ID, num_envs=N, vectorization_mode="vector_entry_point")``
(a :class:`PlateVectorEnv`); keyword arguments go to the constructors."""

if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="hyperplate.gym:PlateEnv",
                       vector_entry_point="hyperplate.gym:PlateVectorEnv")
