"""biped-slope-env: the six-actuator slope-walking biped of the paper, as Gymnasium environments."""

import warnings

from gymnasium.envs.registration import register, registry

from biped_slope_env.envs import BipedSlopeEnv, BipedSlopeGaitEnv, BipedSlopeLocoEnv, BipedSlopeResidualEnv
from biped_slope_env.policies.cop_walking import CoPWalkingPolicy

__version__ = "0.5.0"

EPISODE_STEPS = 2000  # 20 s at the default 100 Hz control rate

# The ids: (id, env class in biped_slope_env.envs, vector entry point in biped_slope_env.vector.engine).
# BipedSlopeResidual-v0 is BipedSlope-v0 with a residual action on top of a base controller (it accepts
# every BipedSlope-v0 keyword argument plus residual_scale and base_policy); BipedSlopeGait-v0 is
# BipedSlope-v0 driven by a policy that modulates the paper's walking gait (clock rate, step angle, CoP
# references, clearance) and adds a torque residual; BipedSlopeLoco-v0 is the clock-driven locomotion task
# (joint targets through a servo, a gait clock, a commanded speed) with no analytic gait underneath;
# BipedSlopeLoco-v1 is v0 whose observation has the last action and a history of 3 frames (the class's
# "Version History"): its registered kwargs.
_REGISTRATIONS = (
    ("BipedSlope-v0", "BipedSlopeEnv", "make_biped_slope_vector_env", {}),
    ("BipedSlopeResidual-v0", "BipedSlopeResidualEnv", "make_biped_slope_residual_vector_env", {}),
    ("BipedSlopeGait-v0", "BipedSlopeGaitEnv", "make_biped_slope_gait_vector_env", {}),
    ("BipedSlopeLoco-v0", "BipedSlopeLocoEnv", "make_biped_slope_loco_vector_env", {}),
    (
        "BipedSlopeLoco-v1",
        "BipedSlopeLocoEnv",
        "make_biped_slope_loco_v1_vector_env",
        {"previous_action_delay": 1, "history_steps": 3},
    ),
)


def _register() -> None:
    for env_id, env_class, vector_env, kwargs in _REGISTRATIONS:
        if env_id not in registry:
            register(
                id=env_id,
                entry_point=f"biped_slope_env.envs:{env_class}",
                vector_entry_point=f"biped_slope_env.vector.engine:{vector_env}",
                max_episode_steps=EPISODE_STEPS,
                kwargs=kwargs,
            )


_register()
# BipedSlopeLoco-v1 is a variant of v0, not its successor: models/dynamic runs on v0, and v1's model is a
# negative result (docs/results/dynamic/v1/). Gymnasium's "out of date ... consider upgrading to version
# `v1`" on every make of v0 would send users to the wrong id.
warnings.filterwarnings(
    "ignore", message=r"(?s).*BipedSlopeLoco-v0 is out of date", category=DeprecationWarning
)

__all__ = [
    "BipedSlopeEnv",
    "BipedSlopeGaitEnv",
    "BipedSlopeLocoEnv",
    "BipedSlopeResidualEnv",
    "CoPWalkingPolicy",
    "EPISODE_STEPS",
    "__version__",
]
