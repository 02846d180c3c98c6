"""Gymnasium wrappers over the BipedSlope envs."""

from biped_slope_env.wrappers.curriculum import SlopeCurriculum
from biped_slope_env.wrappers.residual import N_PHASE_FEATURES, ResidualAction, make_residual_env

__all__ = ["N_PHASE_FEATURES", "ResidualAction", "SlopeCurriculum", "make_residual_env"]
