"""Training configuration: rl-baselines3-zoo style YAML, loaded once, validated, overridden, resolved.

A config names the env (``env_id``, ``env_kwargs``), the PPO policy and hyperparameters, the budget and
seeds, the checkpointing and an optional curriculum. Its schema and defaults are one typed dataclass,
:class:`TrainConfig` (sections :class:`PolicyKwargs`, :class:`Hyperparameters`, :class:`Normalize`,
:class:`Curriculum`): each field's annotation and bounds are its check. :meth:`TrainConfig.load` (and
:func:`load_config`, its resolved dict) reads the YAML, merges it over the defaults, applies
``dotted.key=value`` overrides and validates every key and type: an unknown key or a wrong type raises
``ConfigError`` (a ``UsageError``) whose message names the key. The resolved config (every key,
defaults filled in) is what the training run writes into its folder.

YAML note: PyYAML reads ``1e6`` (no dot) as a string; write ``!!float 1e6`` or ``1000000`` (numbers in
overrides on the command line, such as ``n_timesteps=2e5``, are parsed as numbers).
"""

from __future__ import annotations

import copy
import math
import re
import typing
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field, fields, is_dataclass
from pathlib import Path
from typing import Any, Literal

import yaml

from biped_slope_env.envs import world
from biped_slope_env.errors import UsageError

# Observation groups a privileged critic may see alone (policy_kwargs.critic_only; BipedSlopeGait-v0's
# observation_groups()).
CRITIC_ONLY_GROUPS = ("slope", "randomization", "temperature")
# The envs with a commanded speed (command_speed_range) and observation groups: the per-env curriculum and
# a privileged critic need one.
COMMAND_ENV_IDS = ("BipedSlopeGait-v0", "BipedSlopeLoco-v0", "BipedSlopeLoco-v1", "BipedSlopeLoco-v2")
# Env kwargs that make no sense in a training config (rendering of the workers).
FORBIDDEN_ENV_KWARGS = ("render_mode", "width", "height", "camera_name", "camera_id", "default_camera_config")


class ConfigError(UsageError):
    """A config key is unknown, missing or has a wrong type or value; the message names the key."""


# --- the config, typed ------------------------------------------------------------------------------
# Each field's annotation is its check (int, float, bool, Literal choices, ``X | None``, a nested
# section); ``lo``/``hi`` bound a number; ``check`` names the check of a value with a shape of its own
# (``_SPECIAL``). A field with ``omit=True`` is left out of the resolved config while it is None (SB3
# then uses its own default), so the resolved files keep the keys they always had.
def _field(default: Any = None, *, lo=None, hi=None, lo_open=False, check=None, omit=False, factory=None):
    meta = {"bounds": (lo, hi, lo_open), "check": check, "omit": omit}
    if factory is not None:
        return field(default_factory=factory, metadata=meta)
    return field(default=default, metadata=meta)


@dataclass
class PolicyKwargs:
    """SB3 ``policy_kwargs`` of the MlpPolicy."""

    net_arch: Any = _field(factory=lambda: {"pi": [64, 64], "vf": [64, 64]}, check="net_arch")
    activation_fn: Literal["tanh", "relu", "elu", "leaky_relu"] = "tanh"
    log_std_init: float = _field(0.0, lo=-20.0, hi=5.0)
    ortho_init: bool = True
    share_features_extractor: bool | None = _field(None, omit=True)
    # observation groups only the critic sees (training.asymmetric; BipedSlopeGait-v0's groups)
    critic_only: Any = _field(None, check="critic_only", omit=True)


@dataclass
class Hyperparameters:
    """PPO's arguments (rl-baselines3-zoo names); ``learning_rate`` may be ``lin_<number>``."""

    learning_rate: Any = _field(3.0e-4, check="learning_rate")
    n_steps: int = _field(2048, lo=2)
    batch_size: int = _field(256, lo=2)
    n_epochs: int = _field(10, lo=1)
    gamma: float = _field(0.99, lo=0.0, hi=1.0, lo_open=True)
    gae_lambda: float = _field(0.95, lo=0.0, hi=1.0)
    clip_range: float = _field(0.2, lo=0.0, lo_open=True)
    clip_range_vf: float | None = _field(None, lo=0.0, lo_open=True, omit=True)
    normalize_advantage: bool = True
    ent_coef: float = _field(0.0, lo=0.0)
    vf_coef: float = _field(0.5, lo=0.0)
    max_grad_norm: float = _field(0.5, lo=0.0, lo_open=True)
    target_kl: float | None = _field(None, lo=0.0, lo_open=True)
    use_sde: bool | None = _field(None, omit=True)
    sde_sample_freq: int | None = _field(None, lo=-1, omit=True)


@dataclass
class Normalize:
    """VecNormalize's arguments."""

    norm_obs: bool = True
    norm_reward: bool = True
    clip_obs: float = _field(10.0, lo=0.0, lo_open=True)
    clip_reward: float = _field(10.0, lo=0.0, lo_open=True)


@dataclass
class Curriculum:
    """The curriculum. ``global``: one level for all envs, up on the training success rate
    (CurriculumSchedule); ``per_env``: each env its own level over slope, cross slope and command, up
    or down on its own episodes (wrappers.CommandCurriculum; needs BipedSlopeGait-v0 with a
    command_speed_range)."""

    enabled: bool = False
    mode: Literal["global", "per_env"] = "global"
    slope_start_deg: float = _field(5.0, lo=0.0, hi=30.0)
    slope_max_deg: float = _field(15.0, lo=0.0, hi=30.0)
    cross_start_deg: float = _field(0.0, lo=0.0, hi=30.0)
    cross_max_deg: float = _field(10.0, lo=0.0, hi=30.0)
    levels: int = _field(4, lo=1)
    success_threshold: float = _field(0.8, lo=0.0, hi=1.0, lo_open=True)
    window: int = _field(40, lo=1)
    command_min_mps: float = _field(0.02, lo=0.0, hi=0.5)
    command_start_mps: float = _field(0.035, lo=0.0, hi=0.5)
    command_max_mps: float = _field(0.08, lo=0.0, hi=0.5)
    promote_ratio: float = _field(0.8, lo=0.0)
    demote_ratio: float = _field(0.5, lo=0.0)
    random_share: float = _field(0.2, lo=0.0, hi=1.0)


@dataclass
class TrainConfig:
    """A training run: the env, the PPO policy and hyperparameters, the budget and seeds, the
    checkpointing and the curriculum. ``TrainConfig.load(path, overrides)`` reads it from YAML."""

    env_id: Literal[
        "BipedSlope-v0",
        "BipedSlopeResidual-v0",
        "BipedSlopeGait-v0",
        "BipedSlopeLoco-v0",
        "BipedSlopeLoco-v1",
        "BipedSlopeLoco-v2",
    ] = "BipedSlopeResidual-v0"
    env_kwargs: dict = _field(factory=dict, check="env_kwargs")  # checked by building the env
    max_episode_steps: int | None = _field(None, lo=1)  # None: the registration's (2000 steps = 20 s)
    policy: Literal["MlpPolicy"] = "MlpPolicy"
    policy_kwargs: PolicyKwargs = field(default_factory=PolicyKwargs)
    zero_init_actor: bool = False  # zero the actor's last layer, so the initial mean action is 0
    # A saved model folder (model.zip + vecnormalize.pkl) whose policy weights and observation
    # statistics start this run: a fine-tune on new ranges (the optimizer and the step count start anew).
    init_from: str | None = _field(None, check="init_from", omit=True)
    hyperparameters: Hyperparameters = field(default_factory=Hyperparameters)
    normalize: Normalize = field(default_factory=Normalize)
    n_envs: int = _field(2, lo=1)
    # how the training envs run (training.ppo.make_vec_env): "threaded" (one process, physics in threads:
    # biped_slope_env.vector), "subproc" (SB3 SubprocVecEnv), "dummy" (one thread)
    vec_env: Literal["threaded", "subproc", "dummy"] = "threaded"
    n_timesteps: int = _field(1_000_000, lo=1)
    seed: int = _field(0, lo=0)
    checkpoint_freq: int = _field(100_000, lo=1)
    keep_checkpoints: int = _field(3, lo=1)
    device: Literal["cpu", "cuda", "auto"] = "cpu"
    torch_threads: int = _field(1, lo=1)
    progress_bar: bool = True
    success_speed: float = _field(0.01, lo=0.0, lo_open=True)  # [m/s]: no fall and at least this speed
    curriculum: Curriculum = field(default_factory=Curriculum)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> TrainConfig:
        """The config of a mapping of (possibly partial) sections: every key and type checked, the
        rest the defaults, the cross-key rules applied."""
        return _build(cls, validate(merge(DEFAULTS, data)))

    @classmethod
    def load(cls, path: str | Path | None = None, overrides: Iterable[str] = ()) -> TrainConfig:
        """Read ``path`` (YAML) once, over the defaults, with ``dotted.key=value`` overrides."""
        return _build(cls, load_config(path, overrides))

    def to_dict(self) -> dict[str, Any]:
        """The resolved config: what a run writes to its folder (unset optional fields left out)."""
        return _resolved(self)


def typed(cfg: TrainConfig | Mapping[str, Any]) -> TrainConfig:
    """A config as :class:`TrainConfig`: itself, or the typed value of a resolved dict (what
    :func:`load_config` returns: already checked, so it is not checked again)."""
    return cfg if isinstance(cfg, TrainConfig) else _build(TrainConfig, cfg)


def as_kwargs(section: Any) -> dict[str, Any]:
    """A section's fields as keyword arguments (``PPO(**as_kwargs(cfg.hyperparameters))``), its unset
    optional fields left out (the library's defaults)."""
    return _resolved(section)


def _resolved(obj: Any) -> dict[str, Any]:
    out = {}
    for f in fields(obj):
        v = getattr(obj, f.name)
        if not (v is None and f.metadata.get("omit")):
            out[f.name] = _resolved(v) if is_dataclass(v) else copy.deepcopy(v)
    return out


def _build(cls: type, data: Mapping[str, Any]) -> Any:
    hints = typing.get_type_hints(cls)
    kw = {}
    for f in fields(cls):
        if f.name in data:
            v = data[f.name]
            kw[f.name] = _build(hints[f.name], v) if is_dataclass(hints[f.name]) else copy.deepcopy(v)
    return cls(**kw)


def _checker(annotation: Any, meta: Mapping[str, Any]) -> Any:
    """The check of a field, from its annotation and bounds."""
    if meta.get("check"):
        return _SPECIAL[meta["check"]]
    args = typing.get_args(annotation)
    if type(None) in args:  # X | None
        (inner,) = [a for a in args if a is not type(None)]
        return _optional(_checker(inner, meta))
    lo, hi, lo_open = meta.get("bounds", (None, None, False))
    if typing.get_origin(annotation) is Literal:
        return _choice(*args)
    if annotation is bool:
        return _bool
    if annotation is int:
        return _int(lo)
    if annotation is float:
        return _float(lo, hi, lo_open)
    raise TypeError(f"no check for a field of type {annotation!r}")  # a new type needs its check here


def _schema(cls: type) -> dict[str, Any]:
    """{key: check, or the nested schema of a section} of a config dataclass."""
    hints = typing.get_type_hints(cls)
    return {
        f.name: _schema(hints[f.name]) if is_dataclass(hints[f.name]) else _checker(hints[f.name], f.metadata)
        for f in fields(cls)
    }


# --- field checks -----------------------------------------------------------------------------------
def _tname(v: Any) -> str:
    return type(v).__name__


def _fail(key: str, expected: str, value: Any) -> ConfigError:
    return ConfigError(f"config key '{key}': expected {expected}, got {value!r} ({_tname(value)})")


def _int(lo: int | None = None) -> Callable[[str, Any], int]:
    def check(key: str, v: Any) -> int:
        what = "an integer" + (f" >= {lo}" if lo is not None else "")
        if isinstance(v, bool):
            raise _fail(key, what, v)
        if isinstance(v, float) and math.isfinite(v) and v.is_integer():
            v = int(v)
        if not isinstance(v, int):
            raise _fail(key, what, v)
        if lo is not None and v < lo:
            raise _fail(key, what, v)
        return v

    return check


def _float(lo: float | None = None, hi: float | None = None, lo_open: bool = False) -> Callable:
    def check(key: str, v: Any) -> float:
        bounds = []
        if lo is not None:
            bounds.append(f"{'>' if lo_open else '>='} {lo}")
        if hi is not None:
            bounds.append(f"<= {hi}")
        what = "a number" + (" " + " and ".join(bounds) if bounds else "")
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise _fail(key, what, v)
        v = float(v)
        if not math.isfinite(v):
            raise _fail(key, what, v)
        if lo is not None and (v < lo or (lo_open and v == lo)):
            raise _fail(key, what, v)
        if hi is not None and v > hi:
            raise _fail(key, what, v)
        return v

    return check


def _optional(check: Callable) -> Callable:
    def opt(key: str, v: Any) -> Any:
        return None if v is None else check(key, v)

    return opt


def _bool(key: str, v: Any) -> bool:
    if not isinstance(v, bool):
        raise _fail(key, "true or false", v)
    return v


def _choice(*allowed: str) -> Callable:
    def check(key: str, v: Any) -> str:
        if not isinstance(v, str) or v not in allowed:
            raise _fail(key, f"one of {list(allowed)}", v)
        return v

    return check


def _learning_rate(key: str, v: Any) -> float | str:
    # A number, or rl-zoo's "lin_<number>" for a linear decay to 0.
    if isinstance(v, str):
        m = re.fullmatch(r"lin_([0-9.eE+-]+)", v)
        try:
            if m is None or not float(m.group(1)) > 0:
                raise ValueError
        except ValueError:
            raise _fail(key, "a number > 0 or 'lin_<number>'", v) from None
        return v
    return _float(0.0, lo_open=True)(key, v)


def _layers(key: str, v: Any) -> list[int]:
    if not isinstance(v, list) or not v or not all(isinstance(n, int) and not isinstance(n, bool) for n in v):
        raise _fail(key, "a non-empty list of layer sizes (integers)", v)
    if min(v) < 1:
        raise _fail(key, "layer sizes >= 1", v)
    return list(v)


def _net_arch(key: str, v: Any) -> list[int] | dict[str, list[int]]:
    if isinstance(v, dict):
        unknown = set(v) - {"pi", "vf"}
        if unknown:
            raise ConfigError(f"config key '{key}.{sorted(unknown)[0]}' is unknown; allowed: ['pi', 'vf']")
        missing = {"pi", "vf"} - set(v)
        if missing:
            raise ConfigError(f"config key '{key}.{sorted(missing)[0]}' is missing")
        return {k: _layers(f"{key}.{k}", v[k]) for k in ("pi", "vf")}
    return _layers(key, v)


def _critic_only(key: str, v: Any) -> list[str]:
    if not isinstance(v, list) or any(x not in CRITIC_ONLY_GROUPS for x in v):
        raise _fail(key, f"a list of observation groups out of {list(CRITIC_ONLY_GROUPS)}", v)
    return list(v)


def _init_from(key: str, v: Any) -> str:
    if not isinstance(v, str) or not v:
        raise _fail(key, "a saved model folder (model.zip + vecnormalize.pkl)", v)
    missing = [n for n in ("model.zip", "vecnormalize.pkl") if not (Path(v) / n).is_file()]
    if missing:
        raise ConfigError(f"config key '{key}': {v!r} is not a saved model folder (no {', '.join(missing)})")
    return v


_SPECIAL = {
    "init_from": _optional(_init_from),
    "net_arch": _net_arch,
    "critic_only": _critic_only,
    "learning_rate": _learning_rate,
    "env_kwargs": "env_kwargs",  # checked once env_id is known, see _check_env_kwargs
}
SCHEMA: dict[str, Any] = _schema(TrainConfig)  # {key: check or nested schema}, from the dataclass
DEFAULTS: dict[str, Any] = TrainConfig().to_dict()
_OPTIONAL_KEYS = frozenset(f.name for f in fields(TrainConfig) if f.metadata.get("omit"))


# --- env kwargs -------------------------------------------------------------------------------------
def env_kwarg_names(env_id: str) -> list[str]:
    """Keyword arguments the env id accepts (its world's fields and its class's arguments), sorted."""
    return sorted(world.env_kwarg_names(env_id))


def _check_env_kwargs(env_id: str, kwargs: Any) -> dict[str, Any]:
    if not isinstance(kwargs, dict):
        raise _fail("env_kwargs", "a mapping of keyword arguments", kwargs)
    allowed = [n for n in env_kwarg_names(env_id) if n not in FORBIDDEN_ENV_KWARGS]
    for k in kwargs:
        if k not in allowed:
            raise ConfigError(f"config key 'env_kwargs.{k}' is unknown for {env_id}; allowed: {allowed}")
    # The env validates its own arguments; build it once so a bad value fails here, naming its key.
    import gymnasium as gym

    try:
        env = gym.make(env_id, **kwargs)
    except (ValueError, TypeError) as e:
        raise ConfigError(f"config key 'env_kwargs': {e}") from None
    except ImportError as e:
        raise ConfigError(
            f"config key 'env_kwargs.base_policy': the base controller is not available ({e})"
        ) from None
    env.close()
    return dict(kwargs)


# --- merging, overrides, validation -----------------------------------------------------------------
def merge(base: dict[str, Any], over: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    out = copy.deepcopy(base)
    for k, v in over.items():
        if not isinstance(k, str):
            raise ConfigError(f"config key {prefix}{k!r} must be a string")
        if isinstance(v, dict) and isinstance(out.get(k), dict) and k not in ("env_kwargs", "net_arch"):
            out[k] = merge(out[k], v, prefix=f"{prefix}{k}.")
        else:
            out[k] = copy.deepcopy(v)
    return out


def _validate_section(schema: Mapping[str, Any], cfg: Any, prefix: str) -> dict[str, Any]:
    if not isinstance(cfg, dict):
        raise _fail(prefix.rstrip(".") or "config", "a mapping", cfg)
    out: dict[str, Any] = {}
    for k, v in cfg.items():
        key = f"{prefix}{k}"
        if k not in schema:
            raise ConfigError(f"config key '{key}' is unknown; allowed here: {sorted(schema)}")
        spec = schema[k]
        if spec == "env_kwargs":
            out[k] = v  # checked once env_id is known
        elif spec == "critic_only":
            out[k] = _critic_only(key, v)
        elif isinstance(spec, dict):
            out[k] = _validate_section(spec, v, prefix=f"{key}.")
        else:
            out[k] = spec(key, v)
    return out


def validate(cfg: Mapping[str, Any]) -> dict[str, Any]:
    """Check every key and type of a full config (defaults merged in); return it normalised."""
    out = _validate_section(SCHEMA, dict(cfg), prefix="")
    for k in SCHEMA:
        if k not in out and k not in _OPTIONAL_KEYS:
            raise ConfigError(f"config key '{k}' is missing")
    out["env_kwargs"] = _check_env_kwargs(out["env_id"], out["env_kwargs"])
    hp, n_envs = out["hyperparameters"], out["n_envs"]
    rollout = hp["n_steps"] * n_envs
    if hp["batch_size"] > rollout:
        raise ConfigError(
            f"config key 'hyperparameters.batch_size': {hp['batch_size']} is larger than the rollout "
            f"n_steps * n_envs = {rollout}"
        )
    cur = out["curriculum"]
    for a, b in (("slope_start_deg", "slope_max_deg"), ("cross_start_deg", "cross_max_deg")):
        if cur[a] > cur[b]:
            raise ConfigError(
                f"config key 'curriculum.{a}': {cur[a]} is larger than curriculum.{b} = {cur[b]}"
            )
    if cur["enabled"] and cur["mode"] == "per_env":
        loco = out["env_id"].startswith("BipedSlopeLoco")
        has_command = loco or out["env_kwargs"].get("command_speed_range")
        if out["env_id"] not in COMMAND_ENV_IDS or not has_command:
            raise ConfigError(
                "config key 'curriculum.mode': per_env needs env_id BipedSlopeLoco-v0/v1/v2, or "
                "BipedSlopeGait-v0 with env_kwargs.command_speed_range (its levels span the commanded speed)"
            )
        lo, start, top = cur["command_min_mps"], cur["command_start_mps"], cur["command_max_mps"]
        if not lo <= start <= top:
            raise ConfigError(
                "config keys 'curriculum.command_*_mps' need command_min <= command_start <= command_max, "
                f"got {lo}, {start}, {top}"
            )
        if cur["demote_ratio"] > cur["promote_ratio"]:
            raise ConfigError("config key 'curriculum.demote_ratio' must be <= curriculum.promote_ratio")
    if out["policy_kwargs"].get("critic_only") and out["env_id"] not in COMMAND_ENV_IDS:
        raise ConfigError(
            f"config key 'policy_kwargs.critic_only' needs an env_id of {list(COMMAND_ENV_IDS)}"
        )
    if out.get("init_from") is not None and out["zero_init_actor"]:
        raise ConfigError(
            "config keys 'init_from' and 'zero_init_actor' exclude each other: the actor starts from the "
            "saved model's weights; set zero_init_actor: false"
        )
    if out["device"] == "cuda":
        import torch

        if not torch.cuda.is_available():
            raise ConfigError("config key 'device': 'cuda' requested but no CUDA device is available")
    return out


def parse_override(text: str) -> tuple[list[str], Any]:
    """``a.b.c=value`` -> (["a", "b", "c"], value), the value read as YAML (numbers like 1e-4 as floats)."""
    if "=" not in text:
        raise ConfigError(f"override {text!r} must have the form dotted.key=value")
    key, raw = text.split("=", 1)
    parts = key.strip().split(".")
    if not all(re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", p) for p in parts):
        raise ConfigError(f"override {text!r}: {key!r} is not a dotted key")
    try:
        value = yaml.safe_load(raw) if raw.strip() else None
    except yaml.YAMLError as e:
        raise ConfigError(f"override {text!r}: cannot read the value: {e}") from None
    if isinstance(value, str):
        try:
            value = float(value)
        except ValueError:
            pass
    return parts, value


def apply_overrides(cfg: Mapping[str, Any], overrides: Iterable[str]) -> dict[str, Any]:
    out = copy.deepcopy(dict(cfg))
    for text in overrides:
        parts, value = parse_override(text)
        node = out
        for i, p in enumerate(parts[:-1]):
            key = ".".join(parts[: i + 1])
            if p not in node:
                raise ConfigError(f"override {text!r}: config key '{key}' is unknown")
            if not isinstance(node[p], dict):
                raise ConfigError(f"override {text!r}: config key '{key}' is not a mapping")
            node = node[p]
        node[parts[-1]] = value
    return out


def read_yaml(path: str | Path) -> dict[str, Any]:
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"config file {str(path)!r} does not exist")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as e:
        raise ConfigError(f"config file {str(path)!r} is not valid YAML: {e}") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(f"config file {str(path)!r} must hold a mapping of keys, got {_tname(data)}")
    return data


def load_config(path: str | Path | None = None, overrides: Iterable[str] = ()) -> dict[str, Any]:
    """Read ``path`` (YAML) once, merge it over the defaults, apply overrides, validate; return it."""
    raw = read_yaml(path) if path is not None else {}
    # Unknown keys are reported before merging, so a typo names the key as the user wrote it.
    if raw:
        _validate_section(SCHEMA, raw, prefix="")
    cfg = merge(DEFAULTS, raw)
    cfg = apply_overrides(cfg, overrides)
    return validate(cfg)


def dump_config(cfg: Mapping[str, Any]) -> str:
    """YAML text of a resolved config (keys in schema order)."""
    return yaml.safe_dump(dict(cfg), sort_keys=False, default_flow_style=None)
