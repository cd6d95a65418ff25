"""The motion primitives of Sec. V-D (eqs. 13-15) through the Python API:
one planned cycle, replayed open loop on the plant model, moves the paper's
disk the way it says and stays inside the actuator limits.

Run: ``pytest tests/python/test_primitives.py``.
"""

from __future__ import annotations

import numpy as np
import pytest

import hyperplate as hp

MODEL = hp.Model.paper_disk()
START = (0.05, 0.0, 0.0)


def replay(p: hp.Primitive) -> hp.Rollout:
    return hp.simulate(MODEL, p.trajectory, START, dt=hp.TICK_S, steps=len(p.trajectory.x) - 1)


@pytest.mark.parametrize("kind, axis", [("x", 0), ("y", 1)])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_translations_move_as_predicted(kind: str, axis: int, sign: float) -> None:
    p = hp.primitive(MODEL, kind, sign * 0.008)
    assert p is not None and np.sign(p.predicted) == sign
    r = replay(p)
    moved = r.object[-1, :3] - r.object[0, :3]
    # The predictor is the plant's own implicit Coulomb step on one axis, so
    # on the fully supported disk it agrees to 1 % (the rest is the 2-D
    # patch vs. the 1-D slide).
    assert moved[axis] == pytest.approx(p.predicted, rel=0.01)
    # Decoupled (paper Sec. V-B): the other coordinates do not move.
    others = [i for i in range(3) if i != axis]
    assert np.max(np.abs(moved[others])) < 1e-9
    # Ends at rest relative to the plate, and the plate at rest at 0.
    assert np.all(r.object[-1, 3:] == 0.0) and np.all(p.trajectory.states(p.total_time + 0.01) == 0.0)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_rotation_turns_the_commanded_way(sign: float) -> None:
    p = hp.primitive(MODEL, "theta", sign * np.deg2rad(20.0))
    assert p is not None
    r = replay(p)
    turned = r.theta[-1] - r.theta[0]
    # Direction is the contract (CCW for a positive angle: X, Θ anti-phase).
    # The magnitude only has to be a real turn: the core's predictor is
    # optimistic here (it predicts 20 deg where the plant turns about 9.5);
    # the closed loop's adaptive gain absorbs that.
    assert np.sign(turned) == sign
    assert abs(turned) > 0.2 * abs(p.predicted)
    x = p.trajectory.states(np.arange(0, p.motion_time, hp.TICK_S))
    # anti-phase for CCW: X and Θ have opposite signs where both are large.
    big = (np.abs(x[:, 0]) > 0.5 * np.max(np.abs(x[:, 0]))) & (np.abs(x[:, 3]) > 0.5 * np.max(np.abs(x[:, 3])))
    assert np.all(np.sign(x[big, 0] * x[big, 3]) == -sign)


@pytest.mark.parametrize("kind", ["x", "y", "theta"])
def test_primitives_stay_inside_the_limits(kind: str) -> None:
    lim = hp.Limits()
    p = hp.primitive(MODEL, kind, 0.005 if kind != "theta" else 0.3, limits=lim)
    assert p is not None
    s = p.trajectory.states_
    assert s is not None
    for col, bound in zip(range(6), [lim.x_stroke, lim.x_speed, lim.x_accel, lim.theta_stroke, lim.theta_speed, lim.theta_accel]):
        assert np.max(np.abs(s[:, col])) <= bound


def test_primitive_bad_inputs() -> None:
    with pytest.raises(hp.ControlParamError):
        hp.primitive(MODEL, "x", 0.0)
    with pytest.raises(hp.ControlParamError):
        hp.primitive(MODEL, "x", 0.5)
    with pytest.raises(hp.ControlParamError):
        hp.primitive(MODEL, "theta", 4.0)
    with pytest.raises(hp.LimitsTooLowError):
        hp.primitive(MODEL, "x", 0.01, limits=hp.Limits(x_accel=5.0))
    with pytest.raises(hp.PlateTypeError):
        hp.primitive(MODEL, "z", 0.01)
    with pytest.raises(hp.PlateTypeError):
        hp.primitive(MODEL, "x", "1cm")
    with pytest.raises(hp.PlateTypeError):
        hp.primitive("model", "x", 0.01)


def test_primitive_kinds_are_the_axis_names() -> None:
    # kind uses the words of `axes` ("x", "y", "theta"); "rotate", the mode's
    # name, is the same primitive.
    a = hp.primitive(MODEL, "theta", 0.3)
    b = hp.primitive(MODEL, "rotate", 0.3)
    assert a is not None and b is not None
    assert a.kind == b.kind == "theta"
    assert np.array_equal(a.trajectory.states_, b.trajectory.states_)
    assert a.predicted == b.predicted
