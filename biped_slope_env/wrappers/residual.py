"""Residual action on top of an observation-only base controller (residual policy learning).

``action = clip(a_base(obs) + residual_scale * residual, -1, 1)``: the learned policy adds a correction
to what the base controller (by default the paper's CoP-feedback walking gait, ``CoPWalkingPolicy``)
commands. The wrapper appends what the base controller knows and the observation lacks, its gait phase
(sin, cos of 2 pi phase and the phase id), so that a memoryless policy can act on it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, Protocol

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from biped_slope_env import constants as C

N_PHASE_FEATURES = 3  # sin(2 pi phase), cos(2 pi phase), phase id
PHASE_ID_MAX = 16.0  # phase ids are small non-negative integers (the walking gait has 5)
BASE_POLICIES = ("cop", "hold")
DEFAULT_RESIDUAL_SCALE = 0.3


class BasePolicy(Protocol):
    """What the wrapper needs of a base controller (``CoPWalkingPolicy``, ``HoldPolicy``)."""

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True): ...

    def phase_features(self) -> np.ndarray: ...


def make_base_policy(name: str, env: gym.Env) -> BasePolicy:
    """Build the named base controller for ``env``: ``"cop"`` (CoPWalkingPolicy) or ``"hold"``."""
    if name == "cop":
        # Imported here, so the wrapper (and the "hold" base) work without the walking gait module.
        from biped_slope_env.policies.cop_walking import CoPWalkingPolicy

        return CoPWalkingPolicy(env)
    if name == "hold":
        from biped_slope_env.policies.hold import HoldPolicy

        return HoldPolicy(env)
    raise ValueError(f"base_policy must be one of {BASE_POLICIES} (or a policy object), got {name!r}")


def check_residual_scale(value: Any) -> float:
    """``residual_scale`` as a float in [0, 2]; ValueError naming the problem otherwise."""
    if isinstance(value, bool):
        raise ValueError(f"residual_scale must be a number in [0, 2], got {value!r}")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"residual_scale must be a number in [0, 2], got {value!r}") from None
    if not math.isfinite(v) or not 0.0 <= v <= 2.0:
        raise ValueError(f"residual_scale must be a finite number in [0, 2], got {v}")
    return v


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
        self.residual_scale = check_residual_scale(residual_scale)
        if isinstance(base_policy, str):
            self.base = make_base_policy(base_policy, env)
            self.base_name = base_policy
        elif isinstance(base_policy, type) or (callable(base_policy) and not hasattr(base_policy, "predict")):
            self.base = base_policy(env)  # a class or factory: env -> policy
            self.base_name = getattr(base_policy, "__name__", type(self.base).__name__)
        elif hasattr(base_policy, "predict") and hasattr(base_policy, "phase_features"):
            self.base = base_policy
            self.base_name = type(base_policy).__name__
        else:
            raise ValueError(
                f"base_policy must be one of {BASE_POLICIES}, a policy with predict() and phase_features(), "
                f"or a callable env -> policy; got {base_policy!r}"
            )
        if not (hasattr(self.base, "predict") and hasattr(self.base, "phase_features")):
            raise ValueError(f"base policy {self.base!r} lacks predict() or phase_features()")

        inner = env.observation_space
        low = np.concatenate([inner.low, [-1.0, -1.0, 0.0]])
        high = np.concatenate([inner.high, [1.0, 1.0, PHASE_ID_MAX]])
        self.observation_space = spaces.Box(low, high, dtype=np.float64)
        self.action_space = spaces.Box(-1.0, 1.0, (C.N_ACTUATORS,), np.float32)
        self._base_action = [0.0] * C.N_ACTUATORS  # Python floats (see step)
        self._phase = [0.0] * N_PHASE_FEATURES

    # --- Gymnasium API ----------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        obs, info = self.env.reset(seed=seed, options=options)
        self._call_base(obs, episode_start=True)
        info = dict(info)
        info["base_action"] = np.array(self._base_action)
        info["phase_features"] = np.array(self._phase)
        return np.concatenate([obs, self._phase]), info

    def step(self, action):
        # Written for speed on Python floats (the 6-vectors cost less as floats than as NumPy calls),
        # in the evaluation order of the NumPy expressions they replace: bit-identical
        # (tests/test_policy_identity.py).
        residual = self._checked_residual(action)
        scale = self.residual_scale
        a = [_clip1(r * scale + b) for r, b in zip(residual, self._base_action, strict=True)]
        base_action = self._base_action
        obs, reward, terminated, truncated, info = self.env.step(np.array(a))
        self._call_base(obs, episode_start=False)
        info = dict(info)
        info["base_action"] = np.array(base_action)
        info["residual"] = np.array(residual)
        info["action"] = np.array(a)
        info["phase_features"] = np.array(self._phase)
        return np.concatenate([obs, self._phase]), reward, terminated, truncated, info

    # --- internals --------------------------------------------------------------------------------
    def _call_base(self, obs: np.ndarray, episode_start: bool) -> None:
        action, _ = self.base.predict(obs, episode_start=_STARTS[episode_start], deterministic=True)
        if type(action) is np.ndarray and action.shape == (C.N_ACTUATORS,):
            values = action.tolist()
        else:
            values = np.asarray(action, dtype=np.float64).reshape(-1).tolist()
        if len(values) != C.N_ACTUATORS or not all(map(_finite_float, values)):
            raise RuntimeError(f"base policy {self.base_name} returned an invalid action {action!r}")
        phase = self.base.phase_features()
        p = phase.tolist() if type(phase) is np.ndarray else np.asarray(phase, dtype=np.float64).tolist()
        if (
            len(p) != 1
            or not isinstance(p[0], list)
            or len(p[0]) != N_PHASE_FEATURES
            or not all(map(_finite_float, p[0]))
            or not (abs(p[0][0]) <= 1.0 and abs(p[0][1]) <= 1.0)
            or not 0.0 <= p[0][2] <= PHASE_ID_MAX
        ):
            raise RuntimeError(
                f"base policy {self.base_name} returned phase features {phase!r}; expected shape "
                f"(1, {N_PHASE_FEATURES}): sin and cos in [-1, 1], a phase id in [0, {PHASE_ID_MAX:g}]"
            )
        # The base action goes through the same clip the env applies (a no-op for a well-behaved base).
        self._base_action = [_clip1(float(v)) for v in values]
        self._phase = [float(v) for v in p[0]]

    def _checked_residual(self, residual) -> list[float]:
        if type(residual) is not np.ndarray or residual.dtype.kind != "f":
            try:
                residual = np.asarray(residual, dtype=np.float64)
            except (TypeError, ValueError):
                raise ValueError(f"residual must be numeric, got {type(residual).__name__}") from None
        if residual.shape != (C.N_ACTUATORS,):
            raise ValueError(f"residual must have shape ({C.N_ACTUATORS},), got {residual.shape}")
        values = residual.tolist()  # Python floats: exact for float16/32/64
        if not all(map(math.isfinite, values)):
            raise ValueError(f"residual must be finite (no NaN or inf), got {residual}")
        return [_clip1(v) for v in values]


def _clip1(x: float) -> float:
    """np.clip(x, -1, 1) of a float that is not NaN."""
    return 1.0 if x > 1.0 else -1.0 if x < -1.0 else x


def _finite_float(x) -> bool:
    return isinstance(x, int | float) and math.isfinite(x)


_STARTS = {True: np.array([True]), False: np.array([False])}


def make_residual_env(
    residual_scale: float = DEFAULT_RESIDUAL_SCALE, base_policy: str = "cop", **env_kwargs: Any
) -> ResidualAction:
    """Entry point of ``BipedSlopeResidual-v0``: BipedSlope-v0 (any of its kwargs) + ResidualAction."""
    from biped_slope_env.envs import BipedSlopeEnv

    residual_scale = check_residual_scale(residual_scale)
    if isinstance(base_policy, str) and base_policy not in BASE_POLICIES:
        raise ValueError(f"base_policy must be one of {BASE_POLICIES}, got {base_policy!r}")
    return ResidualAction(BipedSlopeEnv(**env_kwargs), base_policy=base_policy, residual_scale=residual_scale)
