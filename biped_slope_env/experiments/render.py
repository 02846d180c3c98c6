"""``biped-slope render``: a still frame of the robot standing on a slope (the README's picture)."""

from __future__ import annotations

import os

import numpy as np


def render_still(
    out: str,
    slope_deg: float = 10.0,
    cross_slope_deg: float = 0.0,
    width: int = 640,
    height: int = 400,
    seconds: float = 0.5,
) -> str:
    os.environ.setdefault("MUJOCO_GL", "egl")
    import gymnasium as gym
    import imageio.v3 as iio

    import biped_slope_env  # noqa: F401
    from biped_slope_env.training.policies import make_policy

    env = gym.make(
        "BipedSlope-v0",
        render_mode="rgb_array",
        width=width,
        height=height,
        default_camera_config={
            "trackbodyid": 1,
            "distance": 0.8,
            "elevation": -4.0,
            "azimuth": 120.0,
            "lookat": np.array([0.0, 0.0, 0.1]),
        },
    )
    obs, _ = env.reset(seed=0, options={"slope_deg": slope_deg, "cross_slope_deg": cross_slope_deg})
    pi = make_policy("hold", env)
    for k in range(int(seconds / env.unwrapped.dt)):
        obs, *_ = env.step(pi.predict(obs, episode_start=[k == 0])[0])
    frame = env.render()
    env.close()
    iio.imwrite(out, frame)
    return out
