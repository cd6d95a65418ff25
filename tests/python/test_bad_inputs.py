"""Every public entry point's bad-input path: wrong types raise
``PlateTypeError`` (a ``TypeError``), bad values the class of the core's
error variant (a ``ValueError``), all under ``hyperplate.PlateError``, with
the Rust message saying what is allowed; nothing panics or returns NaN.

Run: ``pytest tests/python/test_bad_inputs.py``.
"""

from __future__ import annotations

import numpy as np
import pytest

import hyperplate as hp
from hyperplate import plot

DISK = hp.Disk(radius=0.034)
MODEL = hp.Model.paper_disk()
SIN = hp.Sinusoid(x_amplitude=0.008, theta_amplitude=-0.2, frequency=5.0)


def test_tree() -> None:
    assert issubclass(hp.OutOfRangeError, hp.PlateValueError)
    assert issubclass(hp.PlateValueError, ValueError) and issubclass(hp.PlateValueError, hp.PlateError)
    assert issubclass(hp.PlateTypeError, TypeError) and issubclass(hp.PlateTypeError, hp.PlateError)
    for cls in (hp.NonFiniteError, hp.InvalidPolygonError, hp.InvalidTrajectoryError, hp.ControlError):
        assert issubclass(cls, hp.PlateValueError)
    assert issubclass(hp.SolverDivergedError, RuntimeError)
    assert issubclass(hp.LogNotFoundError, FileNotFoundError) and issubclass(hp.LogNotFoundError, hp.LogError)


# (constructor, expected exception, message fragment from the Rust core)
VALUE_CASES = [
    (lambda: hp.Disk(radius=0.0), hp.OutOfRangeError, "disk radius [m] = 0 is out of range: expected a radius in (0, 10] m"),
    (lambda: hp.Disk(radius=float("nan")), hp.NonFiniteError, "is not finite"),
    (lambda: hp.Rectangle(length=0.1, width=-1.0), hp.OutOfRangeError, "rectangle width"),
    (lambda: hp.Polygon(vertices=[(0, 0), (1, 0), (0.2, 0.2), (0, 1)]), hp.InvalidPolygonError, "polygon vertex"),
    (lambda: hp.Polygon(vertices=[(0, 0), (1, 0)]), hp.InvalidPolygonError, "polygon vertex"),
    (lambda: hp.Object(shape=DISK, mass=0.0, mu=0.5), hp.OutOfRangeError, "object mass [kg]"),
    (lambda: hp.Object(shape=DISK, mass=0.1, mu=-0.1), hp.OutOfRangeError, "mu in [0, 5]"),
    (lambda: hp.Object(shape=DISK, mass=0.1, mu=float("inf")), hp.NonFiniteError, "friction coefficient"),
    (lambda: hp.Plate(x_min=0.1, x_max=0.0), hp.PlateValueError, "plate"),
    (lambda: hp.Model(object=MODEL.object, gravity=0.0), hp.OutOfRangeError, "gravity"),
    (lambda: hp.Model(object=MODEL.object, cells_across=1), hp.OutOfRangeError, "an integer in 2..=200"),
    (lambda: hp.Model(object=MODEL.object, cells_across=-3), hp.OutOfRangeError, "= -3 is out of range"),
    (lambda: hp.Model(object=MODEL.object, cells_across=2**40), hp.OutOfRangeError, "2..=200"),
    (lambda: hp.Sinusoid(x_amplitude=0.01, theta_amplitude=0.0, frequency=0.0), hp.OutOfRangeError, "sinusoid frequency"),
    (lambda: hp.Sinusoid(x_amplitude=float("nan"), theta_amplitude=0.0, frequency=1.0), hp.NonFiniteError, "amplitude"),
    (lambda: hp.ConstantPlate(theta=float("inf")), hp.NonFiniteError, "not finite"),
    (lambda: hp.SampledTrajectory(x=[0, 1, 2], theta=[0, 1], dt=0.001), hp.InvalidTrajectoryError, "different lengths"),
    (lambda: hp.SampledTrajectory(x=[0, 1], theta=[0, 1], dt=0.001), hp.InvalidTrajectoryError, "at least 3"),
    (lambda: hp.SampledTrajectory(x=[0, np.nan, 2], theta=[0, 1, 2], dt=0.001), hp.InvalidTrajectoryError, "NaN"),
    (lambda: hp.SampledTrajectory(x=[0, 1, 2], theta=[0, 1, 2], dt=0.0), hp.OutOfRangeError, "dt [s]"),
    (lambda: hp.SampledTrajectory(x=[0, 1, 2], theta=[0, 1, 2], t=[0, 0.1, 0.3]), hp.InvalidTrajectoryError, "uniformly"),
    (lambda: hp.SampledTrajectory(x=[0, 1, 2], theta=[0, 1, 2], t=[1, 2, 3]), hp.InvalidTrajectoryError, "start at 0"),
    (lambda: hp.SampledTrajectory(x=[0, 1, 2], theta=[0, 1, 2], t=[0, 1]), hp.InvalidTrajectoryError, "samples"),
    (lambda: hp.simulate(MODEL, SIN, (np.nan, 0.0, 0.0), steps=5), hp.NonFiniteError, "object x [m]"),
    (lambda: hp.simulate(MODEL, SIN, (0.05, 0.0, 0.0), steps=5, dt=0.0), hp.OutOfRangeError, "dt [s] = 0.0"),
    (lambda: hp.simulate(MODEL, SIN, (0.05, 0.0, 0.0), steps=5, dt=1.0), hp.OutOfRangeError, "(0, 0.01] s"),
    (lambda: hp.simulate(MODEL, SIN, (0.05, 0.0, 0.0), steps=-1), hp.OutOfRangeError, "steps = -1"),
    (lambda: hp.simulate(MODEL, SIN, (0.05, 0.0, 0.0), duration=1.0, dt=0.0), hp.OutOfRangeError, "dt [s] = 0.0"),
    (lambda: hp.simulate_batch(MODEL, SIN, np.zeros((1, 3)), duration=1.0, dt=np.nan), hp.OutOfRangeError, "dt [s]"),
    (lambda: hp.simulate(MODEL, SIN, (0.05, 0.0, 0.0), duration=-1.0), hp.OutOfRangeError, "duration"),
    (lambda: hp.simulate_batch(MODEL, SIN, np.zeros((2, 3)), steps=2, threads=0), hp.OutOfRangeError, "threads = 0"),
    (lambda: hp.simulate(MODEL, SIN, (0.05, 0.0, 0.0), steps=10**9), hp.OutOfRangeError, "steps = 1000000000"),
    (lambda: hp.simulate_batch(MODEL, SIN, np.zeros((100, 3)), steps=10**6), hp.OutOfRangeError, "kept samples"),
    (lambda: MODEL.with_mu(9.0), hp.OutOfRangeError, "mu in [0, 5]"),
    (lambda: SIN.states([0.0, np.nan]), hp.NonFiniteError, "time t"),
    (lambda: hp.plan(MODEL, hp.Goal(0.2, 0.0), (0.05, 0.0, 0.0)), hp.GoalUnreachableError, "outside the reachable region"),
]


@pytest.mark.parametrize("call, exc, fragment", VALUE_CASES)
def test_bad_values(call, exc, fragment) -> None:
    with pytest.raises(exc) as info:
        call()
    assert isinstance(info.value, ValueError)
    assert isinstance(info.value, hp.PlateError)
    assert fragment in str(info.value)


def test_structured_attributes() -> None:
    with pytest.raises(hp.OutOfRangeError) as info:
        hp.Disk(radius=-2.0)
    e = info.value
    assert (e.name, e.value, e.expected) == ("disk radius [m]", -2.0, "a radius in (0, 10] m")
    with pytest.raises(hp.InvalidPolygonError) as info:
        hp.Polygon(vertices=[(0, 0), (1, 0), (2, 0)])
    assert isinstance(info.value.index, int) and info.value.reason


TYPE_CASES = [
    lambda: hp.Disk(radius="0.03"),
    lambda: hp.Disk(radius=True),
    lambda: hp.Rectangle(length=None, width=0.1),
    lambda: hp.Polygon(vertices="abc"),
    lambda: hp.Polygon(vertices=[(0, 0, 0), (1, 0, 0), (0, 1, 0)]),
    lambda: hp.Polygon(vertices=[(0, 0), (1,), (0, 1)]),
    lambda: hp.Object(shape="disk", mass=0.1, mu=0.5),
    lambda: hp.Object(shape=DISK, mass=[0.1], mu=0.5),
    lambda: hp.Plate(x_min="0"),
    lambda: hp.Model(object=DISK),
    lambda: hp.Model(object=MODEL.object, plate=(0, 0.1, -0.05, 0.05)),
    lambda: hp.Model(object=MODEL.object, cells_across=16.0),
    lambda: hp.ObjectState(x="a", y=0.0),
    lambda: hp.Sinusoid(x_amplitude=0.01, theta_amplitude=0.0, frequency="5"),
    lambda: hp.SampledTrajectory(x=[0, 1, 2], theta=[0, 1, 2]),
    lambda: hp.SampledTrajectory(x=[0, 1, 2], theta=[0, 1, 2], dt=0.001, t=[0, 0.001, 0.002]),
    lambda: hp.SampledTrajectory(x=[[0, 1, 2]], theta=[0, 1, 2], dt=0.001),
    lambda: hp.SampledTrajectory(x=["a", "b", "c"], theta=[0, 1, 2], dt=0.001),
    lambda: hp.simulate("model", SIN, (0.05, 0, 0), steps=1),
    lambda: hp.simulate(MODEL, "sin", (0.05, 0, 0), steps=1),
    lambda: hp.simulate(MODEL, SIN, (0.05, 0), steps=1),
    lambda: hp.simulate(MODEL, SIN, "origin", steps=1),
    lambda: hp.simulate(MODEL, SIN, (0.05, 0, 0)),  # a sinusoid needs a duration
    lambda: hp.simulate(MODEL, SIN, (0.05, 0, 0), steps=1, duration=1.0),
    lambda: hp.simulate(MODEL, SIN, (0.05, 0, 0), steps=1.5),
    lambda: hp.simulate(MODEL, SIN, (0.05, 0, 0), steps=1, dt="1ms"),
    lambda: hp.simulate(MODEL, (0.001, [0, 1, 2]), (0.05, 0, 0), steps=1),
    lambda: hp.simulate_batch(MODEL, SIN, np.zeros((2, 4)), steps=1),
    lambda: hp.simulate_batch(MODEL, SIN, np.zeros(3), steps=1),
    lambda: hp.simulate_batch(MODEL, SIN, np.zeros((2, 3)), mu=[0.5], steps=1),
    lambda: hp.simulate_batch(MODEL, SIN, np.zeros((2, 3)), steps=1, threads=1.0),
    lambda: hp.simulate_batch(MODEL, SIN, np.zeros((2, 3)), steps=1, keep_trajectories="no"),
    lambda: DISK.contains([[0, 0, 0]]),
    lambda: MODEL.object.inertia("0"),
    lambda: SIN.states("now"),
    lambda: hp.read_log(42),
    lambda: plot.fig13({"t": [0, 1]}),
    lambda: plot.fig15(42),
    lambda: plot.fig17("rollout"),
    lambda: plot.fig19({"t": [0.0, 1.0], "plate_x": [0.0], "plate_theta": [0.0, 0.0], "x": [0, 0], "y": [0, 0], "theta": [0, 0]}),
    lambda: plot.top_view(None, DISK, hp.Plate()),
    lambda: hp.plan("model", hp.Goal(0.06, 0.0), (0.05, 0, 0)),
    lambda: hp.plan(MODEL, hp.Goal(0.06, 0.0), (0.05, 0, 0), sensor="ideal"),
    lambda: hp.Goal.from_mm_deg("70", 0.0),
    lambda: hp.ObjectState.coerce([1, 2, 3, 4]),
    lambda: plot.motion_figure({"t": [0.0], "plate_x": [0.0], "plate_theta": [0.0], "x": [0.0], "y": [0.0], "theta": [0.0]}, ["Z"]),
]


@pytest.mark.parametrize("call", TYPE_CASES)
def test_bad_types(call) -> None:
    with pytest.raises(hp.PlateTypeError) as info:
        call()
    assert isinstance(info.value, TypeError)
    assert str(info.value)


def test_native_rejects_foreign_objects() -> None:
    # The private module checks types itself too (duck-typed by attribute).
    from hyperplate import _native

    with pytest.raises(hp.PlateTypeError, match="expected a shape"):
        _native.shape_area(object())
    with pytest.raises(hp.PlateTypeError, match="expected a hyperplate.Model"):
        _native.check_model(42)
    with pytest.raises(hp.PlateTypeError, match="expected a plate trajectory"):
        _native.check_trajectory(DISK)


def test_missing_and_non_mcap_logs(tmp_path) -> None:
    with pytest.raises(hp.LogNotFoundError) as info:
        hp.read_log(tmp_path / "nope.mcap")
    assert isinstance(info.value, FileNotFoundError) and "nope.mcap" in str(info.value)
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"this is not an MCAP file at all" * 10)
    with pytest.raises(hp.LogError, match="not an MCAP log"):
        hp.read_log(junk)
    with pytest.raises(hp.LogError):
        hp.read_log(tmp_path)  # a directory


WEIRD = [None, "", [], {}, np.array([1.0, 2.0]), complex(1, 1), 1e308, -1e308, float("nan"), np.float32(0.03),
         np.int64(3), True, object(), (1, 2, 3), [[1, 2], [3, 4]], -0.0, 2**70]
SIM_M = hp.Model.paper_disk()
FUZZ = {
    "Disk": lambda v: hp.Disk(radius=v),
    "Rectangle": lambda v: hp.Rectangle(length=v, width=0.01),
    "Polygon": lambda v: hp.Polygon(vertices=v),
    "Object": lambda v: hp.Object(shape=DISK, mass=v, mu=0.5),
    "Plate": lambda v: hp.Plate(x_max=v),
    "Model.gravity": lambda v: hp.Model(object=SIM_M.object, gravity=v),
    "Model.cells": lambda v: hp.Model(object=SIM_M.object, cells_across=v),
    "Sinusoid": lambda v: hp.Sinusoid(x_amplitude=v, theta_amplitude=0, frequency=1),
    "SampledTrajectory": lambda v: hp.SampledTrajectory(x=v, theta=v, dt=0.001),
    "from_states": lambda v: hp.SampledTrajectory.from_states(v, dt=0.001),
    "ConstantPlate": lambda v: hp.ConstantPlate(theta=v),
    "simulate.initial": lambda v: hp.simulate(SIM_M, SIN, v, steps=3),
    "simulate.trajectory": lambda v: hp.simulate(SIM_M, v, (0.05, 0, 0), steps=3),
    "simulate.steps": lambda v: hp.simulate(SIM_M, SIN, (0.05, 0, 0), steps=v),
    "simulate.duration": lambda v: hp.simulate(SIM_M, SIN, (0.05, 0, 0), duration=v),
    "simulate.dt": lambda v: hp.simulate(SIM_M, SIN, (0.05, 0, 0), steps=2, dt=v),
    "simulate_batch.initial": lambda v: hp.simulate_batch(SIM_M, SIN, v, steps=3),
    "simulate_batch.mu": lambda v: hp.simulate_batch(SIM_M, SIN, np.zeros((2, 3)) + 0.05, mu=v, steps=3),
    "simulate_batch.threads": lambda v: hp.simulate_batch(SIM_M, SIN, np.zeros((2, 3)) + 0.05, steps=3, threads=v),
    "run.goal": lambda v: hp.run(SIM_M, v, (0.05, 0, 0), duration=0.01),
    "run.initial": lambda v: hp.run(SIM_M, hp.Goal(0.06, 0), v, duration=0.01),
    "run.duration": lambda v: hp.run(SIM_M, hp.Goal(0.06, 0), (0.05, 0, 0), duration=v),
    "run.controller_mu": lambda v: hp.run(SIM_M, hp.Goal(0.06, 0), (0.05, 0, 0), duration=0.01, controller_mu=v),
    "run_batch.seed": lambda v: hp.run_batch(SIM_M, hp.Goal(0.06, 0), np.zeros((2, 3)) + 0.05, seed=v, duration=0.01),
    "run_batch.initial": lambda v: hp.run_batch(SIM_M, hp.Goal(0.06, 0), v, duration=0.01),
    "Limits": lambda v: hp.Limits(x_accel=v),
    "SensorModel.seed": lambda v: hp.SensorModel(seed=v),
    "SensorModel.rate": lambda v: hp.SensorModel(rate_hz=v),
    "Tolerance": lambda v: hp.Tolerance(position=v),
    "Goal": lambda v: hp.Goal(x=v, y=0.0),
    "primitive.amount": lambda v: hp.primitive(SIM_M, "x", v),
    "primitive.kind": lambda v: hp.primitive(SIM_M, v, 0.01),
    "read_log": lambda v: hp.read_log(v),
    "Shape.contains": lambda v: DISK.contains(v),
    "Object.inertia": lambda v: SIM_M.object.inertia(v),
    "states": lambda v: SIN.states(v),
    "plot.fig13": lambda v: plot.fig13(v),
    "ObjectState.coerce": lambda v: hp.ObjectState.coerce(v),
}


@pytest.mark.parametrize("name", sorted(FUZZ))
def test_odd_values_raise_only_plate_errors(name: str) -> None:
    # Every odd value either works or raises a PlateError subclass: never a
    # bare OverflowError/TypeError/ZeroDivisionError, never a panic.
    for v in WEIRD:
        try:
            FUZZ[name](v)
        except hp.PlateError:
            pass
