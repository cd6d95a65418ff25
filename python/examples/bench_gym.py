"""Throughput of the vectorised Gymnasium env: ``num_envs`` hyper plates
stepped together in Rust at a 10 ms control period (10 plant ticks of 1 ms
each, default sensor model at 1 kHz) under a random policy (uniform actions
in [−1, 1]), autoreset included. Prints env steps per second (wall clock,
and from CPU time: what the same run gives with the cores to itself on a
shared machine), and checks the result does not depend on the thread count.

    python python/examples/bench_gym.py                    # 1,024 envs, 200 steps
    python python/examples/bench_gym.py -n 64 --steps 20
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import hyperplate as hp
from hyperplate.gym import PlateVectorEnv


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-n", type=int, default=1024, help="environments (default 1024)")
    ap.add_argument("--steps", type=int, default=200, help="vector steps (default 200)")
    ap.add_argument("--period", type=float, default=0.01, help="control period [s] (default 0.01)")
    ap.add_argument("--threads", type=int, default=None, help="worker threads (default: all cores)")
    args = ap.parse_args()
    threads = hp.default_threads() if args.threads is None else args.threads
    env = PlateVectorEnv(args.n, control_period=args.period, threads=threads)
    env.reset(seed=0)
    actions = np.random.default_rng(1).uniform(-1.0, 1.0, (args.steps, args.n, 2))
    t0, c0 = time.perf_counter(), time.process_time()
    ret = np.zeros(args.n)
    for k in range(args.steps):
        obs, r, term, trunc, info = env.step(actions[k])
        ret += r
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    total = args.n * args.steps
    print(f"{args.n} envs x {args.steps} steps at {args.period * 1e3:g} ms on {threads} threads: "
          f"{wall:.2f} s wall, {total / wall:,.0f} env steps/s")
    print(f"  CPU time {cpu:.2f} s: {total / (cpu / threads):,.0f} env steps/s on {threads} otherwise idle cores")
    # The same first steps with one thread: bit for bit the same observations.
    k = min(args.steps, 5)
    a = PlateVectorEnv(args.n, control_period=args.period, threads=1)
    b = PlateVectorEnv(args.n, control_period=args.period, threads=threads)
    oa, _ = a.reset(seed=3)
    ob, _ = b.reset(seed=3)
    same = np.array_equal(oa, ob)
    for j in range(k):
        oa = a.step(actions[j])[0]
        ob = b.step(actions[j])[0]
        same &= np.array_equal(oa.view(np.uint64), ob.view(np.uint64))
    print(f"  identical with 1 thread: {same}")
    if not same:
        raise SystemExit("thread-count dependence!")


if __name__ == "__main__":
    main()
