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
# BipedSlopeLoco-v1 is v0 whose observation has the last action and a history of 3 frames, and
# BipedSlopeLoco-v2 is v0 commanded 0-0.25 m/s with the climb cap and the command governor at 1.5 W (the
# class's "Version History"): their registered kwargs. v2 is the env models/dynamic was trained on
# (configs/ppo_loco_governor25.yaml), so that it runs in the env its id makes with the defaults.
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
    (
        "BipedSlopeLoco-v2",
        "BipedSlopeLocoEnv",
        "make_biped_slope_loco_v2_vector_env",
        {"command_speed_range": (0.0, 0.25), "climb_power_w": 1.5, "command_governor_w": 1.5},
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
# v0, v1 and v2 are variants, not successors: each has models of its own (models/dynamic_cross and
# dynamic_base run on v0, v1's model is a negative result, docs/results/dynamic/v1/). Gymnasium's "out of
# date ... consider upgrading to version `v2`" on every make of v0 or v1 would send users to another task.
warnings.filterwarnings(
    "ignore", message=r"(?s).*BipedSlopeLoco-v[01] is out of date", category=DeprecationWarning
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
