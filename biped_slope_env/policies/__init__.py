"""Observation-only policies with the Stable-Baselines3 ``predict`` interface.

The analytic ones by name: :data:`~biped_slope_env.policies.registry.ANALYTIC_POLICIES`; the one factory
of every policy spec (names, saved models): :func:`biped_slope_env.training.make_policy`.
"""

from biped_slope_env.policies.cop_walking import N_PHASE_FEATURES, CoPWalkingPolicy
from biped_slope_env.policies.env_info import env_drive, env_dt
from biped_slope_env.policies.hold import HoldPolicy
from biped_slope_env.policies.registry import ANALYTIC_POLICIES, Policy
from biped_slope_env.policies.zero import ZeroPolicy

__all__ = [
    "ANALYTIC_POLICIES",
    "N_PHASE_FEATURES",
    "CoPWalkingPolicy",
    "HoldPolicy",
    "Policy",
    "ZeroPolicy",
    "env_drive",
    "env_dt",
]
