"""The Gymnasium environments: the checker passes, seeded resets and steps
are reproducible bit for bit, the vector env equals single envs and does not
depend on the thread count, the limiter keeps the actuator limits, episodes
end as documented, and a replayed plan reaches its goal with the model's
physics (python/examples/gym_replay.py).

Run: ``pytest tests/python/test_gym.py`` (skips without gymnasium).
"""

from __future__ import annotations

import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium", reason="gymnasium not installed (pip install 'hyperplate[gym]')")

import hyperplate as hp  # noqa: E402
from hyperplate.gym import OBS_FIELDS, PlateEnv, PlateVectorEnv, ResetDistribution  # noqa: E402

EXAMPLES = Path(__file__).resolve().parents[2] / "python" / "examples"


def bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a).view(np.uint8)


def test_check_env_passes() -> None:
    from gymnasium.utils.env_checker import check_env

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*spec.*")
        check_env(PlateEnv(render_mode="rgb_array"), skip_render_check=False)


def test_spaces_and_render() -> None:
    env = PlateEnv(render_mode="rgb_array")
    obs, info = env.reset(seed=4)
    assert obs.shape == (len(OBS_FIELDS),) and env.observation_space.contains(obs)
    assert env.action_space.shape == (2,)
    img = env.render()
    assert img is not None and img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 3
    assert img.std() > 0  # not blank
    assert PlateEnv().render() is None


def rollout(env: PlateEnv, seed: int, steps: int) -> list[np.ndarray]:
    obs, _ = env.reset(seed=seed)
    out = [obs]
    rng = np.random.default_rng(seed)
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(rng.uniform(-1, 1, 2))
        out += [obs, np.array([r]), info["object"]]
        if term or trunc:
            break
    return out


def test_seeded_reset_and_steps_are_bit_reproducible() -> None:
    a, b = rollout(PlateEnv(), 11, 30), rollout(PlateEnv(), 11, 30)
    assert all(np.array_equal(bits(x), bits(y)) for x, y in zip(a, b))
    c = rollout(PlateEnv(), 12, 0)
    assert not np.array_equal(a[0], c[0])


def test_vector_env_equals_single_envs_whatever_the_threads() -> None:
    n, steps = 5, 12
    actions = np.random.default_rng(0).uniform(-1, 1, (steps, n, 2))
    runs = []
    for threads in (1, 2, 3):
        v = PlateVectorEnv(n, threads=threads)
        obs, _ = v.reset(seed=100)
        seq = [obs]
        for k in range(steps):
            seq.append(v.step(actions[k])[0])
        runs.append(np.array(seq))
    assert all(np.array_equal(bits(runs[0]), bits(r)) for r in runs[1:])
    for i in range(n):
        e = PlateEnv()
        obs, _ = e.reset(seed=100 + i)
        single = [obs] + [e.step(actions[k, i])[0] for k in range(steps)]
        assert np.array_equal(bits(np.array(single)), bits(runs[0][:, i]))


def test_limiter_keeps_stroke_speed_and_accel() -> None:
    lim = hp.Limits()
    v = PlateVectorEnv(16, control_period=0.002)
    v.reset(seed=1)
    rng = np.random.default_rng(5)
    clipped = 0
    hold = rng.choice([-1.0, 1.0], (16, 2))
    for k in range(400):
        if k % 40 == 0:
            hold = rng.choice([-1.0, 1.0], (16, 2))
        obs, _, _, _, info = v.step(hold * 1.5)  # out of range: clipped to [-1, 1]
        p = obs[:, 5:11]
        assert np.all(np.abs(p[:, 0]) <= lim.x_stroke) and np.all(np.abs(p[:, 1]) <= lim.x_speed)
        assert np.all(np.abs(p[:, 2]) <= lim.x_accel * (1 + 1e-12))
        assert np.all(np.abs(p[:, 3]) <= lim.theta_stroke) and np.all(np.abs(p[:, 4]) <= lim.theta_speed)
        assert np.all(np.abs(p[:, 5]) <= lim.theta_accel * (1 + 1e-12))
        clipped += int(np.sum(info["clipped"]))
    assert clipped > 0


def test_truncation_and_next_step_autoreset() -> None:
    v = PlateVectorEnv(3, max_episode_time=0.05)
    v.reset(seed=2)
    for _ in range(4):
        _, _, term, trunc, _ = v.step(np.zeros((3, 2)))
        assert not trunc.any()
    _, _, term, trunc, _ = v.step(np.zeros((3, 2)))
    assert trunc.all() and not term.any()
    obs, r, term, trunc, info = v.step(np.ones((3, 2)))
    assert np.all(r == 0.0) and not (term | trunc).any()
    assert np.all(obs[:, 5:11] == 0.0)  # fresh episode: plate level at rest
    assert np.all(info["t"] == 0.0)


def test_fall_terminates_with_penalty() -> None:
    # A steep tilt from near the edge: the object slides off.
    env = PlateEnv(reset=ResetDistribution(start_y=(0.04, 0.04), goal_y=(0.0, 0.0)), max_episode_time=5.0)
    env.reset(seed=0)
    for _ in range(500):
        _, r, term, trunc, info = env.step(np.array([0.0, 1.0]))
        if term or trunc:
            break
    assert term and info["fell"] and not info["is_success"] and r < -5.0


def test_reset_distribution_and_options() -> None:
    shapes = (hp.Disk(0.03), hp.Rectangle(0.05, 0.03))
    v = PlateVectorEnv(64, reset=ResetDistribution(mu=(0.4, 0.45), shapes=shapes))
    obs, info = v.reset(seed=9)
    assert np.all((info["mu"] >= 0.4) & (info["mu"] <= 0.45))
    assert set(v._core.shape_index.tolist()) == {0, 1}
    e = PlateEnv()
    obs, info = e.reset(seed=1, options={"start": (0.05, 0.0, 0.1), "goal": (0.06, 0.01, 0.0), "mu": 0.55})
    assert np.array_equal(info["object"][:3], [0.05, 0.0, 0.1]) and info["mu"] == 0.55
    assert np.array_equal(e.goal, [0.06, 0.01, 0.0])


def test_bad_inputs_raise_plate_errors() -> None:
    with pytest.raises(hp.OutOfRangeError):
        PlateEnv(control_period=0.0015)
    e = PlateEnv()
    with pytest.raises(hp.PlateTypeError):
        e.step(np.zeros(2))  # before reset
    e.reset(seed=0)
    with pytest.raises(hp.NonFiniteError):
        e.step(np.array([np.nan, 0.0]))
    with pytest.raises(hp.PlateTypeError):
        PlateEnv(model="disk")  # type: ignore[arg-type]


def test_replayed_plan_reaches_goal_with_the_models_physics() -> None:
    p = subprocess.run([sys.executable, str(EXAMPLES / "gym_replay.py")], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "success=True" in p.stdout


def test_bench_gym_small() -> None:
    p = subprocess.run([sys.executable, str(EXAMPLES / "bench_gym.py"), "-n", "32", "--steps", "10"],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "identical with 1 thread: True" in p.stdout


def test_registered_with_gymnasium() -> None:
    from hyperplate.gym import ENV_ID

    env = gymnasium.make(ENV_ID, control_period=0.005)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (len(OBS_FIELDS),) and env.unwrapped.control_period == 0.005
    venv = gymnasium.make_vec(ENV_ID, num_envs=4, vectorization_mode="vector_entry_point")
    obs, _ = venv.reset(seed=0)
    assert obs.shape == (4, len(OBS_FIELDS))
    from gymnasium.utils.env_checker import check_env

    check_env(gymnasium.make(ENV_ID, render_mode="rgb_array").unwrapped)


def test_limit_is_what_the_env_does() -> None:
    from hyperplate.gym import limit

    env = PlateEnv(control_period=hp.TICK_S)
    obs, _ = env.reset(seed=3)
    rng = np.random.default_rng(0)
    plate = np.zeros(6)
    for _ in range(300):
        a = rng.choice([-1.0, 1.0], 2)
        want, _ = limit(plate, a)
        obs, *_ = env.step(a)
        assert np.array_equal(obs[5:11], want)
        plate = obs[5:11]
    sp, clipped = limit([0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.25, -0.5])
    assert not clipped and sp[2] == 0.25 * hp.Limits().x_accel
    _, clipped = limit([hp.Limits().x_stroke, 0.0, 0.0, 0.0, 0.0, 0.0], [1.0, 0.0])
    assert clipped
    with pytest.raises(hp.NonFiniteError):
        limit([np.nan, 0, 0, 0, 0, 0], [0.0, 0.0])
    with pytest.raises(hp.OutOfRangeError):
        limit(np.zeros(6), [0.0, 0.0], dt=0.5)
