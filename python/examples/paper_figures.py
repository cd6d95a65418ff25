"""Reproduce the paper's time-series figures in simulation and write them as PNG.

- Fig. 13: x-directional motion, closed loop on x alone, 25.1 mm -> 70.0 mm;
- Fig. 15: y-directional motion, closed loop on y alone, -30.1 mm -> 20.0 mm;
- Fig. 17: rotation, open loop, X = 8 sin 10πt mm and Θ = -12 sin 10πt deg
  from (50 mm, 0) (the paper: counter-clockwise at about 27 deg/s);
- Fig. 19: the goal set (70 mm, 20 mm, 120 deg) by rotate, x, y (Fig. 9),
  and the same goal set with the predictive controller;
- and a top view of the goal-set run (like the photo series of Fig. 18).

The object is the paper's disk (48 g, r = 34 mm, μ = 0.6) with the default
vision model (1 kHz, 1 ms latency, 0.2 mm / 0.3 deg noise).

    python python/examples/paper_figures.py --out figures/
"""

from __future__ import annotations

import argparse
import os

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

import hyperplate as hp  # noqa: E402
from hyperplate import plot  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="figures", help="output directory (default: figures/)")
    ap.add_argument("--dpi", type=int, default=150)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    model = hp.Model.paper_disk()

    def save(fig, name: str) -> None:
        path = os.path.join(args.out, name)
        fig.savefig(path, dpi=args.dpi)
        print(f"wrote {path}")

    # Fig. 13: the paper reached 70.5 mm from 25.1 mm in 1.4 s.
    r13 = hp.run(model, hp.Goal.from_mm_deg(70.0, 0.0, 0.0), (0.0251, 0.0, 0.0), axes="x", duration=6.0)
    print(f"Fig. 13: {r13}")
    print(f"  paper: 25.1 -> 70.5 mm in 1.4 s; here: 25.1 -> {r13.final[0] * 1e3:.1f} mm, inside 1 mm from {r13.settled_time} s")
    save(plot.fig13(r13, goal_x=0.070, title="Fig. 13 (simulated): x-directional motion"), "fig13_x_motion.png")

    # Fig. 15: the paper reached 20.9 mm from -30.1 mm in 1.0 s.
    r15 = hp.run(model, hp.Goal.from_mm_deg(50.0, 20.0, 0.0), (0.050, -0.0301, 0.0), axes="y", duration=6.0)
    print(f"Fig. 15: {r15}")
    print(f"  paper: -30.1 -> 20.9 mm in 1.0 s; here: -30.1 -> {r15.final[1] * 1e3:.1f} mm, inside 1 mm from {r15.settled_time} s")
    save(plot.fig15(r15, goal_y=0.020, title="Fig. 15 (simulated): y-directional motion"), "fig15_y_motion.png")

    # Fig. 17: open loop, anti-phase X and Θ at 5 Hz.
    motion = hp.Sinusoid(x_amplitude=0.008, theta_amplitude=-np.deg2rad(12.0), frequency=5.0)
    r17 = hp.simulate(model, motion, (0.050, 0.0, 0.0), duration=3.0)
    rate = np.rad2deg(r17.theta[-1] - r17.theta[0]) / 3.0
    print(f"Fig. 17: {r17}; mean rate {rate:.1f} deg/s (paper: about 27 deg/s, counter-clockwise)")
    save(plot.fig17(r17, title=f"Fig. 17 (simulated): rotation, {rate:.1f} deg/s"), "fig17_rotation.png")

    # Fig. 19: the goal set of Fig. 18.
    goal = hp.Goal.from_mm_deg(70.0, 20.0, 120.0)
    r19 = hp.run(model, goal, (0.040, -0.020, 0.0), duration=30.0)
    print(f"Fig. 19: {r19}")
    spans = [(a, b, name) for a, b, name in plot.mode_phases(r19.mode_names, r19.t) if name in ("rotate", "x", "y")]
    print("  paper: rotate 0-4.8 s, x 4.8-6.1 s, then y; here: " + ", ".join(f"{n} {a:.1f}-{b:.1f} s" for a, b, n in spans))
    save(plot.fig19(r19, goal=(goal.x, goal.y, goal.theta), title="Fig. 19 (simulated): goal set (70 mm, 20 mm, 120 deg)"), "fig19_goal_set.png")
    save(plot.top_view(r19, model.object.shape, model.plate, count=6, goal=(goal.x, goal.y, goal.theta),
                       title="goal-set run seen from above (cf. Fig. 18)"), "fig18_top_view.png")

    # The same goal set with the predictive controller, from (30, -20) mm, 0 deg.
    tol = hp.Tolerance(position=0.002, angle=np.deg2rad(3.0))
    r19p = hp.run(model, goal, (0.030, -0.020, 0.0), tolerance=tol, duration=12.0, controller="predictive")
    print(f"Fig. 19, predictive: {r19p}; mu estimate {r19p.mu_estimate:.3f}")
    save(plot.fig19(r19p, goal=(goal.x, goal.y, goal.theta),
                    title=f"predictive controller: goal set reached at {r19p.settled_time:.3f} s"),
         "fig19_goal_set_predictive.png")
    save(plot.top_view(r19p, model.object.shape, model.plate, count=6, goal=(goal.x, goal.y, goal.theta),
                       title="predictive goal-set run seen from above"), "fig18_top_view_predictive.png")


if __name__ == "__main__":
    main()
