"""An env's observation as named parts: BipedSlope-v0's sensors (and its optional slope and privileged
tail), then the parts a subclass appends, each with its bounds.

:func:`extended_observation` gives the subclass's ``Box`` and its ``observation_groups()`` (the index
range of each part by name, e.g. for a critic that alone sees some of them: ``training.asymmetric``);
:func:`start_temperatures` draws the motors' start temperatures that both commanded-speed envs offer.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium import spaces

from biped_slope_env.model import constants as C
from biped_slope_env.model import motor
from biped_slope_env.sim.randomization import PRIVILEGED_DIM

TEMP_LOW_C, TEMP_HIGH_C = -40.0, 250.0  # bounds of the observed winding temperatures [deg C]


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
    "TEMP_HIGH_C",
    "TEMP_LOW_C",
    "extended_observation",
    "observed_temperatures",
    "start_temperatures",
    "temperature_part",
]
