from biped_slope_env.envs.biped_slope_v0 import BipedSlopeEnv

__all__ = ["BipedSlopeEnv"]
