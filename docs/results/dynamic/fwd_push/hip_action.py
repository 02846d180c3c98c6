"""`models/dynamic`'s actions around a forward push (seed 0 of the `push_fore_aft` axis, pushed at 7.1 s):
the share of steps at the action's bound, per drive, and the hip differential's range, in the 1 s before
the push and the 0.6 s after it, for 0.3 N s (it walks on) and 0.6 N s (it falls). Prints them.

    python docs/results/dynamic/fwd_push/hip_action.py    # from the checkout's root
"""

import numpy as np

from biped_slope_env.eval.envelope import episode_setup
from biped_slope_env.eval.runner import build_policy

for impulse in (0.3, 0.6):
    slope, cross, kwargs, _ = episode_setup("push_fore_aft", impulse, 0)
    env, policy = build_policy("models/dynamic", kwargs)
    obs, info = env.reset(seed=0, options={"slope_deg": slope, "cross_slope_deg": cross})
    push_at = info["randomization"]["push_time"]
    actions, fell = [], None
    for t in range(1500):
        a = policy.predict(obs)[0]
        obs, _, terminated, _, _ = env.step(a)
        actions.append(np.asarray(a, dtype=float))
        if terminated:
            fell = round((t + 1) * env.unwrapped.dt, 2)
            break
    actions, k = np.array(actions), int(round(push_at / env.unwrapped.dt))
    print(f"{impulse} N s forward at {push_at:.2f} s; fell at {fell} s")
    for name, part in (("before", actions[k - 100 : k]), ("after", actions[k : k + 60])):
        at_bound = np.round((np.abs(part) >= 0.999).mean(axis=0), 2)
        hip = part[:, 0]
        print(f"  {name}: at the bound {at_bound}; hip differential {hip.min():.2f} ... {hip.max():.2f}")
