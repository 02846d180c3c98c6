"""One PPO run (Stable-Baselines3) in its run folder: start, checkpoints, resume, the final model, export.

A run lives in ``runs/<name>/`` (name: env, experiment, seed and start time, or ``run_name``):

    config.yaml       the resolved config (every key, defaults filled in)
    command.txt       one line per invocation: time, start / resume step, the command line
    meta.json         env id and kwargs (what evaluate needs to rebuild the env), steps, wall time
    checkpoints/      atomic checkpoints (see biped_slope_env.training.checkpoint), newest 3 kept
    progress.json     step count reached, rewritten at every rollout
    tb/               TensorBoard logs (reward/<term>, episode/success_rate, distance, slope, ...)
    model.zip, vecnormalize.pkl   the final model and its observation statistics

Training runs on a SubprocVecEnv of ``n_envs`` workers behind VecNormalize
(:mod:`biped_slope_env.training.ppo`). For the residual, the actor's last layer starts at zero and its
log-std small (``zero_init_actor``, ``policy_kwargs.log_std_init``), so training starts from the base
controller's behaviour. A resumed run continues from the newest complete checkpoint with its step
count, VecNormalize statistics, RNG states and curriculum level; episodes restart there (the envs are
reseeded with ``seed + step``). SB3 trains in whole rollouts (``n_steps * n_envs`` steps), so the final
step count is ``n_timesteps`` rounded up to a rollout, and checkpoints fall on the first rollout boundary
after every ``checkpoint_freq`` steps.
"""

from __future__ import annotations

import datetime as _dt
import json
import math
import os
import platform
import shutil
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from biped_slope_env.provenance import versions
from biped_slope_env.training.callbacks import CheckpointEvery, CurriculumSchedule, EpisodeLogger
from biped_slope_env.training.checkpoint import (
    Checkpoint,
    atomic_write_bytes,
    atomic_write_json,
    latest_checkpoint,
    save_checkpoint,
)
from biped_slope_env.training.config import (
    DEFAULTS,
    ConfigError,
    TrainConfig,
    apply_overrides,
    as_kwargs,
    dump_config,
    load_config,
    merge,
    parse_override,
    read_yaml,
    typed,
    validate,
)
from biped_slope_env.training.ppo import build_model, make_vec_env, per_env_curriculum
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


def _run_name(cfg: TrainConfig, config_path: str | Path | None) -> str:
    experiment = Path(config_path).stem if config_path else "default"
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    return f"{cfg.env_id}_{experiment}_s{cfg.seed}_{stamp}"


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
) -> tuple[dict[str, Any], Path, Checkpoint | None]:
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
    run_dir = Path(runs_dir) / (run_name or _run_name(typed(cfg), config))
    if run_dir.exists():
        raise ConfigError(
            f"run folder {str(run_dir)!r} exists already; pick another --run-name or --resume it"
        )
    run_dir.mkdir(parents=True)
    atomic_write_bytes(run_dir / "config.yaml", dump_config(cfg).encode())
    return cfg, run_dir, None


def _write_meta(run_dir: Path, cfg: TrainConfig, config: str | None, **figures: Any) -> dict[str, Any]:
    meta = {
        "algo": "PPO",
        "env_id": cfg.env_id,
        "env_kwargs": cfg.env_kwargs,
        "max_episode_steps": cfg.max_episode_steps,
        "config": str(config) if config is not None else None,
        "seed": cfg.seed,
        "n_timesteps": cfg.n_timesteps,
        "machine": _machine(),
        "versions": versions(),
        **figures,
    }
    if cfg.init_from is not None:  # a fine-tune: the saved model it started from
        meta["init_from"] = cfg.init_from
    atomic_write_json(run_dir / META_FILE, meta)
    return meta


def _record_start(run_dir: Path, config: str | Path | None, ckpt: Any, command: str) -> str | None:
    """Appends the start (or the resume) to the run's ``command.txt``; returns the config's name (on a
    resume: the one the run started with)."""
    with open(run_dir / "command.txt", "a") as f:
        what = f"resume from step {ckpt.step}" if ckpt is not None else "start"
        f.write(f"{_dt.datetime.now().isoformat(timespec='seconds')}\t{what}\t{command}\n")
    config_name = str(config) if config is not None else None
    if ckpt is not None:
        old = json.loads((run_dir / META_FILE).read_text()) if (run_dir / META_FILE).is_file() else {}
        config_name = old.get("config", config_name)
    return config_name


def _learn(model: Any, steps: int, callbacks: list, fresh: bool, progress_bar: bool, run_dir: Path) -> None:
    """``model.learn`` for ``steps`` more steps; on Ctrl-C says how to resume, then re-raises."""
    try:
        model.learn(
            total_timesteps=steps,
            callback=callbacks,
            reset_num_timesteps=fresh,
            tb_log_name="PPO",
            progress_bar=progress_bar,
        )
    except KeyboardInterrupt:
        last = latest_checkpoint(run_dir)
        print(
            f"\ninterrupted; `biped-slope train --resume {run_dir}` continues from step "
            f"{last.step if last else 0}",
            file=sys.stderr,
        )
        raise


def _publish_final(run_dir: Path) -> None:
    """The newest checkpoint's model and VecNormalize statistics as the run's final files (each written
    to a temporary name, then renamed: a reader never sees half a file)."""
    final = latest_checkpoint(run_dir)
    for src, name in ((final.model_path, MODEL_FILE), (final.vecnormalize_path, VECNORMALIZE_FILE)):
        shutil.copyfile(src, run_dir / f".{name}.tmp")
        os.replace(run_dir / f".{name}.tmp", run_dir / name)


def train_ppo(
    config: str | Path | None = None,
    overrides: list[str] | tuple[str, ...] = (),
    resume: str | Path | None = None,
    runs_dir: str | Path = "runs",
    run_name: str | None = None,
    command: str = "",
) -> tuple[Path, dict[str, Any]]:
    """Train one PPO run to ``n_timesteps``, or resume one; returns its folder and final ``meta.json``.

    Args:
        config: YAML config, e.g. configs/ppo_residual.yaml (not with ``resume``).
        overrides: dotted config overrides, ``key=value`` (on ``resume`` only :data:`RESUMABLE_KEYS`).
        resume: run folder (or name under ``runs_dir``) to continue from its newest complete checkpoint.
        runs_dir: parent folder of the run folders.
        run_name: run folder name (default: env, config, seed, time).
        command: the command line, recorded in ``command.txt`` and ``meta.json``.
    """
    t0 = time.monotonic()  # wall time counts from here: config checks, env workers, training, saving
    resolved, run_dir, ckpt = prepare_run(config, list(overrides), resume, runs_dir, run_name)
    cfg = typed(resolved)
    import torch  # after the checks, so a bad config fails fast

    start_step = ckpt.step if ckpt is not None else 0
    prior_wall = float(ckpt.state.get("wall_s", 0.0)) if ckpt is not None else 0.0
    prior_episodes = int(ckpt.state.get("episodes", 0)) if ckpt is not None else 0
    config_name = _record_start(run_dir, config, ckpt, command)
    _write_meta(run_dir, cfg, config_name, steps=start_step, wall_s=prior_wall, command=command)

    torch.set_num_threads(cfg.torch_threads)
    per_env = per_env_curriculum(cfg) is not None
    use_schedule = cfg.curriculum.enabled and not per_env
    schedule = CurriculumSchedule.from_config(as_kwargs(cfg.curriculum)) if use_schedule else None
    if schedule is not None and ckpt is not None:
        schedule.load_state(ckpt.state.get("curriculum", {}))
    venv = make_vec_env(cfg, schedule.ranges() if schedule is not None else None)
    try:
        model, venv = build_model(cfg, run_dir, venv, ckpt)
        rollout = cfg.hyperparameters.n_steps * cfg.n_envs
        interval = math.ceil(cfg.checkpoint_freq / rollout) * rollout
        logger_cb = EpisodeLogger(cfg.success_speed, curriculum=schedule, per_env_levels=per_env)
        if per_env and ckpt is not None:  # each env back at its level
            for i, k in enumerate(ckpt.state.get("curriculum_levels") or []):
                if i < cfg.n_envs:
                    venv.env_method("set_curriculum_level", k, indices=i)

        def extra_state() -> dict[str, Any]:
            return {
                "wall_s": prior_wall + time.monotonic() - t0,
                "curriculum": schedule.state() if schedule is not None else None,
                "curriculum_levels": [int(k) for k in venv.get_attr("curriculum_level")] if per_env else None,
                "checkpoint_interval": interval,
                "episodes": prior_episodes + logger_cb.n_episodes,
            }

        ckpt_cb = CheckpointEvery(run_dir, interval, cfg.keep_checkpoints, start_step, extra_state)
        remaining = cfg.n_timesteps - model.num_timesteps
        print(
            f"run {run_dir}: {'resuming at' if ckpt else 'starting at'} step {model.num_timesteps} of "
            f"{cfg.n_timesteps}, {cfg.n_envs} envs ({cfg.vec_env}), "
            f"checkpoint every {interval} steps",
            flush=True,
        )
        if remaining > 0:
            _learn(model, remaining, [logger_cb, ckpt_cb], ckpt is None, cfg.progress_bar, run_dir)
        wall = prior_wall + time.monotonic() - t0
        steps = int(model.num_timesteps)
        if ckpt_cb.last_step != steps:
            save_checkpoint(run_dir, model, venv, steps, extra=extra_state(), keep=cfg.keep_checkpoints)
        _publish_final(run_dir)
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
    return run_dir, meta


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
