"""BipedSlope-v0's ``info``: what a step (or a reset) reports beside its observation and reward.

:func:`step_info` builds it from the env's components; every entry is a copy or a new object (no env
state reaches a caller through an info), and every number is finite (the CoP of unloaded cells is 0,
with ``cop_valid`` False). The entries of BipedSlope-v0 (every id adds its own on top):

- ``slope_deg``, ``cross_slope_deg``: the episode's gradients [deg]; on ramps ``slope_deg`` is the gradient
  of the segment under the ankles' midpoint at every step.
- ``cop``: the measured CoP from the load cells, eq. (D.2) in 2-D, ``[x_forward, y_left]`` [m] in the slope
  frame at the ankle midpoint; ``[0, 0]``, the ankle midpoint, when the cells carry no load (in flight).
- ``cop_valid``: False exactly then (the CoP is undefined, eq. (D.3)'s total force being zero).
- ``distance``: [m] along the slope; on ramps along the surface (the profile's arc length between the
  CoM's world x at reset and now).
- ``reward_<name>``: each reward term (the env's ``REWARD_TERMS``, ``envs.reward``).
- ``termination_reason`` ("tilt", "height", "contact"; None while alive) and ``truncation_reason``
  (``envs.falls``; "overheated" with ``truncate_on_overheat``).
- ``push_active``: a push is acting in this step.
- ``winding_temp_c``: the six motors' winding temperatures [deg C], actuator order: the maxon RE25's
  two-node thermal model of ``biped_slope_env.model.motor``, from ``ambient_temp_c`` at every reset, driven
  by the drive's winding current, joint torque / (gear x efficiency x k_t), the resistance rising with
  temperature.
- On ramps: ``profile`` (the episode's ``[[length_m, slope_deg], ...]``) and ``segment`` (the index of the
  segment under the ankles).
- At reset: ``randomization`` (the values drawn for the episode, None when it is off) and
  ``friction_insufficient`` (the drawn friction cannot hold the floor's steepest gradient:
  mu < tan(gradient) + margin).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np


def step_info(
    floor: Any,
    perturbations: Any,
    distance: float,
    cop: Sequence[float],
    windings: Sequence[float],
    terms: Mapping[str, float] | None = None,
    termination_reason: str | None = None,
    truncation_reason: str | None = None,
    reset: bool = False,
) -> dict[str, Any]:
    """The info of a step (``terms``: the reward's) or of a reset (``reset=True``: the episode's draw).

    ``floor``: the env's :class:`~biped_slope_env.envs.floor.Floor` (on ramps, its profile and segment
    are reported too); ``perturbations``: its :class:`~biped_slope_env.envs.perturbation.Perturbations`;
    ``cop``: the CoP in the slope frame [m] (NaN where the cells carry no load); ``windings``: the six
    winding temperatures [deg C]."""
    cop_valid = cop[0] == cop[0]  # NaN (no load on the cells) is the one value unequal to itself
    info = {
        "slope_deg": floor.slope_deg,
        "cross_slope_deg": floor.cross_deg,
        "cop": np.array(cop) if cop_valid else np.zeros(2),
        "cop_valid": cop_valid,
        "distance": distance,
        **(terms or {}),
        "termination_reason": termination_reason,
        "truncation_reason": truncation_reason,
        "push_active": perturbations.push_left > 0,
        "winding_temp_c": np.array(windings),
    }
    if reset:
        sample = perturbations.sample
        info["randomization"] = None if sample is None else sample.as_info()
        info["friction_insufficient"] = perturbations.friction_insufficient
    if floor.terrain is not None:
        info["profile"] = [p[:] for p in floor.profile_info]  # a copy: no env state through an info
        info["segment"] = floor.segment
    return info


__all__ = ["step_info"]
