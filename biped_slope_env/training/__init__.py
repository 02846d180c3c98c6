"""Training machinery: checkpoints, callbacks, and loading trained policies."""
