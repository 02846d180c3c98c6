from biped_slope_env.envs.biped_slope_gait_v0 import BipedSlopeGaitEnv
from biped_slope_env.envs.biped_slope_loco_v0 import BipedSlopeLocoEnv
from biped_slope_env.envs.biped_slope_residual_v0 import BipedSlopeResidualEnv
from biped_slope_env.envs.biped_slope_v0 import BipedSlopeEnv

__all__ = ["BipedSlopeEnv", "BipedSlopeGaitEnv", "BipedSlopeLocoEnv", "BipedSlopeResidualEnv"]
