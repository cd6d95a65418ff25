"""Checks of the peer benchmark's MuJoCo model and figures (benches/): the
object's inertia is plate-core's, the sphere grid is the stated one, the
plate follows its trajectory, and the figures are computed as documented.
The MuJoCo tests skip without the 'bench' extra."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

import hyperplate as hp

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benches"))
import mujoco_peer
import peers

needs_mujoco = pytest.mark.skipif(
    not mujoco_peer.AVAILABLE, reason="mujoco not installed (pip install '.[bench]')"
)


@pytest.mark.parametrize(
    ("shape", "obj"),
    [
        (("disk", (0.034,)), hp.Disk(radius=0.034)),
        (("rect", (0.06, 0.03)), hp.Rectangle(length=0.06, width=0.03)),
    ],
)
def test_lamina_inertia_is_plate_cores(shape: peers.Shape, obj: hp.Shape) -> None:
    mine = mujoco_peer.lamina_inertia(shape, 0.048)
    theirs = hp.Object(shape=obj, mass=0.048, mu=0.6).inertia(0.0)
    np.testing.assert_allclose(
        mine, [theirs["i_x"][0], theirs["i_y"][0], theirs["i_z"][0]], rtol=1e-12
    )


@pytest.mark.parametrize("shape", [("disk", (0.034,)), ("rect", (0.06, 0.03))])
def test_sphere_grid_is_about_150_centred_points(shape: peers.Shape) -> None:
    pts = mujoco_peer.sphere_grid(shape)
    assert 140 <= len(pts) <= 160
    np.testing.assert_allclose(pts.mean(axis=0), 0.0, atol=1e-12)


def test_rate_is_the_least_squares_slope_after_the_transient() -> None:
    sc = peers.SCENARIOS[0]
    t = np.arange(1001) * 1e-3
    theta = np.where(t < peers.FIT_FROM, 0.0, math.radians(25.0) * (t - peers.FIT_FROM))
    tr = {"t": t, "x": t * 0, "y": t * 0, "theta": theta}
    assert sc.measure(tr) == pytest.approx(25.0, rel=1e-9)


@needs_mujoco
def test_mujoco_plate_follows_the_trajectory_and_carries_the_object() -> None:
    sc = next(s for s in peers.SCENARIOS if s.key == "x_threshold_below")
    tr = mujoco_peer.run(
        sc.shape,
        0.048,
        0.6,
        sc.start,
        sc.motion.mujoco,
        0.1,
        mujoco_peer.Setting("geom", 5e-4),
    )
    assert tr["plate_tracking"] < 1e-7
    assert len(tr["t"]) == 101
    # Below eq. (1)'s threshold the object rides along (MuJoCo's soft
    # contacts let it creep by micrometres, not millimetres).
    assert np.ptp(tr["x"]) < 1e-4
    assert not tr["fell"]
