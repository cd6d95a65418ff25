"""``hyperplate.fit_friction``: μ fitted back from poses seen with the
sensor model's noise (Gaussian, σ = 0.2 mm and 0.3°, every 1 ms; seeded
numpy here, the Rust tests use the sensor model itself), from arrays and
from a log the control binary wrote with a non-nominal μ; and the refusal
of data that cannot tell μ, with the reason.

The log test needs the release binary (``cargo build --release -p
plate-ctl``; ``$HYPERPLATE_CTL`` overrides the path) and is skipped only
when it does not exist.

Run: ``pytest tests/python/test_fit_friction.py``.
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import hyperplate as hp

ROOT = Path(__file__).resolve().parents[2]
_TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
BIN = Path(os.environ.get("HYPERPLATE_CTL", _TARGET / "release" / "plate-ctl"))

SIGMA_XY = 0.2e-3
SIGMA_THETA = np.radians(0.3)


def observed(model: hp.Model, traj: hp.Sinusoid, seconds: float, seed: int) -> hp.FitData:
    """The rollout of ``traj`` from (50, 0) mm at rest, seen at every tick with noise."""
    r = hp.simulate(model, traj, (0.05, 0.0, 0.0), duration=seconds)
    rng = np.random.default_rng(seed)
    pose = r.object[:, :3].copy()
    pose[:, :2] += rng.normal(0.0, SIGMA_XY, (len(pose), 2))
    pose[:, 2] += rng.normal(0.0, SIGMA_THETA, len(pose))
    return hp.FitData(plate=r.plate[1:], tick=np.arange(len(pose)), pose=pose)


ROTATION = hp.Sinusoid(x_amplitude=0.008, theta_amplitude=np.radians(-12.0), frequency=5.0)


@pytest.mark.parametrize("mu", [0.4, 0.8])
def test_mu_of_the_rotation_experiment_is_recovered_from_arrays(mu: float) -> None:
    data = observed(hp.Model.paper_disk().with_mu(mu), ROTATION, 2.0, seed=int(mu * 10))
    # the model given is the paper's (μ = 0.6): the fit must not use its μ
    fit = hp.fit_friction(data, hp.Model.paper_disk(), threads=2)
    print(fit)
    # within 2 % (the requirement; measured 0.0-0.2 %)
    assert abs(fit.mu / mu - 1) < 0.02
    lo, hi = fit.mu_interval
    assert lo < fit.mu < hi
    # the noise estimate is the noise put in, within 10 % (2000 poses)
    assert abs(fit.sigma_position / SIGMA_XY - 1) < 0.1
    assert abs(fit.sigma_angle / SIGMA_THETA - 1) < 0.1
    assert fit.residuals.shape == (len(data.tick), 3)
    # a rotation that never comes to rest cannot tell μ_s from μ
    assert fit.static == "not_separable" and fit.mu_static is None
    assert str(fit) == fit.summary and "mu = " in fit.summary


def test_a_log_without_sliding_is_refused_saying_why() -> None:
    gentle = hp.Sinusoid(x_amplitude=0.002, theta_amplitude=0.0, frequency=2.0)
    data = observed(hp.Model.paper_disk(), gentle, 1.0, seed=1)
    with pytest.raises(hp.FitError, match="never slides") as e:
        hp.fit_friction(data, hp.Model.paper_disk(), mu_range=(0.1, 2.0))
    assert e.value.kind == "no_sliding" and e.value.mu_min == 0.1
    assert isinstance(e.value, ValueError)


def test_bad_inputs_are_refused() -> None:
    data = observed(hp.Model.paper_disk(), ROTATION, 0.2, seed=2)
    with pytest.raises(hp.PlateTypeError, match="one tick per pose"):
        hp.FitData(plate=data.plate, tick=data.tick[:-1], pose=data.pose)
    with pytest.raises(hp.PlateTypeError, match=r"\(n, 6\)|entries"):
        hp.FitData(plate=data.plate[:, :5], tick=data.tick, pose=data.pose)
    shuffled = hp.FitData(plate=data.plate, tick=data.tick[::-1].copy(), pose=data.pose)
    with pytest.raises(hp.FitError, match="capture order") as e:
        hp.fit_friction(shuffled, hp.Model.paper_disk())
    assert e.value.kind == "invalid_data"
    few = hp.FitData(plate=data.plate, tick=data.tick[:5], pose=data.pose[:5])
    with pytest.raises(hp.FitError, match="at least 20"):
        hp.fit_friction(few, hp.Model.paper_disk())
    with pytest.raises(hp.OutOfRangeError, match="mu_min"):
        hp.fit_friction(data, hp.Model.paper_disk(), mu_range=(0.0, 2.0))
    with pytest.raises(hp.PlateTypeError):
        hp.fit_friction(42, hp.Model.paper_disk())  # type: ignore[arg-type]
    with pytest.raises(hp.LogNotFoundError):
        hp.fit_friction("/nonexistent/run.mcap", hp.Model.paper_disk())


@pytest.mark.skipif(not BIN.exists(), reason=f"control binary not built: {BIN}")
def test_mu_of_a_control_binary_log_is_recovered(tmp_path: Path) -> None:
    text = (ROOT / "configs" / "paper.toml").read_text()
    assert "mu = 0.6 " in text
    config = tmp_path / "mu045.toml"
    config.write_text(text.replace("mu = 0.6 ", "mu = 0.45 ", 1))
    log = tmp_path / "run.mcap"
    p = subprocess.run(
        [str(BIN), "run", "--config", str(config), "--log", str(log), "--fast", "--quiet"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert p.returncode in (0, 1), p.stderr
    fit = hp.fit_friction(log, hp.Model.paper_disk(), threads=2)
    print(fit)
    assert abs(fit.mu / 0.45 - 1) < 0.02
    # the command prints the same report
    cli = subprocess.run([str(BIN), "fit-friction", str(log)], capture_output=True, text=True, timeout=300)
    assert cli.returncode == 0, cli.stderr
    assert fit.summary in cli.stdout
