"""The clock entry (the 7th action, the clock's rate 1 + 0.5 a) of `clock25/s1/model`, deterministic, over
600 steps on flat ground (seed 0) at its top command: mean, spread and range. Prints them.

    python docs/results/dynamic/clock25/clock_action.py    # from the checkout's root
"""

import numpy as np

from biped_slope_env.eval.runner import build_policy

env, policy = build_policy("docs/results/dynamic/clock25/s1/model", {})
obs, _ = env.reset(seed=0, options={"slope_deg": 0.0, "cross_slope_deg": 0.0})
clock = []
for _ in range(600):
    a = policy.predict(obs)[0]
    clock.append(float(a[6]))
    obs, *_ = env.step(a)
c = np.array(clock)
print(f"clock entry: mean {c.mean():.3f}, std {c.std():.3f}, min {c.min():.3f}, max {c.max():.3f}")
