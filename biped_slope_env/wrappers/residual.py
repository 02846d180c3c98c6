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
from gymnasium import spaces

from biped_slope_env.envs import BipedSlopeEnv
from biped_slope_env.model import constants as C
from biped_slope_env.policies.residual import (
    BASE_POLICIES,
    DEFAULT_RESIDUAL_SCALE,
    N_PHASE_FEATURES,
    PHASE_ID_MAX,
    BasePolicy,
    ResidualComposition,
    ResidualCore,
    check_residual_arguments,
)

__all__ = [
    "BASE_POLICIES",
    "DEFAULT_RESIDUAL_SCALE",
    "N_PHASE_FEATURES",
    "PHASE_ID_MAX",
    "BasePolicy",
    "ResidualAction",
    "make_residual_env",
]


class ResidualAction(ResidualComposition, gym.Wrapper):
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
    | `residual_scale` | 0.12    | gain of the residual on the normalised torques, in [0, 2]        |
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
        self.core = ResidualCore.of(base_policy, env, residual_scale)
        self.observation_space, self.action_space = ResidualCore.composed_spaces(env.observation_space)

    # --- Gymnasium API ----------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        return self.core.reset(*self.env.reset(seed=seed, options=options))

    def step(self, action):
        return self.core.step(self.env.step, action)


def make_residual_env(
    residual_scale: float = DEFAULT_RESIDUAL_SCALE, base_policy: str = "cop", **env_kwargs: Any
) -> ResidualAction:
    """Entry point of ``BipedSlopeResidual-v0``: BipedSlope-v0 (any of its kwargs) + ResidualAction."""

    residual_scale = check_residual_arguments(residual_scale, base_policy)  # before the model is built
    return ResidualAction(BipedSlopeEnv(**env_kwargs), base_policy=base_policy, residual_scale=residual_scale)
