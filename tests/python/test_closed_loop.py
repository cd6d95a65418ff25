"""The closed loop through the Python API: the goal-set scheme reaches the
paper's goals, a closed-loop batch equals the same runs one by one (bit for
bit, any thread count), and bad configurations raise the ControlError tree.

Run: ``pytest tests/python/test_closed_loop.py``.
"""

from __future__ import annotations

import numpy as np
import pytest

import hyperplate as hp

MODEL = hp.Model.paper_disk()


def bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a).view(np.uint8)


def test_x_motion_reaches_the_fig13_goal() -> None:
    # Paper Fig. 13: x from 25.1 mm to 70.0 mm (reached 70.5 mm in 1.4 s).
    r = hp.run(MODEL, hp.Goal.from_mm_deg(70.0, 0.0, 0.0), (0.0251, 0.0, 0.0), axes="x", duration=10.0)
    assert r.reached
    # The tolerance the controller works to (1 mm default) is the bound.
    assert abs(r.final[0] - 0.070) <= hp.Tolerance().position
    # x-motion is decoupled (paper Sec. V-B): y and θ do not move at all.
    assert np.max(np.abs(r.y)) < 1e-9 and np.max(np.abs(r.theta)) < 1e-9
    assert set(np.unique(r.mode_names)) <= {"hold", "translate_x", "done"}
    # The commanded plate never leaves the actuator limits.
    lim = hp.Limits()
    assert np.max(np.abs(r.plate_x)) <= lim.x_stroke
    assert np.max(np.abs(r.plate[:, 2])) <= lim.x_accel
    assert r.settled_time is not None and r.settled_time < r.duration


def test_goal_set_rotates_first_then_translates() -> None:
    # Paper Fig. 19: goal (70 mm, 20 mm, 120 deg) by rotate, then x, then y.
    r = hp.run(MODEL, hp.Goal.from_mm_deg(70.0, 20.0, 120.0), (0.05, 0.0, 0.0), duration=20.0)
    assert r.reached, r
    first = {name: t0 for t0, _, name in reversed(r.phases())}
    assert first["rotate"] < first["translate_x"] < first["translate_y"]
    assert abs(np.angle(np.exp(1j * (r.final[2] - np.deg2rad(120.0))))) <= hp.Tolerance().angle
    assert len(r.events.of("reached")) >= 1
    # The frames the controller saw are noisy copies of the truth: within
    # 6 sigma (0.2 mm default) of the true pose at their capture tick.
    idx = r.frames_capture_tick.astype(np.int64) - 1
    ok = idx >= 0
    err = r.frames[ok, :2] - r.object[idx[ok], :2]
    assert np.max(np.abs(err)) < 6 * hp.SensorModel().sigma_position


def test_plan_replays_open_loop() -> None:
    # plan() = run() with an ideal sensor; replaying its commanded plate
    # motion open loop with simulate() must reproduce the predicted object
    # motion: same plant, same 1 ms steps, same plate states (the sampled
    # trajectory's linear interpolation at t = k h returns sample k up to
    # one rounding of k h / h, so 1e-9 m rather than bitwise).
    p = hp.plan(MODEL, hp.Goal.from_mm_deg(60.0, 0.0, 0.0), (0.04, 0.0, 0.0), axes="x", duration=3.0)
    assert p.reached
    traj = p.plate_trajectory()
    assert traj.dt == hp.TICK_S and len(traj.x) == len(p.t) + 1
    replay = hp.simulate(MODEL, traj, p.initial, dt=hp.TICK_S, steps=len(p.t))
    assert np.max(np.abs(replay.object[1:, :3] - p.object[:, :3])) < 1e-9


def test_plan_passes_controller_mu_through() -> None:
    # plan(controller_mu=...) is run() with an ideal sensor and that μ: the
    # same commanded plate motion, bit for bit, and not the default one.
    goal, start = hp.Goal.from_mm_deg(60.0, 0.0, 0.0), (0.04, 0.0, 0.0)
    p = hp.plan(MODEL, goal, start, axes="x", duration=1.0, controller_mu=0.5)
    r = hp.run(MODEL, goal, start, axes="x", duration=1.0, sensor=hp.SensorModel.ideal(), controller_mu=0.5)
    d = hp.plan(MODEL, goal, start, axes="x", duration=1.0)
    assert np.array_equal(p.plate, r.plate)
    assert not np.array_equal(p.plate, d.plate)


@pytest.fixture(scope="module")
def batch_inputs() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(3)
    n = 5
    initial = np.column_stack([rng.uniform(0.03, 0.045, n), np.zeros(n), np.zeros(n)])
    mu = rng.uniform(0.5, 0.7, n)
    seed = rng.integers(0, 2**63, n).astype(np.uint64)
    return initial, mu, seed


def test_closed_loop_batch_equals_single_runs_bitwise(batch_inputs) -> None:
    initial, mu, seed = batch_inputs
    goal = hp.Goal.from_mm_deg(65.0, 0.0, 0.0)
    ref = hp.run_batch(MODEL, goal, initial, mu=mu, seed=seed, axes="x", duration=1.5, threads=2, record=True)
    for threads in (1, 3):
        other = hp.run_batch(MODEL, goal, initial, mu=mu, seed=seed, axes="x", duration=1.5, threads=threads, record=True)
        assert np.array_equal(bits(ref.final), bits(other.final))
        assert np.array_equal(ref.settled_tick, other.settled_tick)
    assert ref.runs is not None
    for i in range(len(mu)):
        one = hp.run(
            MODEL.with_mu(float(mu[i])), goal, initial[i], axes="x", duration=1.5,
            sensor=hp.SensorModel(seed=int(seed[i])), controller_mu=MODEL.object.mu,
        )
        b = ref.runs[i]
        assert np.array_equal(bits(b.object), bits(one.object)), f"run {i}"
        assert np.array_equal(bits(b.plate), bits(one.plate))
        assert np.array_equal(b.mode, one.mode)
        assert np.array_equal(bits(b.frames), bits(one.frames))
        assert b.settled_tick == one.settled_tick
        assert ref.settled_tick[i] == (-1 if one.settled_tick is None else one.settled_tick)


def test_default_seeds_differ_per_run(batch_inputs) -> None:
    initial, _, _ = batch_inputs
    b = hp.run_batch(MODEL, hp.Goal(0.06, 0.0), initial[:3], axes="x", duration=0.05)
    assert list(b.seed) == [hp.SensorModel().seed + i for i in range(3)]


BAD = [
    (lambda: hp.run(MODEL, hp.Goal(0.2, 0.0), (0.05, 0, 0)), hp.GoalUnreachableError),
    (lambda: hp.run(MODEL, hp.Goal(np.nan, 0.0), (0.05, 0, 0)), hp.GoalNotFiniteError),
    (lambda: hp.run(MODEL, hp.Goal(0.06, 0.0), (0.5, 0, 0)), hp.InitialStateOffPlateError),
    (lambda: hp.run(MODEL, hp.Goal(0.06, 0.0), (0.05, 0, 0), limits=hp.Limits(x_accel=5.0)), hp.LimitsTooLowError),
    (lambda: hp.Limits(x_stroke=-1.0), hp.ControlParamError),
    (lambda: hp.Limits(theta_accel=np.inf), hp.ControlParamError),
    (lambda: hp.SensorModel(dropout_probability=1.0), hp.ControlParamError),
    (lambda: hp.SensorModel(seed=-1), hp.ControlParamError),
    (lambda: hp.run(MODEL, hp.Goal(0.06, 0.0), (0.05, 0, 0), tolerance=hp.Tolerance(position=0.0)), hp.ControlParamError),
    (lambda: hp.run(MODEL, hp.Goal(0.06, 0.0), (0.05, 0, 0), duration=-1.0), hp.OutOfRangeError),
    (lambda: hp.run(MODEL, hp.Goal(0.06, 0.0), (0.05, 0, 0), stop_after_done=-0.1), hp.OutOfRangeError),
    (lambda: hp.run(MODEL, hp.Goal(0.06, 0.0), (0.05, 0, 0), duration=1e9), hp.OutOfRangeError),
    (lambda: hp.run_batch(MODEL, hp.Goal(0.06, 0.0), np.zeros((3000, 3)) + 0.05, duration=10.0, record=True), hp.OutOfRangeError),
    (lambda: hp.SampledTrajectory.from_states(np.full((3, 6), np.nan), dt=0.001), hp.NonFiniteError),
    (lambda: hp.run_batch(MODEL, hp.Goal(0.06, 0.0), np.zeros((2, 3)) + 0.05, mu=[0.5, 7.0], duration=0.01), hp.OutOfRangeError),
]


@pytest.mark.parametrize("call, exc", BAD)
def test_bad_control_values(call, exc) -> None:
    with pytest.raises(exc) as info:
        call()
    assert isinstance(info.value, ValueError) and isinstance(info.value, hp.PlateError)
    assert str(info.value)


def test_limits_too_low_says_what_is_needed() -> None:
    with pytest.raises(hp.LimitsTooLowError) as info:
        hp.run(MODEL, hp.Goal(0.06, 0.0), (0.05, 0, 0), axes="x", limits=hp.Limits(x_accel=5.0))
    e = info.value
    assert "eq. 1" in e.primitive and e.needed > e.limit


BAD_TYPES = [
    lambda: hp.run("model", hp.Goal(0.06, 0.0), (0.05, 0, 0)),
    lambda: hp.run(MODEL, "goal", (0.05, 0, 0)),
    lambda: hp.run(MODEL, (0.06, 0.0), (0.05, 0, 0)),
    lambda: hp.run(MODEL, hp.Goal(0.06, 0.0), (0.05, 0, 0), axes="z"),
    lambda: hp.run(MODEL, hp.Goal(0.06, 0.0), (0.05, 0, 0), axes=1),
    lambda: hp.run(MODEL, hp.Goal(0.06, 0.0), (0.05, 0, 0), limits={"x_accel": 1}),
    lambda: hp.run(MODEL, hp.Goal(0.06, 0.0), (0.05, 0, 0), sensor=hp.Limits()),
    lambda: hp.run(MODEL, hp.Goal(0.06, 0.0), (0.05, 0, 0), duration="1s"),
    lambda: hp.Goal(x="1", y=0.0),
    lambda: hp.Limits(x_accel="fast"),
    lambda: hp.SensorModel(seed=1.5),
    lambda: hp.run_batch(MODEL, hp.Goal(0.06, 0.0), np.zeros((2, 3)), seed=[1], duration=0.01),
    lambda: hp.run_batch(MODEL, hp.Goal(0.06, 0.0), np.zeros((2, 3)), seed=[-1, 2], duration=0.01),
    lambda: hp.run_batch(MODEL, hp.Goal(0.06, 0.0), np.zeros((2, 3)), record=1, duration=0.01),
    lambda: hp.SampledTrajectory.from_states(np.zeros((3, 5)), dt=0.001),
]


@pytest.mark.parametrize("call", BAD_TYPES)
def test_bad_control_types(call) -> None:
    with pytest.raises(hp.PlateTypeError):
        call()
