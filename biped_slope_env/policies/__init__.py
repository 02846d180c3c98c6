"""Observation-only policies with the Stable-Baselines3 ``predict`` interface."""

from biped_slope_env.policies.cop_walking import N_PHASE_FEATURES, CoPWalkingPolicy
from biped_slope_env.policies.hold import HoldPolicy, torque_limits

__all__ = ["N_PHASE_FEATURES", "CoPWalkingPolicy", "HoldPolicy", "torque_limits"]
