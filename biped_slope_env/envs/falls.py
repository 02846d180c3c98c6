"""BipedSlope-v0's checks after each step: whether the step can be trusted, the distance walked, the falls.

:class:`StepChecks` holds the fall thresholds (the env's ``max_tilt_deg`` and ``min_height``) and the
count of MuJoCo's warnings so far in the episode. After a step's physics the env calls it on the step's
views; it answers the distance along the walking direction and the reasons the episode ends, if any:

* truncation ``"mujoco_warning:<names>"``: MuJoCo warned in this step (it resets MjData on a bad qpos,
  qvel or qacc; the other warnings, full contact or constraint buffers, also mean the step cannot be
  trusted); ``"diverged"``: a velocity is not finite. The distance then stays as it was.
* termination ``"tilt"``: the hip structure's z axis more than ``max_tilt_deg`` off the vertical;
  ``"height"``: its origin lower than ``min_height`` above the floor plane; ``"contact"``: a body other
  than a sole pad touches the floor.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco

from biped_slope_env.model import constants as C
from biped_slope_env.sim.accessors import dot3
from biped_slope_env.validation import check_positive


class StepChecks:
    """The checks of one env (its thresholds checked here); ``warnings``: MuJoCo's warnings counted in
    the episode (0 at :meth:`start`)."""

    def __init__(self, max_tilt_deg: float, min_height: float):
        self.max_tilt_deg = check_positive("max_tilt_deg", max_tilt_deg, allow_zero=False)
        self.min_height = check_positive("min_height", min_height)
        self.cos_max_tilt = math.cos(math.radians(self.max_tilt_deg))
        self.warnings = 0

    def start(self) -> None:
        """A new episode: no warning counted."""
        self.warnings = 0

    def __call__(
        self, views: Any, sensors: list[float], xpos: list[float], floor: Any, com0: list[float]
    ) -> tuple[float | None, str | None, str | None]:
        """``(distance, termination_reason, truncation_reason)`` after a step; ``distance`` [m] the hip
        structure's CoM along the walking direction since ``com0`` (its position at reset), on ramps
        along the surface (None: the step is not trusted). ``views``: the env's ``BipedViews``;
        ``sensors``, ``xpos``: this step's ``sensordata.tolist()`` and flat ``xpos.tolist()``;
        ``floor``: the env's :class:`~biped_slope_env.envs.floor.Floor`."""
        number = views.warning_number.tolist()
        n = sum(number)
        if n > self.warnings:
            self.warnings = n
            names = ",".join(mujoco.mjtWarning(i).name for i, w in enumerate(number) if w)
            return None, None, "mujoco_warning:" + names
        if not all(map(math.isfinite, views.qvel.tolist())):
            return None, None, "diverged"
        # Distance of the CoM along the walking direction since reset [m], w . (c - c_0).
        c = views.torso_com.tolist()
        if floor.terrain is not None:  # along the surface: the profile's arc length from the start CoM's x
            distance = floor.terrain.arc_length(c[0]) - floor.s0
        else:
            distance = dot3(floor.walk_dir_list, [c[0] - com0[0], c[1] - com0[1], c[2] - com0[2]])
        if views.torso_xmat[8] < self.cos_max_tilt:
            return distance, "tilt", None
        if dot3(floor.normal_list, views.torso_xpos_of(xpos)) - floor.offset < self.min_height:
            return distance, "height", None
        if any(sensors[C.SENSOR_FALL_CONTACTS]):  # = BipedIndex.non_sole_contact(data)
            return distance, "contact", None
        return distance, None, None


__all__ = ["StepChecks"]
