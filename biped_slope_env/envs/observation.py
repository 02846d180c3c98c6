"""An env's observation as named parts: BipedSlope-v0's sensors (and its optional slope and privileged
tail), then the parts a subclass appends, each with its bounds.

:class:`SensorObservation` is BipedSlope-v0's own: its bounds, and the observation of a step made from
the sensors' MjData view, the randomisation's sensor pipeline and the floor.

:func:`extended_observation` gives the subclass's ``Box`` and its ``observation_groups()`` (the index
range of each part by name, e.g. for a critic that alone sees some of them: ``training.asymmetric``);
:func:`start_temperatures` draws the motors' start temperatures that both commanded-speed envs offer;
:class:`History` is ``BipedSlopeLoco-v1``'s history of past encoder readings and actions.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium import spaces

from biped_slope_env.model import constants as C
from biped_slope_env.model import motor
from biped_slope_env.sim.randomization import PRIVILEGED_DIM
from biped_slope_env.sim.terrain import MAX_SLOPE_DEG

try:  # the ufunc behind np.clip, without np.clip's Python-level argument handling (~3 us a call)
    from numpy._core.umath import clip as fast_clip
except ImportError:  # NumPy < 2
    try:
        from numpy.core.umath import clip as fast_clip
    except ImportError:
        fast_clip = np.clip

TEMP_LOW_C, TEMP_HIGH_C = -40.0, 250.0  # bounds of the observed winding temperatures [deg C]
PRIVILEGED_BOUND = 20.0  # bound of every entry of the privileged vector (randomization.Sample.vector)

# Physical bounds of the sensors (the observation is clipped to them): encoder angles, encoder
# velocities, load cells (one cell can carry at most ~25 times the weight on impact), gyro,
# accelerometer, quaternion.
OBS_HIGH = np.concatenate(
    [
        np.full(6, math.pi),
        np.full(6, 200.0),
        np.full(8, 1000.0),
        np.full(3, 100.0),
        np.full(3, 2000.0),
        np.ones(4),
    ]
)


class SensorObservation:
    """BipedSlope-v0's observation: the 30 sensors (through the randomisation's sensor pipeline in a
    randomised episode), then, where observed, the gradients under the robot [rad] and the draw's
    privileged vector, clipped to their bounds (``low``, ``high``). ``extra``: anything past the plain
    sensors (a tail, or the sensor pipeline: :meth:`attach`)."""

    def __init__(self, observe_slope: bool, observe_randomization: bool):
        self.slope, self.randomization = observe_slope, observe_randomization
        high = np.concatenate(
            [
                OBS_HIGH,
                [math.radians(MAX_SLOPE_DEG)] * 2 if observe_slope else [],
                [PRIVILEGED_BOUND] * PRIVILEGED_DIM if observe_randomization else [],
            ]
        )
        low = -high
        low[C.OBS_LOAD_CELLS] = 0.0
        self.low, self.high = low, high
        self.extra = observe_slope or observe_randomization
        self.buf = np.empty(len(high))

    def space(self) -> spaces.Box:
        return spaces.Box(self.low, self.high, dtype=np.float64)

    def attach(self, sensor_pipeline_active: bool) -> None:
        """Whether the randomisation's sensor pipeline can be on (its noise, bias, low-pass, delay)."""
        self.extra = self.extra or sensor_pipeline_active

    def start(self, slope: float, cross: float) -> None:
        """A new episode's buffer, with the floor's gradients in it."""
        self.buf = np.empty(len(self.high))
        self.floor(slope, cross)

    def floor(self, slope: float, cross: float) -> None:
        """The gradients under the robot [rad] (the ramps' segment changed), where observed."""
        if self.slope:
            self.buf[C.OBS_SLOPE] = (slope, cross)

    def __call__(self, sensors: np.ndarray, perturbations: Any, floor: Any) -> np.ndarray:
        """The observation of ``sensors`` (MjData's sensor view, ``BipedViews.obs``), through
        ``perturbations``' sensor pipeline in a randomised episode, with the tail of ``floor`` (its
        ``slope``, ``cross``) where observed."""
        if self.extra:
            p = perturbations
            obs = self.buf.copy()
            obs[: C.OBS_SENSOR_DIM] = p.sensors(sensors) if p.sample is not None else sensors
            if self.randomization:
                obs[-PRIVILEGED_DIM:] = p.privileged(floor.slope, floor.cross)
            return fast_clip(obs, self.low, self.high, out=obs)
        return fast_clip(sensors, self.low, self.high)

    def safe(self, sensors: np.ndarray, perturbations: Any, floor: Any) -> np.ndarray:
        """The observation with NaN and inf as 0 (a step that ends the episode on a bad state)."""
        return np.nan_to_num(self(sensors, perturbations, floor), nan=0.0, posinf=0.0, neginf=0.0)


def extended_observation(
    inner: spaces.Box,
    observe_slope: bool,
    observe_randomization: bool,
    parts: Sequence[tuple[str, Any, Any]],
) -> tuple[spaces.Box, dict[str, tuple[int, int]]]:
    """(Box, groups) of BipedSlope-v0's observation ``inner`` followed by ``parts``, each ``(name, low,
    high)`` with arrays of its size; groups: "sensors", then "slope" and "randomization" where observed,
    then each part, as ``[start, stop)``."""
    groups = {"sensors": (0, C.OBS_SENSOR_DIM)}
    at = C.OBS_SENSOR_DIM
    if observe_slope:
        groups["slope"] = (at, at + 2)
        at += 2
    if observe_randomization:
        groups["randomization"] = (at, at + PRIVILEGED_DIM)
        at += PRIVILEGED_DIM
    if at != inner.shape[0]:
        raise ValueError(f"the inner observation has {inner.shape[0]} entries, its groups {at}")
    low, high = [inner.low], [inner.high]
    for name, lo, hi in parts:
        lo, hi = np.asarray(lo, dtype=np.float64).ravel(), np.asarray(hi, dtype=np.float64).ravel()
        groups[name] = (at, at + lo.size)
        at += lo.size
        low.append(lo)
        high.append(hi)
    return spaces.Box(np.concatenate(low), np.concatenate(high), dtype=np.float64), groups


def temperature_part() -> tuple[str, np.ndarray, np.ndarray]:
    """The "temperature" part: the six winding temperatures [deg C], actuator order."""
    return "temperature", np.full(C.N_ACTUATORS, TEMP_LOW_C), np.full(C.N_ACTUATORS, TEMP_HIGH_C)


def observed_temperatures(windings: Sequence[float]) -> list[float]:
    """The winding temperatures as observed: within the part's bounds."""
    return [min(max(t, TEMP_LOW_C), TEMP_HIGH_C) for t in windings]


class History:
    """The observation's "history" part: ``steps`` frames, the newest first, each a past observation's
    encoders (angles, rates) and the action before it. At each step the current frame (that of the
    observation just made) replaces the oldest; the part shows the frames before it."""

    FRAME = 2 * C.N_ACTUATORS + C.N_ACTUATORS  # encoder angles, encoder rates, action

    def __init__(self, steps: int):
        self.steps = steps
        self.frames: list[np.ndarray] = []
        self.current = np.zeros(self.FRAME)

    def part(self, inner: spaces.Box) -> tuple[str, np.ndarray, np.ndarray]:
        """The part's bounds: the encoders' of ``inner`` (the sensors' observation) and the action's."""
        enc = np.r_[C.OBS_ENCODER_POS, C.OBS_ENCODER_VEL]
        lo = np.concatenate([inner.low[enc], -np.ones(C.N_ACTUATORS)])
        hi = np.concatenate([inner.high[enc], np.ones(C.N_ACTUATORS)])
        return "history", np.tile(lo, self.steps), np.tile(hi, self.steps)

    def push(self, obs: np.ndarray, action_before: list[float], reset: bool = False) -> None:
        """Makes (``obs``'s encoders, ``action_before``) the current frame; the one it replaces becomes
        the history's first (at reset: every frame is the new one). Nothing without a history."""
        if not self.steps:
            return
        frame = np.concatenate([obs[C.OBS_ENCODER_POS], obs[C.OBS_ENCODER_VEL], action_before])
        if reset:
            self.frames = [frame] * self.steps
        else:
            self.frames = [self.current, *self.frames[:-1]]
        self.current = frame


def start_temperatures(
    thermal: motor.WindingThermalModel,
    rng: np.random.Generator,
    housing_range: tuple[float, float] | None,
    info: dict[str, Any],
) -> None:
    """After a reset: with ``housing_range=(lo, hi)`` each motor's housing and winding start at a
    temperature drawn uniformly from it (``rng``: the env's), reported in ``info["winding_temp_c"]``."""
    if housing_range is None:
        return
    lo, hi = housing_range
    start = rng.uniform(lo, hi, size=C.N_ACTUATORS).tolist()
    thermal.reset(winding=start, housing=start)
    info["winding_temp_c"] = np.array(start)


__all__ = [
    "OBS_HIGH",
    "PRIVILEGED_BOUND",
    "History",
    "SensorObservation",
    "TEMP_HIGH_C",
    "TEMP_LOW_C",
    "extended_observation",
    "fast_clip",
    "observed_temperatures",
    "start_temperatures",
    "temperature_part",
]
