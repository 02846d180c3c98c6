"""The PPO building blocks of a run: the training env, the vector env, the model and its VecNormalize.

:func:`build_env` runs inside every env worker, so this module imports SB3 and torch only in the
functions that need them (a worker builds its env without loading torch).
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Any

from biped_slope_env.training.asymmetric import AsymmetricActorCriticPolicy, critic_only_indices
from biped_slope_env.training.checkpoint import set_rng_state
from biped_slope_env.training.config import ConfigError, TrainConfig, as_kwargs, typed
from biped_slope_env.vector.engine import ThreadedVecEnv, bare_env, usable_cores
from biped_slope_env.wrappers.curriculum import CommandCurriculum, CommandRows, SlopeCurriculum, SlopeRows

PER_ENV_CURRICULUM_KEYS = (
    "levels",
    "slope_start_deg",
    "slope_max_deg",
    "cross_start_deg",
    "cross_max_deg",
    "command_min_mps",
    "command_start_mps",
    "command_max_mps",
    "promote_ratio",
    "demote_ratio",
    "random_share",
)


def activation(name: str):
    """The torch activation class of a config's ``policy_kwargs.activation_fn`` name."""
    import torch.nn as nn

    return {"tanh": nn.Tanh, "relu": nn.ReLU, "elu": nn.ELU, "leaky_relu": nn.LeakyReLU}[name]


def learning_rate(value: float | str):
    """A config's learning rate: a number, or ``"lin_<lr0>"`` for a linear decay to 0 over the run
    (the rl-zoo convention), as SB3's schedule of the remaining progress."""
    if isinstance(value, str):
        lr0 = float(value.removeprefix("lin_"))
        return lambda progress_remaining: lr0 * progress_remaining
    return value


def build_env(
    env_id: str,
    env_kwargs: dict[str, Any],
    max_episode_steps: int | None,
    curriculum_ranges: tuple[tuple[float, float], tuple[float, float]] | None,
    per_env_curriculum: dict[str, Any] | None = None,
):
    """One training env: gym.make(env_id) [+ SlopeCurriculum or CommandCurriculum] + episode
    statistics (inside a worker). ``per_env_curriculum``: the CommandCurriculum's arguments.

    Gymnasium's RecordEpisodeStatistics writes ``info["episode"] = {"r", "l", "t"}`` as SB3's Monitor
    does (SB3 reads it for ``rollout/ep_rew_mean``), without importing torch into every worker.
    """
    import gymnasium as gym
    from gymnasium.wrappers import RecordEpisodeStatistics

    env = gym.make(env_id, max_episode_steps=max_episode_steps, **env_kwargs)
    if per_env_curriculum is not None:
        env = CommandCurriculum(env, **per_env_curriculum)
    elif curriculum_ranges is not None:
        env = SlopeCurriculum(env, *curriculum_ranges)
    return RecordEpisodeStatistics(env)


def per_env_curriculum(cfg: TrainConfig | dict[str, Any]) -> dict[str, Any] | None:
    """The CommandCurriculum arguments of a config (None unless ``curriculum.mode`` is per_env)."""
    cur = typed(cfg).curriculum
    if not (cur.enabled and cur.mode == "per_env"):
        return None
    return {k: getattr(cur, k) for k in PER_ENV_CURRICULUM_KEYS}


def row_curriculum(cfg: TrainConfig | dict[str, Any], n: int, curriculum_ranges=None):
    """A config's curriculum over ``n`` envs' rows (``CommandRows`` per env, ``SlopeRows`` on the global
    schedule's ``curriculum_ranges``), or None: the vector env's form of :func:`build_env`'s wrapper."""
    per_env = per_env_curriculum(cfg)
    if per_env is not None:
        return CommandRows(n, **per_env)
    return SlopeRows(n, *curriculum_ranges) if curriculum_ranges is not None else None


def make_vec_env(cfg: TrainConfig | dict[str, Any], curriculum_ranges=None):
    """The ``n_envs`` training envs of a config on its ``vec_env`` (threaded, subproc or dummy).

    Threaded: one process, the physics of the envs in one thread per core; its envs have no wrapper, and
    the vector env keeps the time limit, the curriculum and the episode statistics over the rows
    (``ThreadedVecEnv``'s books): the same run as the other two, whose every env is :func:`build_env`'s
    (``tests/training/test_train.py``)."""
    import gymnasium as gym
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    cfg = typed(cfg)
    n = cfg.n_envs
    if cfg.vec_env == "threaded" and n > 1:
        limit = cfg.max_episode_steps or gym.spec(cfg.env_id).max_episode_steps
        return ThreadedVecEnv(
            [functools.partial(bare_env, cfg.env_id, cfg.env_kwargs)] * n,
            n_threads=min(n, usable_cores()),
            max_episode_steps=limit,
            curriculum=row_curriculum(cfg, n, curriculum_ranges),
            episode_statistics=True,
        )
    steps, per_env = cfg.max_episode_steps, per_env_curriculum(cfg)
    fns = [functools.partial(build_env, cfg.env_id, cfg.env_kwargs, steps, curriculum_ranges, per_env)] * n
    if cfg.vec_env == "subproc" and n > 1:
        return SubprocVecEnv(fns, start_method="forkserver")
    return DummyVecEnv(fns)


def zero_init_actor(model) -> None:
    """Zero the actor's output layer: the initial mean action is 0 (the residual starts at the base)."""
    import torch

    with torch.no_grad():
        model.policy.action_net.weight.zero_()
        model.policy.action_net.bias.zero_()


def widened_actor(saved: dict, new: dict) -> dict:
    """The saved policy's parameters for a new policy whose action has more entries (appended, e.g. the
    clock's rate of ``BipedSlopeLoco-v0(clock_modulation=m)``): the actor's output rows and log-stds of
    the saved entries as saved, the new entries' rows zero (their mean action 0, so the new run starts
    as the saved policy acts) and their log-std the new policy's initial one. Any other difference of
    shape is left for ``load_state_dict`` to report."""
    out = dict(saved)
    for k in ("action_net.weight", "action_net.bias", "log_std"):
        a, b = saved.get(k), new.get(k)
        if a is None or b is None or a.shape == b.shape:
            continue
        if a.shape[0] >= b.shape[0] or a.shape[1:] != b.shape[1:]:
            return saved
        w = b.clone() if k == "log_std" else b.new_zeros(b.shape)
        w[: a.shape[0]] = a
        out[k] = w
    return out


def init_from(model, venv, folder: Path) -> None:
    """Start a new run from a saved model: its policy weights (actor, critic, log-std) and its
    VecNormalize statistics; the optimizer, the step count and the RNGs stay the new run's. An action
    with entries appended to the saved one's starts them at a zero mean (:func:`widened_actor`).
    ConfigError if the saved policy's parameters or observation shape differ from this run's otherwise."""
    import pickle

    from stable_baselines3 import PPO

    key = "config key 'init_from'"
    saved = PPO.load(folder / "model.zip", device="cpu")
    try:
        model.policy.load_state_dict(widened_actor(saved.policy.state_dict(), model.policy.state_dict()))
    except RuntimeError as e:
        first = str(e).strip().splitlines()[-1].strip()
        raise ConfigError(
            f"{key}: {str(folder)!r} has another policy shape than this config ({first})"
        ) from None
    with open(folder / "vecnormalize.pkl", "rb") as f:
        stats = pickle.load(f)
    if stats.obs_rms.mean.shape != venv.obs_rms.mean.shape:
        raise ConfigError(
            f"{key}: {str(folder)!r} has observations of shape {stats.obs_rms.mean.shape}, "
            f"this config's env {venv.obs_rms.mean.shape}"
        )
    venv.obs_rms = stats.obs_rms.copy()
    venv.ret_rms = stats.ret_rms.copy()


def build_model(cfg: TrainConfig | dict[str, Any], run_dir: Path, venv, ckpt=None):
    """PPO and VecNormalize for a run: new ones, or the checkpoint's with its RNG states restored."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    cfg = typed(cfg)
    hp = as_kwargs(cfg.hyperparameters)
    hp["learning_rate"] = learning_rate(hp["learning_rate"])
    tb = str(Path(run_dir) / "tb")
    if ckpt is None:
        venv = VecNormalize(venv, gamma=cfg.hyperparameters.gamma, **as_kwargs(cfg.normalize))
        pk = as_kwargs(cfg.policy_kwargs)
        pk["activation_fn"] = activation(pk["activation_fn"])
        policy = cfg.policy
        groups = pk.pop("critic_only", [])
        if groups:  # a privileged critic: the actor does not see these observation groups
            try:
                pk["critic_only"] = critic_only_indices(
                    venv.env_method("observation_groups", indices=0)[0], groups
                )
            except ValueError as e:
                raise ConfigError(f"config key 'policy_kwargs.critic_only': {e}") from None
            pk.pop("share_features_extractor", None)
            policy = AsymmetricActorCriticPolicy
        model = PPO(
            policy,
            venv,
            seed=cfg.seed,
            device=cfg.device,
            policy_kwargs=pk,
            tensorboard_log=tb,
            verbose=0,
            **hp,
        )
        if cfg.zero_init_actor:
            zero_init_actor(model)
        if cfg.init_from is not None:
            init_from(model, venv, Path(cfg.init_from))
        return model, venv
    venv = VecNormalize.load(str(ckpt.vecnormalize_path), venv)
    venv.training = True
    model = PPO.load(ckpt.model_path, env=venv, device=cfg.device, tensorboard_log=tb)
    if model.num_timesteps != ckpt.step:
        raise RuntimeError(f"checkpoint says step {ckpt.step}, its model {model.num_timesteps}")
    # Fresh episodes from here, on seeds that differ from the ones already used. PPO.load reseeded
    # the global RNGs with the run's seed; the checkpoint's states replace that.
    venv.seed(cfg.seed + ckpt.step)
    set_rng_state(ckpt.state["rng"])
    return model, venv
