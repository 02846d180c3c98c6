"""Policies with the Stable-Baselines3 ``predict`` interface, and their registry.

Every kind by name, with its capabilities, and the one factory of every policy spec (names, shipped
models, saved models): :mod:`biped_slope_env.policies.registry` (:func:`make_policy`).
"""

from biped_slope_env.policies.balance import BalancePolicy
from biped_slope_env.policies.cop_walking import N_PHASE_FEATURES, CoPWalkingPolicy
from biped_slope_env.policies.env_info import env_drive, env_dt
from biped_slope_env.policies.hold import HoldPolicy
from biped_slope_env.policies.random import RandomPolicy
from biped_slope_env.policies.registry import (
    KINDS,
    NAMED_POLICIES,
    Policy,
    PolicyKind,
    PolicySpec,
    make_policy,
)
from biped_slope_env.policies.zero import ZeroPolicy

__all__ = [
    "KINDS",
    "BalancePolicy",
    "NAMED_POLICIES",
    "N_PHASE_FEATURES",
    "CoPWalkingPolicy",
    "HoldPolicy",
    "Policy",
    "PolicyKind",
    "PolicySpec",
    "RandomPolicy",
    "ZeroPolicy",
    "env_drive",
    "env_dt",
    "make_policy",
]
