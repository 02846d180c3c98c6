"""Ramps: a floor of planar segments whose gradient changes along the walk (pure numpy).

The floor of ``BipedSlope-v0(terrain="ramps")`` is a chain of planes along world +x, joined without
steps at kink lines ``x = x_k`` parallel to the world y axis. Every segment has the same gradient across
the walk (the episode's cross slope), so the kinks are straight lines that both neighbours contain:

    z(x, y) = z_i + tan(s_i) (x - x_i) + g_y y        for x_i <= x <= x_{i+1}

with ``s_i`` the segment's gradient along the walking direction (the rise angle of its section
``y = 0``, as the slope of the plane env), ``x_i`` and ``z_i`` its start on ``y = 0``, and
``g_y = tan(c) / cos(s_0)`` the common world-y gradient, chosen so that the first segment is exactly
the plane env's floor of slope ``s_0`` and cross slope ``c`` through the world origin.

Each segment's *slope frame* (x walking direction, z normal; the frame the env reports the CoP in) is
``R_y(-s_i) R_x(c_i)`` with ``tan(c_i) = g_y cos(s_i)`` (the plane env's frame for that segment;
``c_0 = c``). The segment's collision box is rotated about the normal so that its end faces meet the
kink lines exactly (its y axis is the kink direction ``u = (0, 1, g_y) / |.|``): neighbouring top faces
share their edge, with no step and no gap at any y.

Lengths are along the surface (along each segment's walking direction), from the start ``x_0``
(the ankles' midpoint at reset). Behind the start the first segment continues, and the last segment
runs to the end of the floor, ``FLOOR_AHEAD_M`` ahead of the start.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

MAX_SEGMENTS = 64  # collision boxes in the ramps scene (one mocap body each)
FLOOR_AHEAD_M = 24.0  # [m] along x from the start: 60 s at 40 cm/s, 10 min at 4 cm/s
FLOOR_BEHIND_M = 3.0  # [m] of the first segment behind the start
FLOOR_HALF_WIDTH_M = 5.0  # [m] half-width of every segment across the walk (>= 4 m on either side of y = 0)
BOX_HALF_THICKNESS_M = 0.05  # [m] the boxes' top faces are the floor
MIN_SEGMENT_M = 0.05  # [m]: shorter is no ramp (a third of the 160 mm foot)
# The largest |gradient| the model supports (joint ranges, contact geometry): every env and job checks it.
MAX_SLOPE_DEG = 30.0
DEFAULT_RAMP_LENGTH_M = (0.3, 1.0)


def slope_rotation(slope: float, cross_slope: float) -> np.ndarray:
    """Rotation matrix of the slope frame in the world frame, angles in radians.

    The slope frame's x axis is the walking direction, rising by ``slope`` (positive = uphill when
    walking forward); its y axis points left, rising by ``cross_slope`` (positive = left side higher);
    its z axis is the floor normal. R = R_y(-slope) R_x(cross_slope).
    """
    cs, ss = math.cos(slope), math.sin(slope)
    cc, sc = math.cos(cross_slope), math.sin(cross_slope)
    r_y = np.array([[cs, 0.0, -ss], [0.0, 1.0, 0.0], [ss, 0.0, cs]])
    r_x = np.array([[1.0, 0.0, 0.0], [0.0, cc, -sc], [0.0, sc, cc]])
    return r_y @ r_x


def check_length_range(value: Any) -> tuple[float, float]:
    """``ramp_length_m``: a pair (low, high) of segment lengths [m], MIN_SEGMENT_M <= low <= high."""
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"ramp_length_m must be a pair (low, high) of metres, got {value!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
        raise ValueError(f"ramp_length_m must be finite with low <= high, got {value!r}")
    if lo < MIN_SEGMENT_M or hi > FLOOR_AHEAD_M:
        raise ValueError(f"ramp_length_m must lie within [{MIN_SEGMENT_M}, {FLOOR_AHEAD_M}] m, got {value!r}")
    return lo, hi


def check_profile(profile: Any) -> tuple[tuple[float, float], ...]:
    """A profile ``[[length_m, slope_deg], ...]`` checked: ((length [m], slope [deg]), ...).

    Raises ValueError, saying what is wrong, for: not a list of pairs; an empty list; more than
    MAX_SEGMENTS segments; a length that is not finite, not positive, below MIN_SEGMENT_M or longer
    than the floor; a gradient that is not finite or beyond +-MAX_SLOPE_DEG; a total length longer
    than the floor ahead of the start (FLOOR_AHEAD_M).
    """
    if isinstance(profile, str | bytes) or not isinstance(profile, Sequence | np.ndarray):
        raise ValueError(f"profile must be a list of [length_m, slope_deg] pairs, got {profile!r}")
    if len(profile) == 0:
        raise ValueError("profile must have at least one [length_m, slope_deg] segment, got []")
    if len(profile) > MAX_SEGMENTS:
        raise ValueError(f"profile has {len(profile)} segments; the floor holds at most {MAX_SEGMENTS}")
    out = []
    for k, seg in enumerate(profile):
        try:
            length, slope = (float(v) for v in seg)
        except (TypeError, ValueError):
            raise ValueError(f"profile[{k}] must be a pair [length_m, slope_deg], got {seg!r}") from None
        if not math.isfinite(length) or length <= 0:
            raise ValueError(f"profile[{k}] length must be a finite number > 0 m, got {length}")
        if not MIN_SEGMENT_M <= length <= FLOOR_AHEAD_M:
            raise ValueError(
                f"profile[{k}] length {length} m is absurd: allowed [{MIN_SEGMENT_M}, {FLOOR_AHEAD_M}] m"
            )
        if not math.isfinite(slope) or abs(slope) > MAX_SLOPE_DEG:
            raise ValueError(f"profile[{k}] gradient must lie within +-{MAX_SLOPE_DEG} deg, got {slope}")
        out.append((length, slope))
    total = sum(length for length, _ in out)
    if total > FLOOR_AHEAD_M:
        raise ValueError(
            f"profile is {total:.3f} m long; the floor holds {FLOOR_AHEAD_M} m ahead of the start"
        )
    return tuple(out)


def sample_profile(
    rng: np.random.Generator, slope_range_deg: tuple[float, float], length_range_m: tuple[float, float]
) -> tuple[tuple[float, float], ...]:
    """Segments (length [m], slope [deg]) drawn uniformly until the floor ahead is covered.

    Per segment a length from ``length_range_m`` then a gradient from ``slope_range_deg``; stops
    when the lengths reach FLOOR_AHEAD_M (the last drawn one is cut to fit) or at MAX_SEGMENTS
    segments (the last then runs on to the end of the floor).
    """
    out: list[tuple[float, float]] = []
    total = 0.0
    while total < FLOOR_AHEAD_M and len(out) < MAX_SEGMENTS:
        (lo, hi), (s_lo, s_hi) = length_range_m, slope_range_deg
        length = float(rng.uniform(lo, hi)) if lo < hi else lo
        slope = float(rng.uniform(s_lo, s_hi)) if s_lo < s_hi else s_lo
        length = min(length, FLOOR_AHEAD_M - total)
        out.append((length, slope))
        total += length
    return tuple(out)


class RampTerrain:
    """Geometry of one episode's ramps: segment lookup, arc length, frames and collision boxes.

    ``profile``: ((length [m], slope [deg]), ...) as from :func:`check_profile`; ``cross_slope``: the
    first segment's cross slope [rad]; ``x0``: world x of the start (the ankles' midpoint at reset).
    The first segment's plane passes through the world origin.
    """

    def __init__(self, profile: Sequence[tuple[float, float]], cross_slope: float, x0: float):
        self.profile = tuple((float(a), float(b)) for a, b in profile)
        n = len(self.profile)
        self.lengths = np.array([p[0] for p in self.profile])
        self.slopes_deg = [p[1] for p in self.profile]  # s_i [deg], as given
        self.slopes = np.radians(self.slopes_deg)  # s_i [rad]
        self.cross_slope = float(cross_slope)
        self.g_y = math.tan(cross_slope) / math.cos(self.slopes[0])  # common world-y gradient
        # Start of each segment on y = 0 (x_i, z_i), then the end of the profile.
        self.x = np.empty(n + 1)
        self.z = np.empty(n + 1)
        self.x[0], self.z[0] = x0, math.tan(self.slopes[0]) * x0
        # The C library's cos, sin and atan entry by entry: NumPy's are dispatched by CPU feature (AVX2,
        # AVX-512), each path rounding differently in the last bit.
        cos_s = np.array([math.cos(a) for a in self.slopes.tolist()])
        sin_s = np.array([math.sin(a) for a in self.slopes.tolist()])
        self.x[1:] = x0 + np.cumsum(self.lengths * cos_s)
        self.z[1:] = self.z[0] + np.cumsum(self.lengths * sin_s)
        self.s = np.concatenate([[0.0], np.cumsum(self.lengths)])  # arc length at x_i
        self.x_end = x0 + FLOOR_AHEAD_M
        self._kinks = self.x[1:n].tolist()
        self.cross_slopes = np.array([math.atan(self.g_y * c) for c in cos_s.tolist()])  # c_i [rad]
        self.frames = np.array(
            [slope_rotation(s, c) for s, c in zip(self.slopes, self.cross_slopes, strict=True)]
        )

    def __len__(self) -> int:
        return len(self.profile)

    def segment_at(self, x: float) -> int:
        """Index of the segment under world x (the first behind the start, the last past the end)."""
        return bisect.bisect_right(self._kinks, x)

    def height(self, x: float, y: float) -> float:
        """Floor height z(x, y) [m] (module docstring)."""
        i = self.segment_at(x)
        return float(self.z[i] + math.tan(self.slopes[i]) * (x - self.x[i]) + self.g_y * y)

    def arc_length(self, x: float) -> float:
        """Distance along the surface (section y = 0) from the start to world x [m]; negative behind."""
        i = self.segment_at(x)
        return float(self.s[i] + (x - self.x[i]) / math.cos(self.slopes[i]))

    def plane_offset(self, i: int) -> float:
        """d_i = n_i . p_i of segment i's plane n_i . p = d_i (n_i its unit normal)."""
        return float(self.frames[i][:, 2] @ np.array([self.x[i], 0.0, self.z[i]]))

    def boxes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Collision boxes (centre (n, 3), rotation (n, 3, 3), half-sizes (n, 3)) whose top faces are the
        segments, from FLOOR_BEHIND_M behind the start to the end of the floor."""
        n = len(self)
        u = np.array([0.0, 1.0, self.g_y]) / math.hypot(1.0, self.g_y)  # kink direction
        centres, rots, sizes = np.empty((n, 3)), np.empty((n, 3, 3)), np.empty((n, 3))
        for i in range(n):
            xa = self.x[i] - (FLOOR_BEHIND_M if i == 0 else 0.0)
            xb = self.x_end if i == n - 1 else self.x[i + 1]
            t = math.tan(self.slopes[i])
            pa = np.array([xa, 0.0, self.z[i] + t * (xa - self.x[i])])
            pb = np.array([xb, 0.0, self.z[i] + t * (xb - self.x[i])])
            normal = self.frames[i][:, 2]
            x_box = np.cross(u, normal)  # in the plane, across the kink lines
            rots[i] = np.column_stack([x_box, u, normal])
            sizes[i] = (0.5 * float((pb - pa) @ x_box), FLOOR_HALF_WIDTH_M, BOX_HALF_THICKNESS_M)
            centres[i] = 0.5 * (pa + pb) - BOX_HALF_THICKNESS_M * normal
        return centres, rots, sizes
