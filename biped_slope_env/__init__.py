"""biped-slope-env: the six-actuator slope-walking biped of the paper, as Gymnasium environments."""

from gymnasium.envs.registration import register, registry

from biped_slope_env.envs import BipedSlopeEnv

__version__ = "0.1.0"

EPISODE_STEPS = 2000  # 20 s at the default 100 Hz control rate

if "BipedSlope-v0" not in registry:
    register(
        id="BipedSlope-v0",
        entry_point="biped_slope_env.envs:BipedSlopeEnv",
        max_episode_steps=EPISODE_STEPS,
    )

__all__ = ["BipedSlopeEnv", "EPISODE_STEPS", "__version__"]
