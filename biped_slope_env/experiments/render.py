"""``biped-slope render``: a still frame of the robot standing on a slope (the README's picture).

The robot holds its joints (``HoldPolicy``) for ``seconds`` on the episode runner
(:func:`~biped_slope_env.eval.runner.run_episode`); :class:`Still` renders the last state.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from biped_slope_env.eval import options as opt
from biped_slope_env.eval.outputs import output_folder
from biped_slope_env.eval.runner import Episode, EpisodeHooks, run_episode
from biped_slope_env.policies.registry import make_policy


class Still(EpisodeHooks):
    """Stops the episode after ``steps`` control steps (none for 0) and renders its last state."""

    def __init__(self, steps: int):
        self.steps = steps
        self.frame: np.ndarray | None = None

    def before_step(self, ep: Episode, obs: np.ndarray, action: np.ndarray) -> bool:
        return ep.t < self.steps

    def on_end(self, ep: Episode, record: dict[str, Any]) -> None:
        self.frame = ep.env.render()


def render_still(
    out: str | Path | None = None,
    slope_deg: opt.SlopeDeg = 10.0,
    cross_slope_deg: opt.CrossSlopeDeg = 0.0,
    width: int = 640,
    height: int = 400,
    seconds: float = 0.5,
) -> str:
    """The ``render`` job: a PNG of the robot after holding ``seconds`` on the slope; prints its path.

    Args:
        out: output PNG (default: a fresh runs/render/<time>/standing_on_slope.png)
        slope_deg: slope along the walking direction [deg]
        cross_slope_deg: slope across it [deg]
        width: image width [px]
        height: image height [px]
        seconds: time the robot holds before the picture [s]

    Returns:
        The path written.
    """
    os.environ.setdefault("MUJOCO_GL", "egl")
    import imageio.v3 as iio

    if out is None:
        out = output_folder(None, "render") / "standing_on_slope.png"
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
    pi = make_policy("hold", env)
    steps = int(seconds / env.unwrapped.dt)
    still = Still(steps)
    run_episode(env, pi, slope_deg, cross_slope_deg, 0, max(steps, 1), 0.0, hooks=still)
    env.close()
    iio.imwrite(out, still.frame)
    print(f"wrote {out}")
    return str(out)
