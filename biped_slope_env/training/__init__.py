"""Training machinery: checkpoints, callbacks, loading trained policies, and the one policy factory."""

from biped_slope_env.training.policies import make_policy

__all__ = ["make_policy"]
