"""Throughput of batches: N one-second closed-loop rollouts (plant + noisy
vision + 1 kHz controller) in one ``run_batch`` call, and N one-second
open-loop rollouts of the paper's rotation experiment in one
``simulate_batch`` call.

The closed loop is a Monte Carlo over the plant's μ (uniform 0.5-0.7; the
controller assumes the nominal 0.6), the start (x uniform 25-45 mm, y ±10 mm,
θ ±30°) and the sensor's noise seed, towards the goal (70 mm, 0, 0) on all
axes; the open loop runs X = 8 sin 10πt mm, Θ = −12 sin 10πt deg from rest at
(50, 0) mm with the same spread of μ, final states only. Prints the wall time,
the rate in plant steps per second (and what the CPU time gives on otherwise
idle cores), and checks the closed-loop result does not depend on the thread
count on a subset.

    python python/examples/bench_batch.py            # 10,000 rollouts
    python python/examples/bench_batch.py -n 1000 --cells 8
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import hyperplate as hp


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-n", type=int, default=10_000, help="rollouts (default 10000)")
    ap.add_argument("--duration", type=float, default=1.0, help="simulated seconds per rollout (default 1)")
    ap.add_argument("--threads", type=int, default=None, help="worker threads (default: all cores)")
    ap.add_argument("--cells", type=int, default=None, help="contact-patch cells across (default: the core's)")
    ap.add_argument("--axes", default="all", choices=["all", "x", "y", "theta"])
    args = ap.parse_args()

    base = hp.Model.paper_disk()
    model = base if args.cells is None else hp.Model(object=base.object, plate=base.plate, cells_across=args.cells)
    rng = np.random.default_rng(2024)
    n = args.n
    initial = np.column_stack(
        [rng.uniform(0.025, 0.045, n), rng.uniform(-0.01, 0.01, n), rng.uniform(-np.pi / 6, np.pi / 6, n)]
    )
    mu = rng.uniform(0.5, 0.7, n)
    goal = hp.Goal.from_mm_deg(70.0, 0.0, 0.0)
    threads = hp.default_threads() if args.threads is None else args.threads

    t0, c0 = time.perf_counter(), time.process_time()
    b = hp.run_batch(
        model, goal, initial, mu=mu, axes=args.axes, duration=args.duration, stop_after_done=None, threads=threads
    )
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    ticks = int(np.sum(b.ticks))
    print(
        f"{n} closed-loop rollouts x {args.duration:g} s (axes={args.axes}, cells_across={model.cells_across}) "
        f"on {threads} threads: {wall:.2f} s wall, {ticks / wall / 1e6:.2f} M ticks/s, "
        f"{cpu / ticks * 1e6:.2f} us CPU per tick, {ticks / (cpu / threads) / 1e6:.2f} M ticks/s on {threads} "
        "otherwise idle cores (CPU time)"
    )
    # On a loaded machine the wall time includes waiting for a core; CPU time
    # over the thread count is what the same run takes with the cores to itself.
    print(f"  CPU time {cpu:.2f} s: {cpu / threads:.2f} s on {threads} otherwise idle cores")
    print(f"  reached within {args.duration:g} s: {int(np.sum(b.reached))}, fell: {int(np.sum(b.fell))}, faulted: {int(np.sum(b.faulted))}")

    traj = hp.Sinusoid(x_amplitude=0.008, theta_amplitude=-np.deg2rad(12), frequency=5)
    starts = np.tile([0.05, 0.0, 0.0], (n, 1))
    t0, c0 = time.perf_counter(), time.process_time()
    r = hp.simulate_batch(
        model, traj, starts, mu=mu, duration=args.duration, threads=threads, keep_trajectories=False
    )
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    steps = n * (len(r.t) - 1)
    print(
        f"{n} open-loop rollouts x {args.duration:g} s (rotation experiment) on {threads} threads: "
        f"{wall:.2f} s wall, {steps / wall / 1e6:.2f} M plant steps/s, "
        f"{steps / (cpu / threads) / 1e6:.2f} M/s on {threads} otherwise idle cores (CPU time)"
    )

    k = min(n, 64)
    one = hp.run_batch(model, goal, initial[:k], mu=mu[:k], axes=args.axes, duration=args.duration, stop_after_done=None, threads=1)
    same = np.array_equal(one.final.view(np.uint64), b.final[:k].view(np.uint64))
    print(f"  first {k} identical with 1 thread: {same}")
    if not same:
        raise SystemExit("thread-count dependence!")


if __name__ == "__main__":
    main()
