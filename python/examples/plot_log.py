"""Plot a control-binary log in the style of the paper's Fig. 19.

    cargo run --release -p plate-ctl -- run --config configs/paper.toml --log runs/paper.mcap --fast
    python python/examples/plot_log.py runs/paper.mcap --out figures/

Reads the MCAP log with :func:`hyperplate.read_log`, prints its channels,
and writes ``<log name>_fig19.png`` (plate X, Θ from ``/plate/measured``,
object x, y, θ from ``/object/true``, phases from ``/controller/status``).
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
    ap.add_argument("log", help="the .mcap file written by plate-ctl")
    ap.add_argument("--out", default="figures", help="output directory (default: figures/)")
    args = ap.parse_args()
    log = hp.read_log(args.log)
    print(log)
    goal = None
    cfg = log.metadata.get("hyperplate.run", {}).get("config_toml")
    try:
        import tomllib  # Python >= 3.11
    except ImportError:  # pragma: no cover - 3.10: plot without the goal lines
        cfg = None
    if cfg:
        g = tomllib.loads(cfg).get("goal", {})
        if {"x_mm", "y_mm", "theta_deg"} <= set(g):
            goal = (g["x_mm"] * 1e-3, g["y_mm"] * 1e-3, float(np.deg2rad(g["theta_deg"])))
    os.makedirs(args.out, exist_ok=True)
    name = os.path.splitext(os.path.basename(args.log))[0]
    path = os.path.join(args.out, f"{name}_fig19.png")
    plot.fig19(log, goal=goal, title=f"{name}: plate-ctl log").savefig(path, dpi=150)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
