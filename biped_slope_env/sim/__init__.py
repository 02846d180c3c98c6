"""Thin accessors from MjData to the quantities a controller or a task needs."""

from biped_slope_env.sim.accessors import BipedIndex, slope_rotation

__all__ = ["BipedIndex", "slope_rotation"]
