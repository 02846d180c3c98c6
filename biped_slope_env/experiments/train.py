"""``biped-slope train``: PPO (Stable-Baselines3) on BipedSlope-v0, or as a residual on BipedSlopeResidual-v0.

    biped-slope train --config configs/ppo_residual.yaml [key=value ...] [--resume RUN] [--export DIR]

A run lives in ``runs/<name>/`` (name: env, experiment, seed and start time, or ``--run-name``):

    config.yaml       the resolved config (every key, defaults filled in)
    command.txt       one line per invocation: time, start / resume step, the command line
    meta.json         env id and kwargs (what evaluate needs to rebuild the env), steps, wall time
    checkpoints/      atomic checkpoints (see biped_slope_env.training.checkpoint), newest 3 kept
    progress.json     step count reached, rewritten at every rollout
    tb/               TensorBoard logs (reward/<term>, episode/success_rate, distance, slope, ...)
    model.zip, vecnormalize.pkl   the final model and its observation statistics

Training runs on a SubprocVecEnv of ``n_envs`` workers behind VecNormalize. For the residual, the
actor's last layer starts at zero and its log-std small (``zero_init_actor``, ``policy_kwargs.
log_std_init``), so training starts from the base controller's behaviour. ``--resume RUN`` continues
from the newest complete checkpoint with its step count, VecNormalize statistics, RNG states and
curriculum level; episodes restart there (the envs are reseeded with ``seed + step``). SB3 trains in
whole rollouts (``n_steps * n_envs`` steps), so the final step count is ``n_timesteps`` rounded up to a
rollout, and checkpoints fall on the first rollout boundary after every ``checkpoint_freq`` steps.
"""

from __future__ import annotations

import datetime as _dt
import functools
import json
import math
import os
import platform
import shutil
import sys
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from biped_slope_env.config import (
    DEFAULTS,
    ConfigError,
    apply_overrides,
    dump_config,
    load_config,
    merge,
    parse_override,
    read_yaml,
    validate,
)
from biped_slope_env.eval.report import versions
from biped_slope_env.training.checkpoint import atomic_write_bytes, atomic_write_json, latest_checkpoint
from biped_slope_env.training.saved_policy import META_FILE, MODEL_FILE, VECNORMALIZE_FILE

# Keys that may change when a run is resumed (the rest define the run and stay as they were).
RESUMABLE_KEYS = (
    "n_timesteps",
    "checkpoint_freq",
    "keep_checkpoints",
    "progress_bar",
    "torch_threads",
    "vec_env",  # how the envs run, not what they compute
)


def activation(name: str):
    import torch.nn as nn

    return {"tanh": nn.Tanh, "relu": nn.ReLU, "elu": nn.ELU, "leaky_relu": nn.LeakyReLU}[name]


def _learning_rate(value: float | str):
    if isinstance(value, str):  # "lin_3e-4": linear decay to 0 over the run (rl-zoo convention)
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

    import biped_slope_env  # noqa: F401  (registers the env ids)
    from biped_slope_env.wrappers.curriculum import CommandCurriculum, SlopeCurriculum

    env = gym.make(env_id, max_episode_steps=max_episode_steps, **env_kwargs)
    if per_env_curriculum is not None:
        env = CommandCurriculum(env, **per_env_curriculum)
    elif curriculum_ranges is not None:
        env = SlopeCurriculum(env, *curriculum_ranges)
    return RecordEpisodeStatistics(env)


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


def per_env_curriculum(cfg: dict[str, Any]) -> dict[str, Any] | None:
    """The CommandCurriculum arguments of a config (None unless ``curriculum.mode`` is per_env)."""
    cur = cfg["curriculum"]
    if not (cur["enabled"] and cur["mode"] == "per_env"):
        return None
    return {k: cur[k] for k in PER_ENV_CURRICULUM_KEYS}


def make_vec_env(cfg: dict[str, Any], curriculum_ranges=None):
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    from biped_slope_env.vector import ThreadedVecEnv, usable_cores

    fn = functools.partial(
        build_env,
        cfg["env_id"],
        cfg["env_kwargs"],
        cfg["max_episode_steps"],
        curriculum_ranges,
        per_env_curriculum(cfg),
    )
    fns = [fn] * cfg["n_envs"]
    kind = cfg["vec_env"]
    if kind == "batched":
        warnings.warn(
            "vec_env: batched (BatchedSubprocVecEnv) is retired; running vec_env: threaded, the same run",
            DeprecationWarning,
            stacklevel=2,
        )
        kind = "threaded"
    if kind == "subproc" and cfg["n_envs"] > 1:
        return SubprocVecEnv(fns, start_method="forkserver")
    if kind == "threaded" and cfg["n_envs"] > 1:
        # One process, the physics of the envs in one thread per core (the same run as subproc).
        return ThreadedVecEnv(fns, n_threads=min(cfg["n_envs"], usable_cores()))
    return DummyVecEnv(fns)


def zero_init_actor(model) -> None:
    """Zero the actor's output layer: the initial mean action is 0 (the residual starts at the base)."""
    import torch

    with torch.no_grad():
        model.policy.action_net.weight.zero_()
        model.policy.action_net.bias.zero_()


def _run_name(cfg: dict[str, Any], config_path: str | Path | None) -> str:
    experiment = Path(config_path).stem if config_path else "default"
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    return f"{cfg['env_id']}_{experiment}_s{cfg['seed']}_{stamp}"


def _find_run(resume: str | Path, runs_dir: str | Path) -> Path:
    for p in (Path(resume), Path(runs_dir) / str(resume)):
        if (p / "config.yaml").is_file():
            return p
    raise ConfigError(f"--resume {str(resume)!r}: no run folder with a config.yaml there or in {runs_dir}/")


def _machine() -> str:
    return f"{platform.system()} {platform.machine()}, {os.cpu_count()} CPU cores"


def prepare_run(
    config: str | Path | None,
    overrides: list[str],
    resume: str | Path | None,
    runs_dir: str | Path,
    run_name: str | None,
):
    """Resolve the config and the run folder; returns (cfg, run_dir, checkpoint or None)."""
    if resume is not None:
        if config is not None:
            raise ConfigError("--resume uses the run's own config.yaml: drop --config (overrides allowed)")
        run_dir = _find_run(resume, runs_dir)
        for text in overrides:
            key = ".".join(parse_override(text)[0])
            if key not in RESUMABLE_KEYS:
                raise ConfigError(
                    f"config key '{key}' cannot change on --resume (the run's config.yaml fixes it); "
                    f"allowed: {list(RESUMABLE_KEYS)}"
                )
        cfg = validate(apply_overrides(merge(DEFAULTS, read_yaml(run_dir / "config.yaml")), overrides))
        ckpt = latest_checkpoint(run_dir)
        if ckpt is None:
            raise ConfigError(
                f"run {str(run_dir)!r} has no complete checkpoint to resume from; start it again"
            )
        return cfg, run_dir, ckpt
    if config is None:
        raise ConfigError("train needs --config FILE (or --resume RUN)")
    cfg = load_config(config, overrides)
    run_dir = Path(runs_dir) / (run_name or _run_name(cfg, config))
    if run_dir.exists():
        raise ConfigError(
            f"run folder {str(run_dir)!r} exists already; pick another --run-name or --resume it"
        )
    run_dir.mkdir(parents=True)
    atomic_write_bytes(run_dir / "config.yaml", dump_config(cfg).encode())
    return cfg, run_dir, None


def _write_meta(run_dir: Path, cfg: dict[str, Any], config: str | None, **figures: Any) -> dict[str, Any]:
    meta = {
        "algo": "PPO",
        "env_id": cfg["env_id"],
        "env_kwargs": cfg["env_kwargs"],
        "max_episode_steps": cfg["max_episode_steps"],
        "config": str(config) if config is not None else None,
        "seed": cfg["seed"],
        "n_timesteps": cfg["n_timesteps"],
        "machine": _machine(),
        "versions": versions(),
        **figures,
    }
    atomic_write_json(run_dir / META_FILE, meta)
    return meta


def build_model(cfg: dict[str, Any], run_dir: Path, venv, ckpt=None):
    """PPO and VecNormalize for a run: new ones, or the checkpoint's with its RNG states restored."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    from biped_slope_env.training.checkpoint import set_rng_state

    hp = dict(cfg["hyperparameters"])
    hp["learning_rate"] = _learning_rate(hp["learning_rate"])
    tb = str(Path(run_dir) / "tb")
    if ckpt is None:
        norm = cfg["normalize"]
        venv = VecNormalize(
            venv,
            norm_obs=norm["norm_obs"],
            norm_reward=norm["norm_reward"],
            clip_obs=norm["clip_obs"],
            clip_reward=norm["clip_reward"],
            gamma=hp["gamma"],
        )
        pk = dict(cfg["policy_kwargs"])
        pk["activation_fn"] = activation(pk["activation_fn"])
        policy = cfg["policy"]
        groups = pk.pop("critic_only", [])
        if groups:  # a privileged critic: the actor does not see these observation groups
            from biped_slope_env.training.asymmetric import AsymmetricActorCriticPolicy, critic_only_indices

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
            seed=cfg["seed"],
            device=cfg["device"],
            policy_kwargs=pk,
            tensorboard_log=tb,
            verbose=0,
            **hp,
        )
        if cfg["zero_init_actor"]:
            zero_init_actor(model)
        return model, venv
    venv = VecNormalize.load(str(ckpt.vecnormalize_path), venv)
    venv.training = True
    model = PPO.load(ckpt.model_path, env=venv, device=cfg["device"], tensorboard_log=tb)
    if model.num_timesteps != ckpt.step:
        raise RuntimeError(f"checkpoint says step {ckpt.step}, its model {model.num_timesteps}")
    # Fresh episodes from here, on seeds that differ from the ones already used. PPO.load reseeded
    # the global RNGs with the run's seed; the checkpoint's states replace that.
    venv.seed(cfg["seed"] + ckpt.step)
    set_rng_state(ckpt.state["rng"])
    return model, venv


def train(
    config: str | Path | None = None,
    overrides: list[str] | tuple[str, ...] = (),
    resume: str | Path | None = None,
    runs_dir: str | Path = "runs",
    run_name: str | None = None,
    export: str | Path | None = None,
    argv: list[str] | None = None,
) -> Path:
    """Train (or resume) one PPO run; returns the run folder."""
    t0 = time.monotonic()  # wall time counts from here: config checks, env workers, training, saving
    overrides = list(overrides)
    cfg, run_dir, ckpt = prepare_run(config, overrides, resume, runs_dir, run_name)
    import torch  # after the checks, so a bad config fails fast

    from biped_slope_env.eval.report import command_line
    from biped_slope_env.training.callbacks import CheckpointEvery, CurriculumSchedule, EpisodeLogger
    from biped_slope_env.training.checkpoint import save_checkpoint

    command = command_line(argv)
    start_step = ckpt.step if ckpt is not None else 0
    prior_wall = float(ckpt.state.get("wall_s", 0.0)) if ckpt is not None else 0.0
    prior_episodes = int(ckpt.state.get("episodes", 0)) if ckpt is not None else 0
    with open(run_dir / "command.txt", "a") as f:
        what = f"resume from step {start_step}" if ckpt is not None else "start"
        f.write(f"{_dt.datetime.now().isoformat(timespec='seconds')}\t{what}\t{command}\n")
    config_name = str(config) if config is not None else None
    if ckpt is not None:
        old = json.loads((run_dir / META_FILE).read_text()) if (run_dir / META_FILE).is_file() else {}
        config_name = old.get("config", config_name)
    _write_meta(run_dir, cfg, config_name, steps=start_step, wall_s=prior_wall, command=command)

    torch.set_num_threads(cfg["torch_threads"])
    cur_cfg = cfg["curriculum"]
    per_env = per_env_curriculum(cfg) is not None
    schedule = CurriculumSchedule.from_config(cur_cfg) if cur_cfg["enabled"] and not per_env else None
    if schedule is not None and ckpt is not None:
        schedule.load_state(ckpt.state.get("curriculum", {}))
    venv = make_vec_env(cfg, schedule.ranges() if schedule is not None else None)
    try:
        model, venv = build_model(cfg, run_dir, venv, ckpt)
        hp = cfg["hyperparameters"]
        rollout = hp["n_steps"] * cfg["n_envs"]
        interval = math.ceil(cfg["checkpoint_freq"] / rollout) * rollout
        logger_cb = EpisodeLogger(cfg["success_speed"], curriculum=schedule, per_env_levels=per_env)
        if per_env and ckpt is not None:  # each env back at its level
            for i, k in enumerate(ckpt.state.get("curriculum_levels") or []):
                if i < cfg["n_envs"]:
                    venv.env_method("set_curriculum_level", k, indices=i)

        def extra_state() -> dict[str, Any]:
            return {
                "wall_s": prior_wall + time.monotonic() - t0,
                "curriculum": schedule.state() if schedule is not None else None,
                "curriculum_levels": [int(k) for k in venv.get_attr("curriculum_level")] if per_env else None,
                "checkpoint_interval": interval,
                "episodes": prior_episodes + logger_cb.n_episodes,
            }

        ckpt_cb = CheckpointEvery(run_dir, interval, cfg["keep_checkpoints"], start_step, extra_state)
        remaining = cfg["n_timesteps"] - model.num_timesteps
        print(
            f"run {run_dir}: {'resuming at' if ckpt else 'starting at'} step {model.num_timesteps} of "
            f"{cfg['n_timesteps']}, {cfg['n_envs']} envs ({cfg['vec_env']}), "
            f"checkpoint every {interval} steps",
            flush=True,
        )
        if remaining > 0:
            try:
                model.learn(
                    total_timesteps=remaining,
                    callback=[logger_cb, ckpt_cb],
                    reset_num_timesteps=ckpt is None,
                    tb_log_name="PPO",
                    progress_bar=cfg["progress_bar"],
                )
            except KeyboardInterrupt:
                last = latest_checkpoint(run_dir)
                print(
                    f"\ninterrupted; `biped-slope train --resume {run_dir}` continues from step "
                    f"{last.step if last else 0}",
                    file=sys.stderr,
                )
                raise
        wall = prior_wall + time.monotonic() - t0
        steps = int(model.num_timesteps)
        if ckpt_cb.last_step != steps:
            save_checkpoint(run_dir, model, venv, steps, extra=extra_state(), keep=cfg["keep_checkpoints"])
        final = latest_checkpoint(run_dir)
        shutil.copyfile(final.model_path, run_dir / f".{MODEL_FILE}.tmp")
        os.replace(run_dir / f".{MODEL_FILE}.tmp", run_dir / MODEL_FILE)
        shutil.copyfile(final.vecnormalize_path, run_dir / f".{VECNORMALIZE_FILE}.tmp")
        os.replace(run_dir / f".{VECNORMALIZE_FILE}.tmp", run_dir / VECNORMALIZE_FILE)
        meta = _write_meta(
            run_dir,
            cfg,
            config_name,
            steps=steps,
            wall_s=round(wall, 1),
            steps_per_s=round((steps - start_step) / max(time.monotonic() - t0, 1e-9), 1),
            command=command,
            commands=(run_dir / "command.txt").read_text().splitlines(),
            train_episodes=prior_episodes + logger_cb.n_episodes,
            train_success_rate_last_100=(
                round(float(np.mean(logger_cb.recent_success)), 3) if logger_cb.recent_success else None
            ),
        )
        print(f"done: {steps} steps, {wall:.0f} s wall in total; model in {run_dir}", flush=True)
    finally:
        venv.close()
    if export is not None:
        export_model(run_dir, export, meta)
    return run_dir


def export_model(run_dir: str | Path, out: str | Path, meta: dict[str, Any] | None = None) -> Path:
    """Copy a finished run's model, statistics, config and meta into ``out`` with a README of how."""
    run_dir, out = Path(run_dir), Path(out)
    meta = meta or json.loads((run_dir / META_FILE).read_text())
    out.mkdir(parents=True, exist_ok=True)
    for name in (MODEL_FILE, VECNORMALIZE_FILE, META_FILE, "config.yaml", "command.txt"):
        atomic_write_bytes(out / name, (run_dir / name).read_bytes())
    cmds = "\n".join(line.split("\t", 2)[-1] for line in meta.get("commands", [meta.get("command", "")]))
    readme = f"""# {out.name}

PPO policy for `{meta["env_id"]}`, trained by `biped-slope train` (this folder was written by it).

| | |
|---|---|
| config | `{meta.get("config")}` (resolved copy: `config.yaml`) |
| env | `{meta["env_id"]}`, kwargs `{json.dumps(meta["env_kwargs"])}` |
| steps | {meta.get("steps")} |
| wall time | {meta.get("wall_s")} s ({meta.get("machine")}) |
| steps per second | {meta.get("steps_per_s")} (last invocation) |
| seed | {meta.get("seed")} |
| versions | {", ".join(f"{k} {v}" for k, v in meta.get("versions", {}).items())} |

Command(s), in order (`command.txt` has the times):

```bash
{cmds}
```

Files: `model.zip` (SB3 PPO), `vecnormalize.pkl` (observation statistics, loaded by
`biped-slope evaluate --policy {out}`), `meta.json` (env id and kwargs, the figures above).
"""
    atomic_write_bytes(out / "README.md", readme.encode())
    print(f"exported to {out}")
    return out
