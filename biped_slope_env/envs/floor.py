"""The floor of an episode: its gradient, the slope frame and, on ramps, the segment under the robot.

:class:`Floor` is the part of ``BipedSlope-v0``'s state that the terrain owns. At reset the env draws the
episode's floor from the reset options and the world's ranges (:func:`draw`), sets its start gradient
(:meth:`Floor.set`) and, on ramps, lays the segments from the robot's ankles on (:meth:`Floor.lay`). Each
step reads the slope frame ``R = R_y(-slope) R_x(cross)`` (x the walking direction, z the floor normal;
``sim.accessors.slope_rotation``) as flat lists, and on ramps :meth:`Floor.track` makes the segment under
the ankles' midpoint the one those reads are of.

On ramps (``terrain="ramps"``) the floor is a chain of planar segments along world +x whose gradient
changes along the walk, joined at kinks without steps or gaps (``biped_slope_env.sim.terrain``): each
episode draws the segments' lengths from ``ramp_length_m`` and their gradients from ``slope_range_deg``,
until the floor's 24 m ahead of the start are covered (at most 64 segments; the last runs to the end of the
floor; behind the start the first segment continues). The cross slope is one per episode: every segment
has the same gradient along world y, the first segment's cross slope being the episode's
``cross_slope_deg``. The slope frame (CoP, height, pushes, ``observe_slope``) is that of the segment under
the ankles' midpoint.

``reset(options={"profile": [[length_m, slope_deg], ...]})`` sets the segments exactly: lengths along the
surface, forward from the ankles' midpoint at reset (each in [0.05, 24] m, 24 m in all, at most 64
segments, gradients within +-30 deg; otherwise ValueError). It combines with ``cross_slope_deg``; with
``slope_deg`` it is a ValueError (``slope_deg`` alone is one segment to the end of the floor); on the plane
it is a ValueError (:func:`check_options`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import mujoco
import numpy as np

from biped_slope_env.envs.world import MAX_SLOPE_DEG
from biped_slope_env.model import constants as C
from biped_slope_env.sim.accessors import slope_rotation
from biped_slope_env.sim.ramps import RampFloor
from biped_slope_env.sim.terrain import FLOOR_AHEAD_M, RampTerrain, check_profile, sample_profile

RESET_OPTIONS = frozenset({"slope_deg", "cross_slope_deg", "profile"})
Profile = tuple[tuple[float, float], ...]  # (length [m], gradient [deg]) per segment (sim.terrain)


def option_angle(
    options: Mapping[str, Any], key: str, rng: tuple[float, float], np_random: np.random.Generator
) -> float:
    """The angle [rad] of reset option ``key`` [deg], checked; without it a uniform draw from ``rng``
    [deg] (no draw for an empty range)."""
    if key in options:
        value = options[key]
        try:
            if isinstance(value, str | bytes | bool | np.bool_):  # float("5") would pass a typo of type
                raise TypeError
            deg = float(value)
        except (TypeError, ValueError):
            raise ValueError(
                f"reset option {key} must be a number of degrees, got {value!r} ({type(value).__name__})"
            ) from None
        if not math.isfinite(deg) or abs(deg) > MAX_SLOPE_DEG:
            raise ValueError(f"reset option {key} must lie within +-{MAX_SLOPE_DEG} degrees, got {deg}")
    else:
        deg = float(np_random.uniform(*rng)) if rng[0] < rng[1] else rng[0]
    return math.radians(deg)


def check_options(options: Mapping[str, Any] | None, ramps: bool) -> dict[str, Any]:
    """The reset options as a dict, checked: only :data:`RESET_OPTIONS`, ``profile`` only on ramps and
    not with ``slope_deg`` (checked with ``sim.terrain.check_profile``)."""
    options = dict(options or {})
    unknown = set(options) - RESET_OPTIONS
    if unknown:
        raise ValueError(f"unknown reset options {sorted(unknown)}; allowed: {sorted(RESET_OPTIONS)}")
    if "profile" in options:
        if not ramps:
            raise ValueError("reset option profile needs terrain='ramps'; this env has terrain='plane'")
        if "slope_deg" in options:
            raise ValueError("reset options profile and slope_deg exclude each other: give one")
        options["profile"] = check_profile(options["profile"])
    return options


def draw(
    options: Mapping[str, Any], world, np_random: np.random.Generator, ramps: bool
) -> tuple[float, float, float, Profile | None]:
    """The episode's floor from checked reset options (:func:`check_options`) and the world's ranges:
    ``(slope, cross, steepest, profile)``, the angles [rad] (``steepest``: the steepest gradient of the
    floor, for the friction check) and on ramps the profile (None on the plane). The draws are in the
    order slope (or profile), then cross slope."""
    profile = None
    if not ramps:
        slope = option_angle(options, "slope_deg", world.slope_range_deg, np_random)
        steepest = slope
    else:
        if "profile" in options:
            profile = options["profile"]
        elif "slope_deg" in options:  # one segment to the end of the floor
            option_angle(options, "slope_deg", (0.0, 0.0), np_random)  # checks it
            profile = ((FLOOR_AHEAD_M, float(options["slope_deg"])),)
        else:
            profile = sample_profile(np_random, world.slope_range_deg, world.ramp_length_m)
        slope = math.radians(profile[0][1])
        steepest = math.radians(max((g for _, g in profile), key=abs))
    cross = option_angle(options, "cross_slope_deg", world.cross_slope_range_deg, np_random)
    return slope, cross, steepest, profile


def stance_axes(slope: float, cross: float) -> list[float]:
    """The six motor-axis angles [rad] (actuator order) of :func:`stance` on a floor of gradient ``slope``
    and cross gradient ``cross`` [rad]: the hip differential 0, the sway -a (tan a = tan c / cos s), each
    ankle's pitch -slope and roll ``cross``."""
    alpha = math.atan2(math.tan(cross), math.cos(slope))
    return [0.0, -alpha, -slope, cross, -slope, cross]


def restand(q_stand: list[float], terrain: RampTerrain, old: int, new: int) -> list[float]:
    """Ramps: the standing pose ``q_stand`` (motor-axis angles [rad]) moved by :func:`stance_axes`' change
    from segment ``old`` of ``terrain`` to segment ``new``. Held at the first segment's, every kink would
    offset the locomotion task's targets by the change of gradient: an ankle offset of -2.7 deg alone fells
    ``models/dynamic`` on a plane in 8 of 8 episodes (docs/results/dynamic/crest/)."""
    a = stance_axes(float(terrain.slopes[new]), float(terrain.cross_slopes[new]))
    b = stance_axes(float(terrain.slopes[old]), float(terrain.cross_slopes[old]))
    return [q + x - y for q, x, y in zip(q_stand, a, b, strict=True)]


def stance(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    home_qpos: np.ndarray,
    ix: Mapping[str, int],
    slope: float,
    cross: float,
) -> np.ndarray:
    """The robot standing on a floor of gradient ``slope`` and cross gradient ``cross`` [rad], feet flat
    and legs vertical, the soles' midpoint at the origin: the qpos (``data`` is left posed at it with the
    root at the origin, its kinematics computed). ``ix``: the qpos address of each joint by name.

    The hip structure is rolled parallel to the line between the ankles (tan a = tan c / cos s), the legs
    vertical, the ankles taking up the gradient: foot = R_y(-slope) R_x(cross) = the slope frame.
    """
    alpha = math.atan2(math.tan(cross), math.cos(slope))
    qpos = home_qpos.copy()
    qpos[3:7] = [math.cos(alpha / 2), math.sin(alpha / 2), 0.0, 0.0]
    for side in ("L", "R"):
        qpos[ix[f"hip_roll_{side}"]] = -alpha
        qpos[ix[f"ankle_pitch_{side}"]] = -slope
        qpos[ix[f"ankle_roll_{side}"]] = cross
    qpos[0:3] = 0.0
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    sole_mid = 0.5 * (data.site(C.SOLE_L).xpos + data.site(C.SOLE_R).xpos)
    qpos[0:3] = -sole_mid
    return qpos


class Floor:
    """The floor under the robot and what a step reads of it.

    Attributes (the step's reads): ``slope``, ``cross`` [rad] and ``slope_deg``, ``cross_deg``; ``frame``,
    the slope frame (3, 3) and ``frame_list`` its rows flattened; ``normal_list`` the floor normal and
    ``walk_dir_list`` the walking direction (the frame's z and x columns); ``offset``, d of the floor
    plane n . p = d under the robot (0 on the plane). On ramps: ``ramp_floor`` (the boxes' ids),
    ``terrain``, ``segment`` (the index of the segment under the ankles), ``s0`` (the start CoM's arc
    length) and ``profile_info`` (the profile as lists, for the info).
    """

    def __init__(self, ramp_floor: RampFloor | None):
        self.ramp_floor = ramp_floor
        self.terrain: RampTerrain | None = None
        self.segment = 0
        self.s0 = 0.0
        self.profile_info: list[list[float]] | None = None
        self.set(0.0, 0.0)

    def set(self, slope: float, cross: float) -> None:
        """A plane of gradient ``slope`` and cross gradient ``cross`` [rad] through the origin."""
        self.slope, self.cross = slope, cross
        self.offset = 0.0
        self.slope_deg, self.cross_deg = math.degrees(slope), math.degrees(cross)
        r = slope_rotation(slope, cross)
        self.frame = r
        self.frame_list = r.ravel().tolist()
        self.normal_list = r[:, 2].tolist()
        self.walk_dir_list = r[:, 0].tolist()

    def lay(
        self, model: mujoco.MjModel, data: mujoco.MjData, profile: Profile, cross: float, x0: float
    ) -> None:
        """Ramps: lay the segments of ``profile`` from ``x0`` (the ankles' midpoint) on, then
        ``mj_forward``; the segment under the robot is found by the next :meth:`track`."""
        terrain = RampTerrain(profile, cross, x0=x0)
        self.ramp_floor.apply(model, data, terrain)
        mujoco.mj_forward(model, data)
        self.terrain = terrain
        self.profile_info = [list(p) for p in profile]
        self.segment = -1

    def track(self, ankles: tuple[float, ...]) -> bool:
        """Ramps: make the segment under the ankles' midpoint (``ankles``: both ankles' x, y, z) the
        floor of the step's reads; whether it changed."""
        i = self.terrain.segment_at(0.5 * (ankles[0] + ankles[3]))
        if i == self.segment:
            return False
        t = self.terrain
        self.segment = i
        self.slope = float(t.slopes[i])
        self.slope_deg = t.slopes_deg[i]
        r = t.frames[i]
        self.frame = r
        self.frame_list = r.ravel().tolist()
        self.normal_list = r[:, 2].tolist()
        self.offset = t.plane_offset(i)
        return True
