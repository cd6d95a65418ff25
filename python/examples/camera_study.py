"""How good a camera does this task need? A sweep over the vision sensor's
frame rate and the plant's friction μ (the controller assumes the nominal
0.6) for the goal-set task of ``camera_study.toml`` (random starts to
(60 mm, 0, 90°)), run through :mod:`hyperplate.sweep`, then plotted: the
success rate and the median settling time against the frame rate, one line
per μ band.

    python python/examples/camera_study.py --out camera_study.png               # the full study (~2,000 runs)
    python python/examples/camera_study.py --runs 20 --out /tmp/quick.png       # a quick look
    python python/examples/camera_study.py --backend ray                        # on a local Ray instance

The results also go to a Parquet file (``--parquet``), one row per run.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from hyperplate import sweep  # noqa: E402

HERE = Path(__file__).resolve().parent


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--spec", default=str(HERE / "camera_study.toml"))
    ap.add_argument("--runs", type=int, default=None, help="runs per frame rate (default: the spec's)")
    ap.add_argument("--backend", default="threads", choices=["threads", "ray", "auto"])
    ap.add_argument("--parquet", default="camera_study.parquet", help="the sweep's output")
    ap.add_argument("--out", default="camera_study.png", help="the figure")
    args = ap.parse_args()
    spec = sweep.load_spec(args.spec)
    if args.runs is not None:
        spec["runs"]["count"] = args.runs
    t0 = time.perf_counter()
    table = sweep.run_sweep(spec, args.parquet, backend=args.backend)
    wall = time.perf_counter() - t0
    df = table.to_pandas()
    print(f"{len(df)} runs in {wall:.1f} s -> {args.parquet}")
    bands = [(0.4, 0.5), (0.5, 0.6), (0.6, 0.7), (0.7, 0.8)]
    rates = np.sort(df["sensor_rate_hz"].unique())
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    for lo, hi in bands:
        sel = df[(df["mu"] >= lo) & (df["mu"] < hi)]
        g = sel.groupby("sensor_rate_hz")
        ok = g["success"].mean().reindex(rates)
        settled = g["settled_time"].median().reindex(rates)
        ax1.plot(rates, 100 * ok.to_numpy(), "o-", label=f"μ ∈ [{lo}, {hi})")
        ax2.plot(rates, settled.to_numpy(), "o-", label=f"μ ∈ [{lo}, {hi})")
        print(f"mu in [{lo}, {hi}): success % by rate " + ", ".join(
            f"{r:g} Hz: {100 * v:.0f}" for r, v in zip(rates, ok.to_numpy())))
    for ax in (ax1, ax2):
        ax.set_xscale("log")
        ax.set_xlabel("camera frame rate [Hz]")
        ax.grid(True, which="both", alpha=0.3)
    ax1.set_ylabel(f"goal reached within {spec['study']['duration']:g} s [%]")
    ax1.set_ylim(-5, 105)
    ax2.set_ylabel("median settling time [s] (reached runs)")
    ax1.legend(fontsize=8)
    n_rate = len(df) // max(1, len(rates))
    fig.suptitle(f"How good a camera does the goal-set task need? ({n_rate} runs per rate, goal (60 mm, 0, 90°), "
                 f"controller μ = 0.6)", fontsize=10)
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
