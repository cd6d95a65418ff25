"""The Gymnasium env's physics is the model's: a plan of the goal-set
controller, replayed through :class:`hyperplate.gym.PlateEnv` by a scripted
policy (:class:`hyperplate.gym.PlanFollower`), reaches the goal, and the
object's trajectory in the env equals :func:`hyperplate.simulate` driven by
the plate motion the env produced (to round-off).

    python python/examples/gym_replay.py
    python python/examples/gym_replay.py --out replay.png   # also a top view of the last frame
"""

from __future__ import annotations

import argparse

import numpy as np

import hyperplate as hp
from hyperplate.gym import PlanFollower, PlateEnv


def replay(goal: tuple[float, float, float], start: tuple[float, float, float], mu: float = 0.6,
           render: bool = False) -> dict[str, object]:
    """Plan, replay through the env at a 1 ms control period, re-simulate."""
    model = hp.Model.paper_disk().with_mu(mu)
    plan = hp.plan(model, hp.Goal(*goal), start, duration=20.0)
    env = PlateEnv(model, sensor=hp.SensorModel.ideal(), control_period=hp.TICK_S, max_episode_time=30.0,
                   render_mode="rgb_array" if render else None)
    obs, info = env.reset(seed=0, options={"start": start, "goal": goal, "mu": mu})
    policy = PlanFollower(plan, control_period=env.control_period)
    plate, objs = [], []
    term = trunc = False
    while not (term or trunc):
        obs, _, term, trunc, info = env.step(policy(obs))
        plate.append(obs[5:11].copy())
        objs.append(info["object"])
    frame = env.render() if render else None
    states = np.vstack([np.zeros((1, 6)), np.array(plate)])
    sim = hp.simulate(model, hp.SampledTrajectory.from_states(states, dt=hp.TICK_S), start, dt=hp.TICK_S,
                      steps=len(plate))
    diff = float(np.max(np.abs(sim.object[1:] - np.array(objs))))
    return {"plan": plan, "success": bool(info["is_success"]), "steps": len(plate), "max_diff": diff,
            "final": np.array(objs[-1]), "frame": frame}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=None, help="write the env's top view of the last step as a PNG")
    args = ap.parse_args()
    goal, start = (0.06, 0.01, np.deg2rad(60.0)), (0.04, -0.01, 0.0)
    r = replay(goal, start, render=args.out is not None)
    plan = r["plan"]
    assert isinstance(plan, hp.Run)
    fin = r["final"]
    assert isinstance(fin, np.ndarray)
    print(f"plan: {plan!r}")
    print(f"env replay: success={r['success']} after {r['steps']} steps of 1 ms, final x={fin[0] * 1e3:.2f} mm, "
          f"y={fin[1] * 1e3:.2f} mm, theta={np.rad2deg(fin[2]):.2f} deg")
    print(f"env vs hyperplate.simulate of the env's plate motion: max |difference| = {r['max_diff']:.3g}")
    if args.out:
        import matplotlib.pyplot as plt

        plt.imsave(args.out, r["frame"])
        print(f"wrote {args.out}")
    if not (r["success"] and r["max_diff"] < 1e-9):
        raise SystemExit("the env did not reproduce the model")


if __name__ == "__main__":
    main()
