"""The paper's thresholds and rotation direction, through the Python API.

Pins, for the paper's disk (48 g, r = 34 mm, μ = 0.6) on the default plate:
- eq. (1): the object starts sliding along x only when |Ẍ| > μ g, and then
  its acceleration relative to the plate is -(Ẍ - μ g) sgn(Ẍ);
- eq. (2): on a still plate tilted by Θ it slides down the slope only when
  |Θ| > atan μ, with relative acceleration g (sin Θ - μ cos Θ) towards -y
  for Θ > 0;
- Sec. VI-B: X = 8 sin 10πt mm with Θ = -12 sin 10πt deg (anti-phase)
  turns the disk counter-clockwise (the paper measured about 27 deg/s),
  and the in-phase motion turns it clockwise.

Run: ``pytest tests/python/test_thresholds.py``.
"""

from __future__ import annotations

import numpy as np
import pytest

import hyperplate as hp

MU = 0.6
G = hp.STANDARD_GRAVITY
DT = 1e-3


@pytest.fixture(scope="module")
def model() -> hp.Model:
    return hp.Model.paper_disk()


def constant_acceleration(a: float, duration: float) -> hp.SampledTrajectory:
    """X = a t²/2 sampled at 1 kHz (second differences of a quadratic are
    exact, so the core sees Ẍ = a at every sample up to rounding)."""
    t = np.arange(int(round(duration / DT)) + 1) * DT
    return hp.SampledTrajectory(x=0.5 * a * t**2, theta=np.zeros_like(t), t=t)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_eq1_x_sliding_starts_above_mu_g(model: hp.Model, sign: float) -> None:
    duration = 0.2
    # 2 % below the threshold the disk must stick for the whole run: with
    # exact Coulomb friction there is no creep at all, so 1e-12 m is the
    # float noise floor of the implicit step, not a physical tolerance.
    below = hp.simulate(model, constant_acceleration(sign * 0.98 * MU * G, duration), (0.05, 0.0, 0.0))
    assert np.max(np.abs(below.x - 0.05)) < 1e-12
    assert np.all(below.status == hp.ContactStatus.STICK)

    # 2 % above it the disk slides the opposite way with relative
    # acceleration -(a - μg): x_rel = -(a - μg) t²/2. 2 % of the excess is
    # the tolerance: the backward-Euler step lags the exact parabola by
    # O(h/t) = 0.5 % at t = 0.2 s, and the sampled trajectory's edge samples
    # add a little.
    a = sign * 1.02 * MU * G
    above = hp.simulate(model, constant_acceleration(a, duration), (0.05, 0.0, 0.0))
    excess = a - sign * MU * G
    expected = -0.5 * excess * duration**2
    moved = above.x[-1] - 0.05
    assert np.sign(moved) == -sign
    assert moved == pytest.approx(expected, rel=0.02)
    assert above.events.first(hp.ContactStatus.SLIP) is not None
    # x-motion is decoupled from y and θ (paper Sec. V-B): no drift at all.
    assert np.max(np.abs(above.y)) < 1e-12
    assert np.max(np.abs(above.theta)) < 1e-12


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_eq2_slope_sliding_starts_above_atan_mu(model: hp.Model, sign: float) -> None:
    duration = 0.3
    crit = np.arctan(MU)
    below = hp.simulate(model, hp.ConstantPlate(theta=sign * (crit - np.deg2rad(0.5))), (0.05, 0.0, 0.0), duration=duration)
    assert np.max(np.abs(below.y)) < 1e-12  # sticks: see eq. 1 test on the noise floor
    assert np.all(below.status == hp.ContactStatus.STICK)

    theta = sign * (crit + np.deg2rad(1.0))
    above = hp.simulate(model, hp.ConstantPlate(theta=theta), (0.05, 0.0, 0.0), duration=duration)
    # Gravity along the tilted plate is -g sin Θ in y (docs/CONVENTIONS.md), so
    # Θ > 0 slides the object towards -y, resisted by μ g cos Θ.
    accel = -np.sign(theta) * G * (np.sin(abs(theta)) - MU * np.cos(abs(theta)))
    expected = 0.5 * accel * duration**2
    # 2 %: backward-Euler lag over 300 steps (O(h/t)), as for eq. 1.
    assert above.y[-1] == pytest.approx(expected, rel=0.02)
    assert np.sign(above.y[-1]) == -sign
    assert np.max(np.abs(above.x - 0.05)) < 1e-12


def rotation_rate_deg_s(model: hp.Model, theta_sign: float, duration: float = 2.0) -> float:
    motion = hp.Sinusoid(x_amplitude=0.008, theta_amplitude=theta_sign * np.deg2rad(12.0), frequency=5.0)
    r = hp.simulate(model, motion, (0.05, 0.0, 0.0), duration=duration)
    assert not r.fell
    return float(np.rad2deg(r.theta[-1] - r.theta[0]) / duration)


def test_antiphase_motion_turns_counter_clockwise(model: hp.Model) -> None:
    rate = rotation_rate_deg_s(model, -1.0)
    # Direction is the contract; the magnitude only has to be the paper's
    # order (27 deg/s measured on the real plate): 10-60 deg/s.
    assert rate > 0
    assert 10.0 < rate < 60.0


def test_inphase_motion_turns_clockwise(model: hp.Model) -> None:
    rate = rotation_rate_deg_s(model, +1.0)
    assert rate < 0
    assert 10.0 < -rate < 60.0


def test_mu_static_sets_the_eq1_threshold_and_mu_the_sliding() -> None:
    # μ_k = 0.4, μ_s = 0.6: 2 % below μ_s g the disk sticks (exactly), though
    # far above μ_k g; 2 % above it breaks away and then slides against μ_k:
    # relative acceleration -(a - μ_k g) once sliding. 2 % tolerance as above.
    disk = hp.Object(shape=hp.Disk(radius=0.034), mass=0.048, mu=0.4, mu_static=0.6)
    model = hp.Model(object=disk)
    duration = 0.2
    below = hp.simulate(model, constant_acceleration(0.98 * 0.6 * G, duration), (0.05, 0.0, 0.0))
    assert np.max(np.abs(below.x - 0.05)) < 1e-12
    a = 1.02 * 0.6 * G
    above = hp.simulate(model, constant_acceleration(a, duration), (0.05, 0.0, 0.0))
    expected = -0.5 * (a - 0.4 * G) * duration**2
    assert abs((above.x[-1] - 0.05 - expected) / expected) < 0.02


def test_mu_static_is_validated_and_shown() -> None:
    with pytest.raises(hp.OutOfRangeError, match="mu_static"):
        hp.Object(shape=hp.Disk(radius=0.034), mass=0.048, mu=0.6, mu_static=0.5)
    o = hp.Object(shape=hp.Disk(radius=0.034), mass=0.048, mu=0.5, mu_static=0.7)
    assert "mu_static=0.7" in repr(o)
    assert hp.Model(object=o).with_mu(0.6).object.mu_static == 0.7


def test_com_height_tips_a_block_at_atan_b_over_h() -> None:
    # A 40 × 20 mm block with its centre of mass 20 mm up (b/h = 0.5 < μ = 0.8)
    # tips over at tan Θ = b/h, before it can slide: exact to 1e-4 rad.
    block = hp.Object(shape=hp.Rectangle(length=0.04, width=0.02), mass=0.1, mu=0.8, com_height=0.02)
    model = hp.Model(object=block)
    tip = np.arctan(0.5)
    below = hp.simulate(model, hp.ConstantPlate(theta=tip - 1e-4), (0.05, 0.0, 0.0), duration=0.2)
    assert np.all(below.status == hp.ContactStatus.STICK)
    above = hp.simulate(model, hp.ConstantPlate(theta=tip + 1e-4), (0.05, 0.0, 0.0), steps=1)
    assert above.status[-1] == hp.ContactStatus.LIFT_OFF
    with pytest.raises(hp.OutOfRangeError, match="com_height"):
        hp.Object(shape=hp.Disk(radius=0.034), mass=0.048, mu=0.6, com_height=-0.001)
    assert "com_height=0.02" in repr(block)
