"""Observation-only policies with the Stable-Baselines3 ``predict`` interface."""

from biped_slope_env.policies.hold import HoldPolicy, torque_limits

__all__ = ["HoldPolicy", "torque_limits"]
