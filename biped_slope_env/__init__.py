"""biped-slope-env: the six-actuator slope-walking biped of the paper, as Gymnasium environments."""

from gymnasium.envs.registration import register, registry

from biped_slope_env.envs import BipedSlopeEnv, BipedSlopeGaitEnv, BipedSlopeResidualEnv
from biped_slope_env.policies.cop_walking import CoPWalkingPolicy

__version__ = "0.2.0"

EPISODE_STEPS = 2000  # 20 s at the default 100 Hz control rate

if "BipedSlope-v0" not in registry:
    register(
        id="BipedSlope-v0",
        entry_point="biped_slope_env.envs:BipedSlopeEnv",
        vector_entry_point="biped_slope_env.vector.engine:make_biped_slope_vector_env",
        max_episode_steps=EPISODE_STEPS,
    )
# BipedSlope-v0 with a residual action on top of a base controller (biped_slope_env.envs.
# BipedSlopeResidualEnv): accepts every BipedSlope-v0 keyword argument plus residual_scale and base_policy.
if "BipedSlopeResidual-v0" not in registry:
    register(
        id="BipedSlopeResidual-v0",
        entry_point="biped_slope_env.envs:BipedSlopeResidualEnv",
        vector_entry_point="biped_slope_env.vector.engine:make_biped_slope_residual_vector_env",
        max_episode_steps=EPISODE_STEPS,
    )
# BipedSlope-v0 driven by a policy that modulates the paper's walking gait (clock rate, step angle, CoP
# references, clearance) and adds a torque residual (biped_slope_env.envs.BipedSlopeGaitEnv).
if "BipedSlopeGait-v0" not in registry:
    register(
        id="BipedSlopeGait-v0",
        entry_point="biped_slope_env.envs:BipedSlopeGaitEnv",
        vector_entry_point="biped_slope_env.vector.engine:make_biped_slope_gait_vector_env",
        max_episode_steps=EPISODE_STEPS,
    )

__all__ = [
    "BipedSlopeEnv",
    "BipedSlopeGaitEnv",
    "BipedSlopeResidualEnv",
    "CoPWalkingPolicy",
    "EPISODE_STEPS",
    "__version__",
]
