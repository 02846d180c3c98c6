"""Training configuration: rl-baselines3-zoo style YAML, loaded once, validated, overridden, resolved.

A config names the env (``env_id``, ``env_kwargs``), the PPO policy and hyperparameters, the budget and
seeds, the checkpointing and an optional slope curriculum. :func:`load_config` reads the YAML, merges it
over :data:`DEFAULTS`, applies ``dotted.key=value`` overrides and validates every key and type: an
unknown key or a wrong type raises ``ConfigError`` (a ``ValueError``) whose message names the key. The
resolved config (every key, defaults filled in) is what the training run writes into its folder.

YAML note: PyYAML reads ``1e6`` (no dot) as a string; write ``!!float 1e6`` or ``1000000`` (numbers in
overrides on the command line, such as ``n_timesteps=2e5``, are parsed as numbers).
"""

from __future__ import annotations

import copy
import inspect
import math
import re
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any

import yaml

from biped_slope_env.errors import UsageError

ENV_IDS = ("BipedSlope-v0", "BipedSlopeResidual-v0", "BipedSlopeGait-v0")
ACTIVATIONS = ("tanh", "relu", "elu", "leaky_relu")
# How the training envs run (biped_slope_env.training.ppo.make_vec_env): "threaded" (one process,
# physics in threads: biped_slope_env.vector), "subproc" (SB3 SubprocVecEnv), "dummy" (one thread);
# "batched" (the retired BatchedSubprocVecEnv) still loads, as "threaded", for one release.
VEC_ENVS = ("threaded", "subproc", "dummy", "batched")
RESIDUAL_ONLY_KWARGS = ("residual_scale", "base_policy")
GAIT_ONLY_KWARGS = (
    "residual_scale",
    "rate_max",
    "hip_residual_scale",
    "modulation_filter_hz",
    "command_speed_range",
    "tracking_reward_weight",
    "tracking_sigma",
    "tracking_tau_s",
    "termination_penalty",
    "overload_cost_weight",
    "observe_temperature",
    "housing_temp_range_c",
)
# Observation groups a privileged critic may see alone (policy_kwargs.critic_only; BipedSlopeGait-v0's
# observation_groups()).
CRITIC_ONLY_GROUPS = ("slope", "randomization", "temperature")
CURRICULUM_MODES = ("global", "per_env")
# Env kwargs that make no sense in a training config (rendering of the workers).
FORBIDDEN_ENV_KWARGS = ("render_mode", "width", "height", "camera_name", "camera_id", "default_camera_config")


class ConfigError(UsageError):
    """A config key is unknown, missing or has a wrong type or value; the message names the key."""


# --- defaults ---------------------------------------------------------------------------------------
DEFAULTS: dict[str, Any] = {
    "env_id": "BipedSlopeResidual-v0",
    "env_kwargs": {},
    "max_episode_steps": None,  # None: the registration's (2000 steps = 20 s)
    "policy": "MlpPolicy",
    "policy_kwargs": {
        "net_arch": {"pi": [64, 64], "vf": [64, 64]},
        "activation_fn": "tanh",
        "log_std_init": 0.0,
        "ortho_init": True,
        # optional "critic_only": observation groups only the critic sees (training.asymmetric)
    },
    "zero_init_actor": False,  # zero the actor's last layer, so the initial mean action is 0
    "hyperparameters": {
        "learning_rate": 3.0e-4,
        "n_steps": 2048,
        "batch_size": 256,
        "n_epochs": 10,
        "gamma": 0.99,
        "gae_lambda": 0.95,
        "clip_range": 0.2,
        "normalize_advantage": True,
        "ent_coef": 0.0,
        "vf_coef": 0.5,
        "max_grad_norm": 0.5,
        "target_kl": None,
    },
    "normalize": {"norm_obs": True, "norm_reward": True, "clip_obs": 10.0, "clip_reward": 10.0},
    "n_envs": 2,
    "vec_env": "threaded",
    "n_timesteps": 1_000_000,
    "seed": 0,
    "checkpoint_freq": 100_000,
    "keep_checkpoints": 3,
    "device": "cpu",
    "torch_threads": 1,
    "progress_bar": True,
    "success_speed": 0.01,  # [m/s]: a training episode succeeds with no fall and >= this mean speed
    "curriculum": {
        "enabled": False,
        # "global": one level for all envs, up on the training success rate (CurriculumSchedule);
        # "per_env": each env its own level over slope, cross slope and command, up or down on its own
        # episodes (wrappers.CommandCurriculum; needs BipedSlopeGait-v0 with a command_speed_range).
        "mode": "global",
        "slope_start_deg": 5.0,
        "slope_max_deg": 15.0,
        "cross_start_deg": 0.0,
        "cross_max_deg": 10.0,
        "levels": 4,
        "success_threshold": 0.8,
        "window": 40,
        "command_min_mps": 0.02,
        "command_start_mps": 0.035,
        "command_max_mps": 0.08,
        "promote_ratio": 0.8,
        "demote_ratio": 0.5,
        "random_share": 0.2,
    },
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


def _str(key: str, v: Any) -> str:
    if not isinstance(v, str) or not v:
        raise _fail(key, "a non-empty string", v)
    return v


SCHEMA: dict[str, Any] = {
    "env_id": _choice(*ENV_IDS),
    "env_kwargs": "env_kwargs",  # checked against the env's signature, see _check_env_kwargs
    "max_episode_steps": _optional(_int(1)),
    "policy": _choice("MlpPolicy"),
    "policy_kwargs": {
        "net_arch": _net_arch,
        "activation_fn": _choice(*ACTIVATIONS),
        "log_std_init": _float(-20.0, 5.0),
        "ortho_init": _bool,
        "share_features_extractor": _bool,
        "critic_only": "critic_only",  # group names, see _critic_only
    },
    "zero_init_actor": _bool,
    "hyperparameters": {
        "learning_rate": _learning_rate,
        "n_steps": _int(2),
        "batch_size": _int(2),
        "n_epochs": _int(1),
        "gamma": _float(0.0, 1.0, lo_open=True),
        "gae_lambda": _float(0.0, 1.0),
        "clip_range": _float(0.0, lo_open=True),
        "clip_range_vf": _optional(_float(0.0, lo_open=True)),
        "normalize_advantage": _bool,
        "ent_coef": _float(0.0),
        "vf_coef": _float(0.0),
        "max_grad_norm": _float(0.0, lo_open=True),
        "target_kl": _optional(_float(0.0, lo_open=True)),
        "use_sde": _bool,
        "sde_sample_freq": _int(-1),
    },
    "normalize": {
        "norm_obs": _bool,
        "norm_reward": _bool,
        "clip_obs": _float(0.0, lo_open=True),
        "clip_reward": _float(0.0, lo_open=True),
    },
    "n_envs": _int(1),
    "vec_env": _choice(*VEC_ENVS),
    "n_timesteps": _int(1),
    "seed": _int(0),
    "checkpoint_freq": _int(1),
    "keep_checkpoints": _int(1),
    "device": _choice("cpu", "cuda", "auto"),
    "torch_threads": _int(1),
    "progress_bar": _bool,
    "success_speed": _float(0.0, lo_open=True),
    "curriculum": {
        "enabled": _bool,
        "slope_start_deg": _float(0.0, 30.0),
        "slope_max_deg": _float(0.0, 30.0),
        "cross_start_deg": _float(0.0, 30.0),
        "cross_max_deg": _float(0.0, 30.0),
        "levels": _int(1),
        "success_threshold": _float(0.0, 1.0, lo_open=True),
        "window": _int(1),
        "mode": _choice(*CURRICULUM_MODES),
        "command_min_mps": _float(0.0, 0.5),
        "command_start_mps": _float(0.0, 0.5),
        "command_max_mps": _float(0.0, 0.5),
        "promote_ratio": _float(0.0),
        "demote_ratio": _float(0.0),
        "random_share": _float(0.0, 1.0),
    },
}


def _critic_only(key: str, v: Any) -> list[str]:
    if not isinstance(v, list) or any(x not in CRITIC_ONLY_GROUPS for x in v):
        raise _fail(key, f"a list of observation groups out of {list(CRITIC_ONLY_GROUPS)}", v)
    return list(v)


# --- env kwargs -------------------------------------------------------------------------------------
def env_kwarg_names(env_id: str) -> tuple[str, ...]:
    """Keyword arguments the env id accepts (BipedSlope-v0's, plus the residual ones)."""
    from biped_slope_env.envs import BipedSlopeEnv

    names = tuple(p for p in inspect.signature(BipedSlopeEnv.__init__).parameters if p != "self")
    if env_id == "BipedSlopeResidual-v0":
        names += RESIDUAL_ONLY_KWARGS
    elif env_id == "BipedSlopeGait-v0":
        names += GAIT_ONLY_KWARGS
    return names


def _check_env_kwargs(env_id: str, kwargs: Any) -> dict[str, Any]:
    if not isinstance(kwargs, dict):
        raise _fail("env_kwargs", "a mapping of keyword arguments", kwargs)
    allowed = [n for n in env_kwarg_names(env_id) if n not in FORBIDDEN_ENV_KWARGS]
    for k in kwargs:
        if k not in allowed:
            raise ConfigError(f"config key 'env_kwargs.{k}' is unknown for {env_id}; allowed: {allowed}")
    # The env validates its own arguments; build it once so a bad value fails here, naming its key.
    import gymnasium as gym

    import biped_slope_env  # noqa: F401  (registers the env ids)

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
        if k not in out:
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
        if out["env_id"] != "BipedSlopeGait-v0" or out["env_kwargs"].get("command_speed_range") is None:
            raise ConfigError(
                "config key 'curriculum.mode': per_env needs env_id BipedSlopeGait-v0 with "
                "env_kwargs.command_speed_range (its levels span the commanded speed)"
            )
        lo, start, top = cur["command_min_mps"], cur["command_start_mps"], cur["command_max_mps"]
        if not lo <= start <= top:
            raise ConfigError(
                "config keys 'curriculum.command_*_mps' need command_min <= command_start <= command_max, "
                f"got {lo}, {start}, {top}"
            )
        if cur["demote_ratio"] > cur["promote_ratio"]:
            raise ConfigError("config key 'curriculum.demote_ratio' must be <= curriculum.promote_ratio")
    if out["policy_kwargs"].get("critic_only") and out["env_id"] != "BipedSlopeGait-v0":
        raise ConfigError("config key 'policy_kwargs.critic_only' needs env_id BipedSlopeGait-v0")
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
