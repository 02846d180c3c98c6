"""Residual action on top of an observation-only base controller: ``a = clip(a_base + s r, -1, 1)``.

``ResidualCore`` is the one implementation of the residual composition, shared by the
``BipedSlopeResidual-v0`` env (:mod:`biped_slope_env.envs.biped_slope_residual_v0`) and the
``ResidualAction`` wrapper (:mod:`biped_slope_env.wrappers.residual`). It holds the base controller (by
default the paper's CoP-feedback walking gait, ``CoPWalkingPolicy``), its last action and its gait phase
(sin, cos of 2 pi phase and the phase id), which the env appends to the observation so that a memoryless
policy can act on it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, Protocol

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from biped_slope_env.control.gait import N_PHASE_FEATURES
from biped_slope_env.model import constants as C
from biped_slope_env.policies import registry

PHASE_ID_MAX = 16.0  # phase ids are small non-negative integers (the walking gait has 5)
BASE_POLICIES = registry.names(residual_base=True)  # the kinds with phase_features()
# The shipped models' authority: 0.12 of the full voltage, half the peak torque at stall (24 V drive).
DEFAULT_RESIDUAL_SCALE = 0.12
PHASE_LOW = np.array([-1.0, -1.0, 0.0])
PHASE_HIGH = np.array([1.0, 1.0, PHASE_ID_MAX])


class BasePolicy(Protocol):
    """What the residual needs of a base controller (``CoPWalkingPolicy``, ``HoldPolicy``)."""

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True): ...

    def phase_features(self) -> np.ndarray: ...


def check_base_policy(base_policy: Any) -> None:
    """ValueError naming :data:`BASE_POLICIES` if ``base_policy`` is a string that is not one of them."""
    if isinstance(base_policy, str) and base_policy not in BASE_POLICIES:
        raise ValueError(
            f"base_policy must be one of {BASE_POLICIES} or a policy object, got {base_policy!r}"
        )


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


def check_residual_arguments(residual_scale: Any, base_policy: Any) -> float:
    """The checks of the composition's two arguments, before anything is built: ``residual_scale`` as
    :func:`check_residual_scale` returns it; ValueError for either (:func:`check_base_policy`)."""
    residual_scale = check_residual_scale(residual_scale)
    check_base_policy(base_policy)
    return residual_scale


def resolve_base_policy(
    base_policy: str | BasePolicy | Callable[[gym.Env], BasePolicy], env: gym.Env
) -> tuple[BasePolicy, str]:
    """``(policy, name)`` from a name in BASE_POLICIES, a policy object or a callable env -> policy."""
    if isinstance(base_policy, str):
        check_base_policy(base_policy)
        base, name = registry.make_policy(base_policy, env), base_policy
    elif isinstance(base_policy, type) or (callable(base_policy) and not hasattr(base_policy, "predict")):
        base = base_policy(env)  # a class or factory: env -> policy
        name = getattr(base_policy, "__name__", type(base).__name__)
    elif hasattr(base_policy, "predict") and hasattr(base_policy, "phase_features"):
        base, name = base_policy, type(base_policy).__name__
    else:
        raise ValueError(
            f"base_policy must be one of {BASE_POLICIES}, a policy with predict() and phase_features(), "
            f"or a callable env -> policy; got {base_policy!r}"
        )
    if not (hasattr(base, "predict") and hasattr(base, "phase_features")):
        raise ValueError(f"base policy {base!r} lacks predict() or phase_features()")
    return base, name


def action_dimension_error(shape: tuple[int, ...], what: str, n: int = C.N_ACTUATORS) -> ValueError:
    """A wrong-shaped action, in the words of Gymnasium's MuJoCo envs (``MujocoEnv.do_simulation``)."""
    return ValueError(
        f"Action dimension mismatch. Expected {(n,)}, found {shape}: the {what} must have shape ({n},)"
    )


def checked_vector(value, what: str, n: int = C.N_ACTUATORS) -> list[float]:
    """``value`` as ``n`` Python floats clipped to [-1, 1]; ValueError if it is not numeric, not of
    shape ``(n,)`` (in Gymnasium's words) or not finite."""
    if type(value) is not np.ndarray or value.dtype.kind != "f":
        try:
            value = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"{what} must be numeric, got {type(value).__name__}") from None
    if value.shape != (n,):
        raise action_dimension_error(value.shape, what, n)
    values = value.tolist()  # Python floats: exact for float16/32/64
    if not all(map(math.isfinite, values)):
        raise ValueError(f"{what} must be finite (no NaN or inf), got {value}")
    return [_clip1(v) for v in values]


class ResidualCore:
    r"""The residual composition for one env: base controller, its last action and phase features.

    - ``start(obs)`` at reset: the env's first observation goes to the base controller with
      ``episode_start=True``.
    - ``compose(r)`` before a step: ``a = clip(a_base + residual_scale * r, -1, 1)`` (lists of floats:
      the clipped residual and the action).
    - ``observe(obs)`` after a step: the base controller is evaluated once on the new observation (its
      action is used on the next step).

    The base controller sees each of the env's observations exactly once, in order, as it would running
    on the env directly, so with ``residual_scale = 0`` or ``r = 0`` the trajectory is identical, bit for
    bit, to running the base controller directly on the env.

    ``reset`` and ``step`` are the composed env's Gymnasium calls around the inner env's (the
    ``BipedSlopeResidual-v0`` env's base class, or the wrapped env): the phase features appended to the
    observation, ``base_action``, ``residual``, ``action`` and ``phase_features`` added to a copy of its
    info; ``composed_spaces`` are the composed env's observation and action spaces.
    """

    def __init__(self, base: BasePolicy, name: str, residual_scale: float):
        self.base = base
        self.base_name = name
        self.residual_scale = check_residual_scale(residual_scale)
        self.base_action = [0.0] * C.N_ACTUATORS  # Python floats (see compose)
        self.phase = [0.0] * N_PHASE_FEATURES
        # An env's step between its phases: before()'s (base action, residual, composed action)
        self.pending: tuple | None = None

    @classmethod
    def of(
        cls,
        base_policy: str | BasePolicy | Callable[[gym.Env], BasePolicy],
        env: gym.Env,
        residual_scale: float = DEFAULT_RESIDUAL_SCALE,
    ) -> ResidualCore:
        """The composition on ``env`` (the plain env's spaces: the base reads its sensor observation),
        ``base_policy`` as :func:`resolve_base_policy` takes it; ValueError for a bad argument."""
        residual_scale = check_residual_scale(residual_scale)
        return cls(*resolve_base_policy(base_policy, env), residual_scale)

    @staticmethod
    def composed_spaces(inner: spaces.Box) -> tuple[spaces.Box, spaces.Box]:
        """(observation space, action space) of the composed env over an inner observation space
        ``inner``: ``inner`` with the 3 phase features appended; the residual, ``Box(-1, 1, (6,))``."""
        low, high = np.concatenate([inner.low, PHASE_LOW]), np.concatenate([inner.high, PHASE_HIGH])
        return (
            spaces.Box(low, high, dtype=np.float64),
            spaces.Box(-1.0, 1.0, (C.N_ACTUATORS,), np.float32),
        )

    def reset(self, obs: np.ndarray, info: dict[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
        """The composed env's reset from the inner env's ``(obs, info)``: the base starts on ``obs``."""
        self.start(obs)
        info = dict(info)
        info["base_action"] = np.array(self.base_action)
        info["phase_features"] = np.array(self.phase)
        return np.concatenate([obs, self.phase]), info

    def step(self, env_step: Callable[[np.ndarray], tuple], residual) -> tuple:
        """The composed env's step: ``a = compose(residual)`` goes to the inner env's ``env_step(a)``,
        whose observation the base then sees (:meth:`observe`)."""
        pending = self.before(residual)
        return self.after(env_step(pending[2]), pending)

    def before(self, residual) -> tuple[list[float], list[float], np.ndarray]:
        """The first half of :meth:`step`: (base action, residual, composed action ``a``) of this step;
        ``a`` (an array) is what the inner env steps with."""
        base_action = self.base_action
        r, a = self.compose(residual)
        return base_action, r, np.array(a)

    def after(self, inner: tuple, pending: tuple[list[float], list[float], np.ndarray]) -> tuple:
        """The second half of :meth:`step`: the inner env's step result ``inner`` and :meth:`before`'s
        ``pending`` to the composed env's (the base sees the new observation)."""
        obs, reward, terminated, truncated, info = inner
        base_action, r, a = pending
        self.observe(obs)
        info = dict(info)
        info["base_action"] = np.array(base_action)
        info["residual"] = np.array(r)
        info["action"] = a.copy()
        info["phase_features"] = np.array(self.phase)
        return np.concatenate([obs, self.phase]), reward, terminated, truncated, info

    def start(self, obs: np.ndarray) -> None:
        self._call_base(obs, episode_start=True)

    def observe(self, obs: np.ndarray) -> None:
        self._call_base(obs, episode_start=False)

    def compose(self, residual) -> tuple[list[float], list[float]]:
        # On Python floats: the 6-vectors cost less as floats than as NumPy calls.
        r = self.checked_residual(residual)
        scale = self.residual_scale
        return r, [_clip1(x * scale + b) for x, b in zip(r, self.base_action, strict=True)]

    def checked_residual(self, residual) -> list[float]:
        return checked_vector(residual, "residual")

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
        self.base_action = [_clip1(float(v)) for v in values]
        self.phase = [float(v) for v in p[0]]


class ResidualComposition:
    """What an env composed by a :class:`ResidualCore` ``core`` shows of it (the
    ``BipedSlopeResidual-v0`` env and the ``ResidualAction`` wrapper): its base and residual gain."""

    core: ResidualCore

    @property
    def base(self) -> BasePolicy:
        """The base controller."""
        return self.core.base

    @property
    def base_name(self) -> str:
        """The base controller's name ("cop", "hold", or its class's or factory's name)."""
        return self.core.base_name

    @property
    def residual_scale(self) -> float:
        """The residual's gain, in [0, 2]."""
        return self.core.residual_scale


def _clip1(x: float) -> float:
    """np.clip(x, -1, 1) of a float that is not NaN."""
    return 1.0 if x > 1.0 else -1.0 if x < -1.0 else x


def _finite_float(x) -> bool:
    return isinstance(x, int | float) and math.isfinite(x)


_STARTS = {True: np.array([True]), False: np.array([False])}
