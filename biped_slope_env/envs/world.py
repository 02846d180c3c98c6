"""The world of an env as one value: floor, randomisation, reward weights, motors' thermal state, drive.

:class:`World` is what an evaluation holds fixed across policies (`biped_slope_env.eval.runner` resets
every field a model was trained with to its default unless the job sets it); the rest of an env's
arguments (rates, observation, spaces, fall thresholds, rendering) belong to the policy's env. Each
field is declared once, here, with its default, its unit and its check: the env takes a ``World``
(``BipedSlopeEnv(world=World(...))``) or the same fields as flat keywords
(``gym.make("BipedSlope-v0", slope_range_deg=(-2, 2))``), a flat keyword overriding its field. An env
class names its world in ``WORLD``; :class:`GaitWorld` adds BipedSlopeGait-v0's fields.

:func:`env_kwarg_names` and :func:`added_kwarg_names` list the flat keywords an env accepts, from the
signatures and the dataclass; :func:`pickles_by_keyword` records an env's call from its signature.
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

from gymnasium import spec as gym_spec
from gymnasium import utils
from gymnasium.envs.registration import load_env_creator

from biped_slope_env.errors import UsageError
from biped_slope_env.model import motor
from biped_slope_env.sim.randomization import Randomization
from biped_slope_env.sim.terrain import DEFAULT_RAMP_LENGTH_M, MAX_SLOPE_DEG, check_length_range
from biped_slope_env.validation import (
    check_choice,
    check_flag,
    check_number,
    check_pair,
    check_positive,
)

TERRAINS = ("plane", "ramps")


# --- checks: each returns the value as the env stores it, or raises UsageError (a ValueError) naming
# the argument; the generic ones are biped_slope_env.validation's -----------------------------------
def check_range(name: str, value: Any) -> tuple[float, float]:
    """A pair (low, high) of gradients [deg] within +-MAX_SLOPE_DEG."""
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError):
        raise UsageError(f"{name} must be a pair (low, high) of degrees, got {value!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise UsageError(f"{name} must be finite, got {value!r}")
    if lo > hi:
        raise UsageError(f"{name} must have low <= high, got {value!r}")
    if max(abs(lo), abs(hi)) > MAX_SLOPE_DEG:
        raise UsageError(f"{name} must lie within +-{MAX_SLOPE_DEG} degrees, got {value!r}")
    return lo, hi


def _check_terrain(name: str, value: Any) -> str:
    return check_choice(name, value, TERRAINS)


def _check_share(name: str, value: Any) -> float:
    try:
        share = float(value)
    except (TypeError, ValueError):
        share = math.nan
    if isinstance(value, bool) or not 0.0 <= share <= 1.0:
        raise UsageError(f"{name} must be a number in [0, 1], got {value!r}")
    return share


def _check_ambient(name: str, value: Any) -> float:
    try:
        return motor.ThermalParameters(ambient=float(value)).ambient
    except (TypeError, ValueError) as e:
        raise UsageError(f"{name} must be a finite temperature below the winding's max: {e}") from None


def _check_housing(name: str, value: Any) -> tuple[float, float] | None:
    return None if value is None else check_pair(name, value, -40.0, 120.0)


def _field(default: Any, check: Callable[[str, Any], Any]) -> Any:
    """A World field: its default and its check ``check(name, value) -> value as stored``."""
    return field(default=default, metadata={"check": check})


_weight = functools.partial(check_number, lo=0.0, hi=math.inf)  # the gait env's weights


@dataclass(frozen=True)
class World:
    """BipedSlope-v0's world (every BipedSlope-v0 env's): each field is the env keyword of its name.

    Checked and normalised at construction (ranges as float pairs, ``randomization`` as a
    :class:`~biped_slope_env.sim.randomization.Randomization`); ``ValueError`` names the field.
    """

    # --- terrain ------------------------------------------------------------------------------------
    terrain: str = _field("plane", _check_terrain)
    """The floor: "plane" (one gradient per episode) or "ramps" (segments of varying gradient)."""
    slope_range_deg: tuple[float, float] = _field((-5.0, 5.0), check_range)
    """Range of the gradient along the walking direction [deg], within +-30 (on ramps: the segments')."""
    cross_slope_range_deg: tuple[float, float] = _field((0.0, 0.0), check_range)
    """Range of the gradient across the walking direction [deg] (positive: left higher)."""
    ramp_length_m: tuple[float, float] = _field(DEFAULT_RAMP_LENGTH_M, lambda _, v: check_length_range(v))
    """Range of the ramps' segment lengths along the surface [m]."""

    # --- randomisation ------------------------------------------------------------------------------
    randomization: Randomization | dict | str | None = _field(None, lambda _, v: Randomization.from_any(v))
    """Domain randomisation: None, "default" or a dict of ranges (`biped_slope_env.sim.randomization`)."""
    randomization_share: float = _field(1.0, _check_share)
    """Share of the episodes randomised, in [0, 1] (the rest nominal)."""

    # --- reward weights (the terms: the env's REWARD_TERMS) -----------------------------------------
    forward_reward_weight: float = _field(50.0, check_positive)
    """Weight of the progress term [1/(m/s)]."""
    healthy_reward: float = _field(0.5, check_positive)
    """Alive bonus per step [-]."""
    ctrl_cost_weight: float = _field(0.01, check_positive)
    """Weight of the squared normalised action [-]."""

    # --- thermal ------------------------------------------------------------------------------------
    ambient_temp_c: float = _field(motor.T_AMBIENT, _check_ambient)
    """Ambient (and start) temperature of the motors [deg C], below the winding's 125."""
    truncate_on_overheat: bool = _field(False, check_flag)
    """Truncate ("overheated") when a winding passes its max temperature."""

    # --- drive --------------------------------------------------------------------------------------
    drive: str = _field(motor.DEFAULT_DRIVE, lambda _, v: motor.Drive(v).mode)
    """The drivers: "voltage" (voltage mode with the current limit) or "current" (current loops)."""
    supply_voltage: float = _field(
        motor.SUPPLY_VOLTAGE, lambda _, v: motor.Drive(supply_voltage=v).supply_voltage
    )
    """The drivers' supply [V], 5.69-48 (the stall torque G scales with it)."""

    def __post_init__(self):
        for f in dataclasses.fields(self):
            object.__setattr__(self, f.name, f.metadata["check"](f.name, getattr(self, f.name)))

    @classmethod
    def of(cls, world: World | None = None, **fields: Any) -> World:
        """A ``cls`` from ``world`` (None: the defaults; a World of another class: its common fields)
        with ``fields`` (flat keywords) set over it. An unknown name raises ``TypeError`` as an
        unexpected keyword argument would; a field ``world`` has that ``cls`` lacks, set away from its
        default, raises ``ValueError``."""
        names = cls.field_names()
        unknown = [n for n in fields if n not in names]
        if unknown:
            raise TypeError(
                f"got an unexpected keyword argument {unknown[0]!r} (neither the env's own argument nor a "
                f"field of its world, {cls.__name__})"
            )
        if world is None:
            return cls(**fields)
        if not isinstance(world, World):
            raise TypeError(f"world must be a {cls.__name__} or None, got {type(world).__name__}")
        if type(world) is cls and not fields:
            return world
        foreign = [
            f.name
            for f in dataclasses.fields(world)
            if f.name not in names and getattr(world, f.name) != getattr(type(world)(), f.name)
        ]
        if foreign:
            raise UsageError(f"{cls.__name__} has no field {foreign[0]!r} (this env has no such world)")
        return cls(**{**{n: getattr(world, n) for n in names if hasattr(world, n)}, **fields})

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in dataclasses.fields(cls))

    @classmethod
    def own_field_names(cls) -> tuple[str, ...]:
        """The fields ``cls`` adds over its base World (all of them for World)."""
        base = cls.__mro__[1]
        inherited = base.field_names() if issubclass(base, World) else ()
        return tuple(n for n in cls.field_names() if n not in inherited)

    @classmethod
    def defaults(cls) -> dict[str, Any]:
        """Each field's default, as a keyword takes it (``randomization``: None)."""
        return {f.name: f.default for f in dataclasses.fields(cls)}

    def replace(self, **fields: Any) -> World:
        """A copy with ``fields`` changed (checked anew)."""
        return dataclasses.replace(self, **fields)


@dataclass(frozen=True)
class GaitWorld(World):
    """BipedSlopeGait-v0's world: World's fields, the gait env's reward weights and start temperatures."""

    # --- reward weights -----------------------------------------------------------------------------
    tracking_reward_weight: float = _field(0.0, _weight)
    """Weight of the speed-tracking term [-] (> 0 needs a command_speed_range)."""
    termination_penalty: float = _field(0.0, _weight)
    """Cost of a fall, paid once [-]."""
    overload_cost_weight: float = _field(0.0, _weight)
    """Weight of the torque-over-continuous-rating cost [-]."""

    # --- thermal ------------------------------------------------------------------------------------
    housing_temp_range_c: tuple[float, float] | None = _field(None, _check_housing)
    """Range of the motors' start temperature [deg C] within [-40, 120]; None: the ambient."""


@dataclass(frozen=True)
class LocoWorld(GaitWorld):
    """BipedSlopeLoco-v0's world: GaitWorld's fields with the locomotion task's reward weights as their
    defaults (the task's reward is its own terms: no progress term, no control cost), and its two terms.
    Evaluation resets every World and GaitWorld field to those classes' defaults; the reward weights only
    shape training."""

    # --- reward weights, redefaulted (BipedSlopeLoco-v0's reward; the other envs keep theirs) -------
    forward_reward_weight: float = _field(0.0, check_positive)
    """Weight of the progress term [1/(m/s)]: off, the tracking term asks for the speed."""
    ctrl_cost_weight: float = _field(0.0, check_positive)
    """Weight of the squared normalised action [-]: off, the overload term charges torque."""
    tracking_reward_weight: float = _field(1.0, _weight)
    """Weight of the speed-tracking term [-]."""
    termination_penalty: float = _field(20.0, _weight)
    """Cost of a fall, paid once [-] (40 steps of the alive bonus)."""
    overload_cost_weight: float = _field(0.1, _weight)
    """Weight of the torque-over-continuous-rating cost [-]."""
    current_limit_weight: float = _field(0.0, _weight)
    """Weight of the cost on drives at their current limit (peak torque) [-]; 0 by default."""

    # --- reward weights, the locomotion task's own ------------------------------------------------
    swing_load_weight: float = _field(0.5, _weight)
    """Weight of the swing foot's share of the load [-] (the clock's periodic foot term)."""
    action_rate_weight: float = _field(0.02, _weight)
    """Weight of the squared change of the action between steps [-]."""
    heading_weight: float = _field(1.0, _weight)
    """Weight of the heading error's cost 1 - cos(psi) [-], psi the hip structure's yaw off the walk."""
    imitation_weight: float = _field(0.0, _weight)
    """Weight of the reference-gait imitation term [-] (the analytic gait's stride on the clock); 0 by
    default."""
    imitation_sigma_rad: float = _field(0.5, functools.partial(check_positive, allow_zero=False))
    """Width of the imitation term [rad]: exp(-|q - q_ref|^2 / sigma^2) over the six axis angles."""
    climb_power_w: float = _field(0.0, _weight)
    """The climbing power the tracked speed may ask for [W]: on a climb of gradient s > 0 the tracking
    term's target is at most ``climb_power_w / (m g sin s)``, m the robot's nominal mass (the speed at
    which lifting it takes that power); 0 (the default): no cap. Reward shaping only: the observed
    command is not capped."""


# --- the keywords of an env -------------------------------------------------------------------------
def init_signature(init: Callable, world_fields: Iterable[str], world: type[World], keep_var: bool):
    """``init``'s signature with ``world_fields`` spelled out as keyword-only parameters (defaults
    from ``world``) before its ``**kwargs``, which stays only with ``keep_var`` (the base env's keywords
    that a subclass passes on). Set as ``init.__signature__``: ``help()`` and ``inspect`` then list every
    flat keyword."""
    sig = inspect.signature(init)
    params = [p for p in sig.parameters.values() if p.kind is not inspect.Parameter.VAR_KEYWORD]
    var = [p for p in sig.parameters.values() if p.kind is inspect.Parameter.VAR_KEYWORD]
    hints = {f.name: f.type for f in dataclasses.fields(world)}
    defaults = world.defaults()
    params += [
        inspect.Parameter(n, inspect.Parameter.KEYWORD_ONLY, default=defaults[n], annotation=hints[n])
        for n in world_fields
    ]
    return sig.replace(parameters=params + (var if keep_var else []))


def pickles_by_keyword(init: Callable) -> Callable:
    """``init`` (an env's ``__init__``) followed by ``gymnasium.utils.EzPickle.__init__`` with the call's
    arguments, every one by keyword (a ``**kwargs`` spread into its names): pickle and ``copy.deepcopy``
    rebuild the env from them. The signature stays the one list of the env's arguments; a subclass's
    call, recorded after its base's, replaces it."""
    signature = inspect.signature(init)
    self_name = next(iter(signature.parameters))
    var = [p.name for p in signature.parameters.values() if p.kind is inspect.Parameter.VAR_KEYWORD]

    @functools.wraps(init)
    def __init__(self, *args: Any, **kwargs: Any) -> None:
        init(self, *args, **kwargs)
        call = signature.bind(self, *args, **kwargs).arguments
        del call[self_name]
        for name in var:
            call.update(call.pop(name, {}))
        utils.EzPickle.__init__(self, **call)

    return __init__


def env_kwarg_names(env: str | type) -> frozenset[str]:
    """Every flat keyword the env (an id such as "BipedSlope-v0", or its class) accepts: its world's
    fields and the arguments of its class and of the env classes it extends (``world`` itself aside)."""
    names: set[str] = set()
    for cls in _env_class(env).__mro__:
        if "__init__" not in vars(cls) or not hasattr(cls, "WORLD"):
            continue
        params = inspect.signature(cls.__init__).parameters.values()
        names.update(
            p.name
            for p in params
            if p.kind in (inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY)
            and p.name not in ("self", "world")
        )
        if not any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params):
            break  # the base env: nothing passed on
    return frozenset(names)


def added_kwarg_names(env: str | type) -> frozenset[str]:
    """The flat keywords ``env`` accepts beyond BipedSlope-v0's (the first env class of its lineage):
    empty for BipedSlope-v0, e.g. {"residual_scale", "base_policy"} for BipedSlopeResidual-v0."""
    cls = _env_class(env)
    root = [c for c in cls.__mro__ if hasattr(c, "WORLD")][-1]
    return env_kwarg_names(cls) - env_kwarg_names(root)


def _env_class(env: str | type) -> type:
    return env if isinstance(env, type) else load_env_creator(gym_spec(env).entry_point)


__all__ = [
    "MAX_SLOPE_DEG",
    "TERRAINS",
    "GaitWorld",
    "LocoWorld",
    "World",
    "added_kwarg_names",
    "check_range",
    "env_kwarg_names",
    "init_signature",
    "pickles_by_keyword",
]
