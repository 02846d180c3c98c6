"""The single env's step, wall time per control step (zero action; the best of 3 x 1,500 steps after 200
warm-up steps), for BipedSlope-v0 (plain, randomised, on ramps) and BipedSlopeLoco-v0, as one JSON line.
It times the tree it imports (the JSON names it), so two trees compare by running it alternately with
each on PYTHONPATH, from the checkout's root:

    git worktree add /tmp/old <commit>
    for i in 1 2 3; do
      for t in /tmp/old "$PWD"; do PYTHONPATH=$t python docs/results/vector/single_env_ab.py; done
    done

(the CHANGELOG's before/after figures for `envs.floor` and `envs.perturbation` came so, the faster of
the three runs of each tree).
"""

import json
import time

import gymnasium as gym
import numpy as np

import biped_slope_env  # noqa: F401

CASES = {
    "v0": ("BipedSlope-v0", {}),
    "v0_rand": ("BipedSlope-v0", {"randomization": "default"}),
    "v0_ramps": ("BipedSlope-v0", {"terrain": "ramps"}),
    "loco_v0": ("BipedSlopeLoco-v0", {}),
}


def main() -> None:
    out = {}
    for name, (env_id, kw) in CASES.items():
        env = gym.make(env_id, max_episode_steps=10**9, **kw)
        a = np.zeros(env.action_space.shape)
        env.reset(seed=0)
        for _ in range(200):
            env.step(a)
        best = float("inf")
        for _ in range(3):
            env.reset(seed=0)
            t = time.perf_counter()
            for _ in range(1500):
                _, _, term, trunc, _ = env.step(a)
                if term or trunc:
                    env.reset()
            best = min(best, (time.perf_counter() - t) / 1500)
        out[name] = round(best * 1e6, 1)
    print(json.dumps({"us_per_step": out, "biped_slope_env": biped_slope_env.__file__}))


if __name__ == "__main__":
    main()
