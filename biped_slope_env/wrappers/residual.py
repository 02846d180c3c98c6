"""Residual action on top of an observation-only base controller (residual policy learning), as a wrapper.

``action = clip(a_base(obs) + residual_scale * residual, -1, 1)``: the learned policy adds a correction
to what the base controller (by default the paper's CoP-feedback walking gait, ``CoPWalkingPolicy``)
commands. The wrapper appends what the base controller knows and the observation lacks, its gait phase
(sin, cos of 2 pi phase and the phase id), so that a memoryless policy can act on it.

``BipedSlopeResidual-v0`` is the same composition as an env in its own right
(:class:`biped_slope_env.envs.BipedSlopeResidualEnv`); both run :class:`ResidualCore`. The wrapper stays
for wrapping any BipedSlope env (or a wrapper of one).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from biped_slope_env.envs import BipedSlopeEnv
from biped_slope_env.model import constants as C
from biped_slope_env.policies.residual import (
    BASE_POLICIES,
    DEFAULT_RESIDUAL_SCALE,
    N_PHASE_FEATURES,
    PHASE_HIGH,
    PHASE_ID_MAX,
    PHASE_LOW,
    BasePolicy,
    ResidualCore,
    check_base_policy,
    check_residual_scale,
    resolve_base_policy,
)

__all__ = [
    "BASE_POLICIES",
    "DEFAULT_RESIDUAL_SCALE",
    "N_PHASE_FEATURES",
    "PHASE_ID_MAX",
    "BasePolicy",
    "ResidualAction",
    "check_base_policy",
    "check_residual_scale",
    "make_residual_env",
]


class ResidualAction(gym.Wrapper):
    r"""Residual action and base-controller phase on top of a BipedSlope env.

    ## Protocol
    - ``reset``: the env's first observation ``o_0`` goes to the base controller with
      ``episode_start=True``; its action ``a_base`` and phase features are stored; the wrapper returns
      ``[o_0, phase features]``.
    - ``step(r)``: ``a = clip(a_base + residual_scale * r, -1, 1)`` is applied; the base controller is
      evaluated once on the new observation (its action is used on the next step).

    The base controller sees each of the env's observations exactly once, in order, as it would
    running on the env directly, so with ``residual_scale = 0`` or ``r = 0`` the trajectory is
    identical, bit for bit, to running the base controller directly on the env. (Both shipped bases
    read only the 30 sensor values; an appended slope, ``observe_slope=True``, is ignored by them.)

    ## Action Space
    `Box(-1, 1, (6,), float32)`, the residual in the env's action order. Values outside [-1, 1] are
    clipped; NaN, inf, a non-numeric value or a wrong shape raise ``ValueError`` (as the env does).

    ## Observation Space
    The env's observation followed by 3 phase features of the base controller: sin(2 pi phase),
    cos(2 pi phase) and the phase id, in [0, 16] (zeros for the ``hold`` base, which has no gait).

    ## Info
    The env's info plus ``base_action`` (6), ``residual`` (6, after clipping), ``action`` (6, what the
    env received) and ``phase_features`` (3).

    ## Arguments
    | Argument         | Default | Meaning                                                          |
    |------------------|---------|------------------------------------------------------------------|
    | `base_policy`    | "cop"   | "cop" (CoPWalkingPolicy), "hold" (HoldPolicy), a policy object   |
    |                  |         | with predict() and phase_features(), or a callable env -> policy |
    | `residual_scale` | 0.3     | gain of the residual on the normalised torques, in [0, 2]        |
    """

    def __init__(
        self,
        env: gym.Env,
        base_policy: str | BasePolicy | Callable[[gym.Env], BasePolicy] = "cop",
        residual_scale: float = DEFAULT_RESIDUAL_SCALE,
    ):
        super().__init__(env)
        if not isinstance(env.action_space, spaces.Box) or env.action_space.shape != (C.N_ACTUATORS,):
            raise ValueError(f"env must have a Box action space of shape ({C.N_ACTUATORS},)")
        if not isinstance(env.observation_space, spaces.Box) or len(env.observation_space.shape) != 1:
            raise ValueError("env must have a flat Box observation space")
        residual_scale = check_residual_scale(residual_scale)
        self.core = ResidualCore(*resolve_base_policy(base_policy, env), residual_scale)
        inner = env.observation_space
        low = np.concatenate([inner.low, PHASE_LOW])
        high = np.concatenate([inner.high, PHASE_HIGH])
        self.observation_space = spaces.Box(low, high, dtype=np.float64)
        self.action_space = spaces.Box(-1.0, 1.0, (C.N_ACTUATORS,), np.float32)

    @property
    def base(self) -> BasePolicy:
        return self.core.base

    @property
    def base_name(self) -> str:
        return self.core.base_name

    @property
    def residual_scale(self) -> float:
        return self.core.residual_scale

    # --- Gymnasium API ----------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        obs, info = self.env.reset(seed=seed, options=options)
        core = self.core
        core.start(obs)
        info = dict(info)
        info["base_action"] = np.array(core.base_action)
        info["phase_features"] = np.array(core.phase)
        return np.concatenate([obs, core.phase]), info

    def step(self, action):
        core = self.core
        base_action = core.base_action
        residual, a = core.compose(action)
        obs, reward, terminated, truncated, info = self.env.step(np.array(a))
        core.observe(obs)
        info = dict(info)
        info["base_action"] = np.array(base_action)
        info["residual"] = np.array(residual)
        info["action"] = np.array(a)
        info["phase_features"] = np.array(core.phase)
        return np.concatenate([obs, core.phase]), reward, terminated, truncated, info


def make_residual_env(
    residual_scale: float = DEFAULT_RESIDUAL_SCALE, base_policy: str = "cop", **env_kwargs: Any
) -> ResidualAction:
    """Entry point of ``BipedSlopeResidual-v0``: BipedSlope-v0 (any of its kwargs) + ResidualAction."""

    residual_scale = check_residual_scale(residual_scale)
    check_base_policy(base_policy)
    return ResidualAction(BipedSlopeEnv(**env_kwargs), base_policy=base_policy, residual_scale=residual_scale)
