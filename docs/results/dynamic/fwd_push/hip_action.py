"""`models/dynamic`'s actions around a forward push (seed 0 of the `push_fore_aft` axis, pushed at 7.1 s):
the share of steps at the action's bound, per drive, and the hip differential's range, in the 1 s before
the push and the 0.6 s after it, for 0.3 N s (it walks on) and 0.6 N s (it falls). First, the figures of
the README's physics: the CoM's height standing on the flat, omega = sqrt(g / z), the CoP's reach of one
ankle-pitch drive at its peak torque (tau_peak / (m g)) and the speed it can stop from on one foot.

    python docs/results/dynamic/fwd_push/hip_action.py    # from the checkout's root
"""

import gymnasium as gym
import mujoco
import numpy as np

import biped_slope_env  # noqa: F401  (registers the env ids)
from biped_slope_env.eval.envelope import episode_setup
from biped_slope_env.eval.runner import build_policy
from biped_slope_env.model import constants as C

u = gym.make("BipedSlope-v0").unwrapped
u.reset(seed=0, options={"slope_deg": 0.0, "cross_slope_deg": 0.0})
z = float(u.data.subtree_com[u.index.torso][2])  # the whole robot's CoM (the hip structure is the root)
weight = mujoco.mj_getTotalmass(u.model) * 9.81
omega = (9.81 / z) ** 0.5
reach = float(u.model.actuator_forcerange[C.ACTUATORS.index(C.ACT_ANKLE_PITCH_L), 1]) / weight
print(f"CoM {z:.3f} m, omega {omega:.2f} 1/s, CoP reach {100 * reach:.1f} cm,", end=" ")
print(f"stops from {reach * omega:.2f} m/s")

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
