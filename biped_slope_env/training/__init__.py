"""Training machinery: the config, PPO runs, checkpoints, callbacks, and loading trained policies (the
registry's ``"saved"`` kind, :mod:`biped_slope_env.training.saved_policy`)."""
