"""Observation-only policies with the Stable-Baselines3 ``predict`` interface."""

from biped_slope_env.policies.cop_walking import N_PHASE_FEATURES, CoPWalkingPolicy
from biped_slope_env.policies.env_info import env_drive, env_dt
from biped_slope_env.policies.hold import HoldPolicy

__all__ = ["N_PHASE_FEATURES", "CoPWalkingPolicy", "HoldPolicy", "env_drive", "env_dt"]
