"""The predictive controller through the Python API: it reaches the paper's
goal set faster than the paper's scheme, reports its μ estimate, batches
are bit-identical to single runs, its feasibility checks use the
controller's own μ (never the plant's), and bad controller or tuning
arguments raise clear errors."""

from __future__ import annotations

import numpy as np
import pytest

import hyperplate as hp

MODEL = hp.Model.paper_disk()
GOAL = hp.Goal.from_mm_deg(70, 20, 120)
START = (0.03, -0.02, 0.0)
TOL = hp.Tolerance(position=0.002, angle=np.deg2rad(3))


def test_goal_set_faster_than_the_paper_scheme() -> None:
    p = hp.run(MODEL, GOAL, START, tolerance=TOL, duration=12.0, controller="predictive")
    s = hp.run(MODEL, GOAL, START, tolerance=TOL, duration=12.0, controller="paper")
    assert p.reached and s.reached
    # measured 4.1 s against 7.7 s on the model (same seed)
    assert p.settled_time < 6.0
    assert p.settled_time < s.settled_time
    assert not p.fell
    # nominal plant: the estimate stays within 5 % of the true 0.6
    assert abs(p.mu_estimate / 0.6 - 1.0) < 0.05


def test_mu_estimate_is_recorded_tick_by_tick() -> None:
    # plant 0.5, controller starting from 0.6: the per-tick estimate starts
    # at the prior, ends at the reported estimate, and once the disk has
    # slipped for 1 s in all it stays within 5 % of the plant's μ (the
    # acceptance row of the μ band; measured about 2 % at worst here)
    r = hp.run(MODEL.with_mu(0.5), GOAL, START, tolerance=TOL, duration=8.0, controller="predictive",
               controller_mu=0.6)
    assert r.mu_estimates.shape == r.tick.shape
    assert r.mu_estimates[0] == 0.6
    assert r.mu_estimates[-1] == r.mu_estimate
    slipped = np.cumsum(r.status == hp.ContactStatus.SLIP)
    after = np.flatnonzero(slipped >= 1000)
    assert after.size > 0, "the disk slid less than 1 s"
    assert np.max(np.abs(r.mu_estimates[after[0]:] / 0.5 - 1.0)) <= 0.05


def test_batch_equals_single_runs_bit_for_bit() -> None:
    init = np.array([[0.03, -0.02, 0.0], [0.06, 0.01, 1.0]])
    mu = np.array([0.5, 0.7])
    b = hp.run_batch(MODEL, GOAL, init, mu=mu, tolerance=TOL, duration=3.0, controller="predictive",
                     controller_mu=0.6, threads=2, record=True)
    assert b.runs is not None
    for i in range(2):
        r = hp.run(MODEL.with_mu(float(mu[i])), GOAL, init[i], tolerance=TOL, duration=3.0,
                   controller="predictive", controller_mu=0.6, sensor=hp.SensorModel(seed=int(b.seed[i])))
        assert np.array_equal(r.plate, b.runs[i].plate)
        assert r.mu_estimate == b.mu_estimate[i]
        assert np.array_equal(r.mu_estimates, b.runs[i].mu_estimates)


def test_plant_mu_never_reaches_the_feasibility_check() -> None:
    # a plant the controller's own μ can handle: no LimitsTooLowError from the plant's 0.95
    for kind in ("paper", "predictive"):
        r = hp.run(MODEL.with_mu(0.95), GOAL, START, duration=0.05, controller_mu=0.6, controller=kind)
        assert r.ticks > 0


def test_tuning_defaults_and_overrides() -> None:
    d = hp.tuning_defaults("predictive")
    assert d["steps_per_tick"] == 96 and d["fault_decel_fraction"] == 0.9
    assert "gain" in hp.tuning_defaults("paper")
    r = hp.run(MODEL, GOAL, START, duration=0.3, controller="predictive", tuning={"steps_per_tick": 32})
    assert r.ticks == 300


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"controller": "mpc"}, "expected 'predictive' or 'paper'"),
        ({"controller": "predictive", "tuning": {"no_such_field": 1.0}}, 'no field "no_such_field"'),
        ({"controller": "predictive", "tuning": {"steps_per_tick": 0}}, "steps_per_tick"),
        ({"controller": "predictive", "tuning": {"steps_per_tick": 2.5}}, "whole number"),
        ({"controller": "paper", "tuning": {"gain": "high"}}, "expected a number"),
        ({"controller": "paper", "tuning": [("gain", 1.0)]}, "expected a dict"),
    ],
)
def test_bad_controller_arguments(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(hp.PlateError, match=message):
        hp.run(MODEL, GOAL, START, duration=0.01, **kwargs)  # type: ignore[arg-type]
