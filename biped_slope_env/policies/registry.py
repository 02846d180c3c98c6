"""The analytic policies by name: the one table every name of a controller is built from.

``"cop"``: the paper's CoP-feedback walking gait (:class:`~biped_slope_env.policies.cop_walking.
CoPWalkingPolicy`, the paper gait ``GAITS["paper"]``); ``"cop_fast"``: it with ``GAITS["fast"]``, the
fastest hand-tuned GaitConfig; ``"hold"``: the joint hold (:class:`~biped_slope_env.policies.hold.
HoldPolicy`); ``"zero"``: zero torque (:class:`~biped_slope_env.policies.zero.ZeroPolicy`). Each entry is
``constructor(env, **kwargs)``: the gains and other constructor arguments pass through.

The factory of every policy spec, these names, saved models and the shipped models' names, is
:func:`biped_slope_env.training.policies.make_policy` (saved models live in the training layer, above
this one); the residual's base controller is built from this table
(:func:`biped_slope_env.policies.residual.resolve_base_policy`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol

import gymnasium as gym
import numpy as np

from biped_slope_env.control.gait import GAITS
from biped_slope_env.policies.cop_walking import CoPWalkingPolicy
from biped_slope_env.policies.hold import HoldPolicy
from biped_slope_env.policies.zero import ZeroPolicy


class Policy(Protocol):
    """The Stable-Baselines3 ``predict`` interface every policy of the project has."""

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, Any]: ...


def _cop_fast(env: gym.Env, **kwargs: Any) -> CoPWalkingPolicy:
    return CoPWalkingPolicy(env, **{"gait": GAITS["fast"], **kwargs})


def _zero(env: gym.Env | None = None, **kwargs: Any) -> ZeroPolicy:
    return ZeroPolicy(**kwargs)  # reads nothing of the env


ANALYTIC_POLICIES: dict[str, Callable[..., Policy]] = {
    "cop": CoPWalkingPolicy,
    "cop_fast": _cop_fast,
    "hold": HoldPolicy,
    "zero": _zero,
}
NAMED_POLICIES = tuple(ANALYTIC_POLICIES)  # the analytic controllers, built by name
