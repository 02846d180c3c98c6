"""``biped-slope bench-speed``: how close env.step comes to the raw MuJoCo limit, side by side.

    biped-slope bench-speed [--json FILE] [--md FILE] [--seconds S] [--config YAML]
                            [--ppo-override KEY=VALUE ...] [--ppo-rollouts N] [--start-method M]

One run measures, on this machine and in this process:

- **Control loops** (``loops``): ``env.step`` at the default 100 Hz control rate with a zero action, under
  the joint hold (standing), with ``CoPWalkingPolicy`` in the loop (walking), and through the residual
  wrapper with an SB3 policy's forward pass; Gymnasium's ``Walker2d-v5`` (frame skip 4, zero action)
  the same way, as the peer. Each loop runs naturally (reset on a fall, resets not timed) in blocks of
  ``BLOCK`` control steps; every visited MjData state (``mjSTATE_INTEGRATION`` without the control,
  plus the control the step applied) is recorded, and right after each block the same states are
  replayed with bare ``mj_step(frame_skip)`` on a second MjData of the same model: the raw limit of
  exactly those states. Per block, ``fraction = raw / loop`` and ``overhead = loop - raw`` (us per
  control step); the figures are medians over the blocks, so the load of a shared machine hits both
  sides of a ratio alike. ``loop`` is the controller (or SB3 forward pass) plus ``env.step`` of the
  ``gym.make`` env (with Gymnasium's wrappers, as a user runs it); the controller's cost is also
  given alone. The walking loop runs a second time on ``terrain="ramps"`` (segments of
  ``RAMPS_KWARGS``): ``terrain_cost`` is its loop and raw time per control step over the plane's.
  ``cpu_fraction_of_raw`` and ``cpu_overhead_us`` are the same from the thread's CPU
  time per block: on a machine whose cores other jobs keep busy, wall-clock blocks include time spent
  descheduled, CPU time does not.
- **Vector env** (``vector``): env steps/s of ``BipedSlopeVecEnv`` (``VECTOR_ENVS`` envs in one
  process, the physics in one thread per usable core) against the physical limit, ``cores x raw
  single-thread control steps/s`` (``mj_step(nstep=frame_skip)``). The raw rate is measured in the same
  run, after each timed block, on copies of the envs' states at the end of the block (each stepped
  ``RAW_STEPS`` control steps on one thread with its last control), so the load of a shared machine hits
  both sides alike. Cases: zero action; the CoP gait in the loop (``BipedSlopeResidual-v0`` at zero
  residual: the gait runs in each env's step, in the env's thread, bit for bit the gait on
  ``BipedSlope-v0``); the CoP gait as one batched ``CoPWalkingPolicy.predict`` on all the observations
  in the calling thread; zero action on one thread (the thread scaling).
- **Batched controller** (``cop_predict``): us per ``CoPWalkingPolicy.predict`` call on ``n`` rows of
  walking observations, vectorised over the rows against one ``WalkingGait`` per row.
- **Workers** (``workers``): total env steps/s of SB3's ``SubprocVecEnv`` and Gymnasium's
  ``AsyncVectorEnv`` with 1 and 2 worker processes (one env each, zero actions, autoreset), and the
  ratios.
- **PPO** (``ppo``, ``ppo_walker2d``): env steps/s of ``model.learn`` for the residual config
  (``configs/ppo_residual.yaml``, built by ``biped-slope train``'s own functions, on its ``vec_env``)
  over ``PPO_ROLLOUTS`` rollouts, with the time split into collection and update; and the same PPO (the
  same config and hyperparameters, built the same way) on Gymnasium's ``Walker2d-v5`` in SB3's
  ``DummyVecEnv``, as the peer.
- **Memory** (``memory``): RSS growth per env created in this process, and the peak RSS of each
  worker process.

Parts whose code is not importable (the walking controller, the residual wrapper, SB3's PPO config)
are reported as ``"not available: <why>"`` rather than failing the run; without CoPWalkingPolicy the
residual runs on the ``hold`` base, and the result says so.
"""

from __future__ import annotations

import functools
import json
import math
import os
import platform
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from biped_slope_env.eval.report import versions

WORKER_KINDS = ("subproc", "async")
VECTOR_ENVS = 16  # envs of the BipedSlopeVecEnv measured
RAW_STEPS = 5  # control steps of bare mj_step per env copy after each vector block (the raw rate)
BLOCK = 50  # control steps per timed block (each followed by the raw replay of its states)
MIN_BLOCKS = 3  # timed blocks per loop at the least (after one untimed warm-up block)
PPO_ROLLOUTS = 2
START_METHODS = ("fork", "forkserver", "spawn")
DEFAULT_CONFIG = "configs/ppo_residual.yaml"
SEED = 0
RAMPS_KWARGS = {"terrain": "ramps", "slope_range_deg": (-10.0, 10.0)}
TARGETS = {
    "fraction_in_physics_with_cop_walking": 0.85,
    "overhead_above_walker2d_us": 15.0,
    "worker_scaling_2_over_1": 1.7,
    "ppo_env_steps_per_s": 3000.0,
    "vector_zero_action_fraction_of_limit": 0.75,
    "vector_cop_gait_fraction_of_limit": 0.6,
    "ppo_residual_over_walker2d": 1.2,
}


def _not_available(exc: BaseException | str) -> str:
    why = exc if isinstance(exc, str) else f"{type(exc).__name__}: {exc}"
    return f"not available: {why}"


# --- memory ---------------------------------------------------------------------------------------
def _rss_mb(pid: int | str = "self") -> dict[str, float]:
    """Current (VmRSS) and peak (VmHWM) resident memory of a process [MB], from /proc."""
    out = {}
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                key, _, value = line.partition(":")
                if key in ("VmRSS", "VmHWM"):
                    out["rss_mb" if key == "VmRSS" else "peak_rss_mb"] = int(value.split()[0]) / 1024
    except OSError:
        pass
    if "rss_mb" not in out and pid == "self":  # no /proc: the peak is all getrusage knows
        import resource

        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        out = {"rss_mb": peak, "peak_rss_mb": peak}
    return out


# --- control loops ---------------------------------------------------------------------------------
def measure_loop(
    env,
    act: Callable[[np.ndarray, bool], np.ndarray],
    seconds: float,
    block: int = BLOCK,
    min_blocks: int = MIN_BLOCKS,
    seed: int = SEED,
) -> dict[str, Any]:
    """Time ``act(obs, episode_start)`` + ``env.step`` against bare mj_step on the same states.

    Runs untimed warm-up block, then blocks of ``block`` control steps until ``seconds`` have passed
    (at least ``min_blocks``); after each block replays its states with ``mj_step(frame_skip)`` on a
    second MjData. Returns medians over the blocks (times in us per control step).
    """
    import mujoco

    base = env.unwrapped
    model, data = base.model, base.data
    frame_skip = int(base.frame_skip)
    spec = int(mujoco.mjtState.mjSTATE_INTEGRATION) & ~int(mujoco.mjtState.mjSTATE_CTRL)
    size = mujoco.mj_stateSize(model, spec)
    states = np.empty((block, size))
    ctrls = np.empty((block, model.nu))
    replay = mujoco.MjData(model)
    pc, cpu = time.perf_counter, time.thread_time

    obs, _ = env.reset(seed=seed)
    start = True
    resets = 0
    rows: list[tuple[float, float, float]] = []  # per block: act, env.step, raw [s per step]
    cpu_rows: list[tuple[float, float]] = []  # per block: loop, raw [CPU s per step]
    t_begin = pc()
    n_blocks = 0
    while n_blocks <= min_blocks or pc() - t_begin < seconds:
        t_act = t_env = cpu_reset = 0.0
        c_loop = cpu()
        for i in range(block):
            mujoco.mj_getState(model, data, states[i], spec)
            t0 = pc()
            action = act(obs, start)
            t1 = pc()
            obs, _, terminated, truncated, _ = env.step(action)
            t2 = pc()
            t_act += t1 - t0
            t_env += t2 - t1
            ctrls[i] = data.ctrl
            start = False
            if terminated or truncated:
                c0 = cpu()
                obs, _ = env.reset()
                cpu_reset += cpu() - c0
                start = True
                resets += 1
        c_loop = cpu() - c_loop - cpu_reset
        t_raw = 0.0
        c_raw = cpu()
        for i in range(block):
            mujoco.mj_setState(model, replay, states[i], spec)
            replay.ctrl[:] = ctrls[i]
            t0 = pc()
            mujoco.mj_step(model, replay, nstep=frame_skip)
            t_raw += pc() - t0
        c_raw = cpu() - c_raw
        if n_blocks > 0:  # the first block warms the caches up
            rows.append((t_act / block, t_env / block, t_raw / block))
            cpu_rows.append((c_loop / block, c_raw / block))
        n_blocks += 1

    us = 1e6
    loop = [(a + e) * us for a, e, _ in rows]
    raw = [r * us for _, _, r in rows]
    loop_us, raw_us = statistics.median(loop), statistics.median(raw)
    return {
        "frame_skip": frame_skip,
        "control_hz": round(1.0 / base.dt, 6),
        "control_steps": len(rows) * block,
        "blocks": len(rows),
        "resets": resets,
        "loop_us": loop_us,
        "controller_us": statistics.median(a * us for a, _, _ in rows),
        "env_step_us": statistics.median(e * us for _, e, _ in rows),
        "raw_mj_step_us": raw_us,
        "raw_physics_steps_per_s": frame_skip * us / raw_us,
        "physics_steps_per_s": frame_skip * us / loop_us,
        "control_steps_per_s": us / loop_us,
        "fraction_of_raw": statistics.median(r / lp for r, lp in zip(raw, loop, strict=True)),
        "overhead_us": statistics.median(lp - r for r, lp in zip(raw, loop, strict=True)),
        # The same from the thread's CPU time per block (blind to time the process spent descheduled on
        # a busy machine; both sides include their state save/restore, about 1 us each).
        "cpu_fraction_of_raw": statistics.median(r / lp for lp, r in cpu_rows),
        "cpu_overhead_us": statistics.median((lp - r) * us for lp, r in cpu_rows),
    }


def _zero_act(shape: tuple[int, ...], dtype) -> Callable[[np.ndarray, bool], np.ndarray]:
    zero = np.zeros(shape, dtype=dtype)
    return lambda obs, start: zero


def _policy_act(policy) -> Callable[[np.ndarray, bool], np.ndarray]:
    """The SB3-style ``predict`` of an observation-only controller, as the residual wrapper calls it."""
    from biped_slope_env.model import constants as C

    starts = {True: np.array([True]), False: np.array([False])}

    def act(obs, start):
        return policy.predict(obs[: C.OBS_SENSOR_DIM], episode_start=starts[start], deterministic=True)[0]

    return act


def _loop_zero(seconds: float) -> dict[str, Any]:
    import gymnasium as gym

    import biped_slope_env  # noqa: F401

    env = gym.make("BipedSlope-v0")
    try:
        return {
            "what": "BipedSlope-v0, zero action",
            **measure_loop(env, _zero_act((6,), np.float64), seconds),
        }
    finally:
        env.close()


def _loop_policy(
    seconds: float, which: str, env_kwargs: dict[str, Any] | None = None
) -> dict[str, Any] | str:
    import gymnasium as gym

    import biped_slope_env  # noqa: F401

    env_kwargs = dict(env_kwargs or {})
    env = gym.make("BipedSlope-v0", **env_kwargs)
    try:
        if which == "hold":
            from biped_slope_env.policies import HoldPolicy

            policy, what = HoldPolicy(env), "BipedSlope-v0, HoldPolicy (standing)"
        else:
            try:
                from biped_slope_env.policies.cop_walking import CoPWalkingPolicy

                policy = CoPWalkingPolicy(env)
            except Exception as exc:  # the walking controller may not exist in this checkout
                return _not_available(exc)
            what = "BipedSlope-v0, CoPWalkingPolicy (walking)" + (f", {env_kwargs}" if env_kwargs else "")
        return {"what": what, **measure_loop(env, _policy_act(policy), seconds)}
    finally:
        env.close()


def _terrain_cost(plane: dict[str, Any] | str, ramps: dict[str, Any] | str) -> dict[str, Any] | str:
    """Walking on ramps against the plane: loop, env.step and raw mj_step time per control step."""
    if isinstance(plane, str) or isinstance(ramps, str):
        return plane if isinstance(plane, str) else ramps
    keys = ("loop_us", "env_step_us", "raw_mj_step_us")
    return {
        "plane": {k: plane[k] for k in keys},
        "ramps": {k: ramps[k] for k in keys},
        **{f"{k[:-3]}_ratio": ramps[k] / plane[k] for k in keys},
    }


def _cop_walking_importable() -> bool:
    try:
        from biped_slope_env.policies.cop_walking import CoPWalkingPolicy  # noqa: F401
    except ImportError:
        return False
    return True


def _ppo_config(config: str | Path, overrides: list[str]) -> tuple[dict[str, Any], list[str]]:
    """The resolved config, and the overrides applied (with the hold base if CoPWalkingPolicy is absent)."""
    from biped_slope_env.config import load_config, read_yaml

    if not Path(config).is_file():
        raise FileNotFoundError(f"no config file {str(config)!r}")
    overrides = list(overrides)
    base = read_yaml(config).get("env_kwargs", {}).get("base_policy")
    if base == "cop" and not _cop_walking_importable():
        overrides.append("env_kwargs.base_policy=hold")
    return load_config(config, overrides), overrides


def _loop_residual(seconds: float, config: str | Path) -> dict[str, Any] | str:
    """The residual env with an (untrained) SB3 PPO policy of the config's architecture in the loop.

    Without CoPWalkingPolicy in this checkout the residual runs on the ``hold`` base (and says so).
    """
    try:
        import gymnasium as gym
        import torch
        from stable_baselines3 import PPO

        import biped_slope_env  # noqa: F401
        from biped_slope_env.experiments.train import activation

        cfg, _ = _ppo_config(config, [])
        env_kwargs = cfg["env_kwargs"]
        env = gym.make(cfg["env_id"], **env_kwargs)
    except Exception as exc:
        return _not_available(exc)
    try:
        torch.set_num_threads(int(cfg.get("torch_threads", 1)))
        pk = dict(cfg["policy_kwargs"])
        pk["activation_fn"] = activation(pk["activation_fn"])
        model = PPO(cfg["policy"], env, policy_kwargs=pk, device="cpu", seed=SEED, verbose=0)

        def act(obs, start):
            return model.predict(obs, deterministic=True)[0]

        res = measure_loop(env, act, seconds)
        return {"what": f"{cfg['env_id']} {env_kwargs}, SB3 {cfg['policy']} forward pass", **res}
    except Exception as exc:
        return _not_available(exc)
    finally:
        env.close()


def _loop_walker(seconds: float) -> dict[str, Any] | str:
    try:
        import gymnasium as gym

        env = gym.make("Walker2d-v5")
    except Exception as exc:
        return _not_available(exc)
    try:
        space = env.action_space
        return {
            "what": "Gymnasium Walker2d-v5, zero action",
            **measure_loop(env, _zero_act(space.shape, space.dtype), seconds),
        }
    finally:
        env.close()


# --- workers ---------------------------------------------------------------------------------------
def _make_env(env_id: str):
    """Env factory for the worker processes (module level, so it pickles by reference)."""
    import gymnasium as gym

    import biped_slope_env  # noqa: F401

    return gym.make(env_id)


def _worker_peaks(processes) -> list[float]:
    return [_rss_mb(p.pid).get("peak_rss_mb", math.nan) for p in processes]


def measure_workers(
    kind: str, n: int, seconds: float, env_id: str = "BipedSlope-v0", start_method: str | None = None
) -> dict[str, Any]:
    """Env steps/s of ``n`` worker processes (``kind`` "subproc": SB3, "async": Gymnasium).

    ``start_method`` of the processes (multiprocessing's): None for each library's default (SB3:
    forkserver, as ``biped-slope train`` uses; Gymnasium: the platform's).
    """
    fns = [functools.partial(_make_env, env_id)] * n
    if kind == "subproc":
        from stable_baselines3.common.vec_env import SubprocVecEnv

        venv = SubprocVecEnv(fns, start_method=start_method)
        venv.seed(SEED)
        venv.reset()
        actions = np.zeros((n, *venv.action_space.shape), dtype=venv.action_space.dtype)

        def step():
            venv.step(actions)

        processes = venv.processes
    elif kind == "async":
        from gymnasium.vector import AsyncVectorEnv

        venv = AsyncVectorEnv(fns, context=start_method)
        venv.reset(seed=SEED)
        actions = np.zeros(venv.action_space.shape, dtype=venv.action_space.dtype)

        def step():
            venv.step(actions)

        processes = venv.processes
    else:
        raise ValueError(f"kind must be one of {WORKER_KINDS}, got {kind!r}")
    try:
        for _ in range(20):
            step()
        rates = []
        t_end = time.perf_counter() + seconds
        while len(rates) < MIN_BLOCKS or time.perf_counter() < t_end:
            t0 = time.perf_counter()
            for _ in range(BLOCK):
                step()
            rates.append(venv.num_envs * BLOCK / (time.perf_counter() - t0))
        peaks = _worker_peaks(processes)
    finally:
        venv.close()
    return {"env_steps_per_s": statistics.median(rates), "blocks": len(rates), "worker_peak_rss_mb": peaks}


def _workers(seconds: float, start_method: str | None) -> dict[str, Any]:
    out: dict[str, Any] = {"env": "BipedSlope-v0, zero action", "start_method": start_method or "default"}
    for kind in WORKER_KINDS:
        try:
            one = measure_workers(kind, 1, seconds, start_method=start_method)
            two = measure_workers(kind, 2, seconds, start_method=start_method)
        except Exception as exc:
            out[kind] = _not_available(exc)
            continue
        out[kind] = {
            "1": one,
            "2": two,
            "ratio_2_over_1": two["env_steps_per_s"] / one["env_steps_per_s"],
        }
    return out


# --- vector env ------------------------------------------------------------------------------------
def measure_vector(
    seconds: float,
    env_id: str = "BipedSlope-v0",
    n_envs: int = VECTOR_ENVS,
    n_threads: int | None = None,
    batched_cop: bool = False,
    **env_kwargs: Any,
) -> dict[str, Any]:
    """Env steps/s of ``BipedSlopeVecEnv(n_envs, env_id)`` against the physical limit (module docstring).

    Zero actions, or with ``batched_cop`` the actions of one ``CoPWalkingPolicy.predict`` on all the
    observations (``episode_start`` from the dones). Medians over blocks of ``BLOCK`` vector steps.
    """
    import mujoco

    from biped_slope_env.vector import BipedSlopeVecEnv, usable_cores

    venv = BipedSlopeVecEnv(n_envs, env_id=env_id, seed=SEED, n_threads=n_threads, **env_kwargs)
    try:
        obs = venv.reset()
        zero = np.zeros((n_envs, *venv.action_space.shape), dtype=venv.action_space.dtype)
        starts = np.ones(n_envs, dtype=bool)
        if batched_cop:
            from biped_slope_env.policies.cop_walking import CoPWalkingPolicy

            policy = CoPWalkingPolicy(venv)
        models, datas = venv.get_attr("model"), venv.get_attr("data")
        frame_skip = int(venv.get_attr("frame_skip")[0])
        spec = int(mujoco.mjtState.mjSTATE_INTEGRATION)
        replays = [mujoco.MjData(m) for m in models]
        state = [np.empty(mujoco.mj_stateSize(m, spec)) for m in models]
        resets, rows, pc, cpu, thread_cpu = 0, [], time.perf_counter, time.process_time, time.thread_time
        t_end = pc() + seconds
        n_blocks = 0
        while n_blocks <= MIN_BLOCKS or pc() < t_end:
            t0, c0 = pc(), cpu()
            for _ in range(BLOCK):
                actions = policy.predict(obs, episode_start=starts)[0] if batched_cop else zero
                obs, _, starts, _ = venv.step(actions)
                resets += int(starts.sum())
            t_vec, c_vec = pc() - t0, cpu() - c0
            for m, d, r, st in zip(models, datas, replays, state, strict=True):
                mujoco.mj_getState(m, d, st, spec)
                mujoco.mj_setState(m, r, st, spec)
            t0, c0 = pc(), thread_cpu()
            for m, r in zip(models, replays, strict=True):
                for _ in range(RAW_STEPS):
                    mujoco.mj_step(m, r, nstep=frame_skip)
            t_raw, c_raw = pc() - t0, thread_cpu() - c0
            if n_blocks > 0:  # the first block warms the caches up
                # per block: env steps/s, raw control steps/s, CPU s per env step (all threads), CPU s
                # per raw control step, cores in use (CPU time over wall time)
                n_vec, n_raw = n_envs * BLOCK, n_envs * RAW_STEPS
                rows.append((n_vec / t_vec, n_raw / t_raw, c_vec / n_vec, c_raw / n_raw, c_vec / t_vec))
            n_blocks += 1
        threads = venv.n_threads
    finally:
        venv.close()
    cores = usable_cores()
    rates, raw_rates = [r[0] for r in rows], [r[1] for r in rows]
    return {
        "env_id": env_id,
        "env_kwargs": env_kwargs,
        "n_envs": n_envs,
        "n_threads": threads,
        "actions": "CoPWalkingPolicy.predict, batched" if batched_cop else "zero",
        "cores": cores,
        "frame_skip": frame_skip,
        "blocks": len(rates),
        "resets": resets,
        "env_steps_per_s": statistics.median(rates),
        "raw_control_steps_per_s_one_thread": statistics.median(raw_rates),
        "physical_limit_env_steps_per_s": cores * statistics.median(raw_rates),
        "fraction_of_limit": statistics.median(v / (cores * r) for v, r, *_ in rows),
        # From CPU time (blind to time descheduled while other jobs hold the cores): the CPU per env
        # step of all the threads against the raw CPU per control step, i.e. the fraction of the limit
        # reached with every core free and the threads scaling perfectly; and how many cores the
        # process had (CPU time over wall time).
        "cpu_us_per_env_step": 1e6 * statistics.median(r[2] for r in rows),
        "raw_cpu_us_per_control_step": 1e6 * statistics.median(r[3] for r in rows),
        "cpu_fraction_of_limit": statistics.median(r[3] / r[2] for r in rows),
        "cores_in_use": statistics.median(r[4] for r in rows),
    }


VECTOR_CASES: dict[str, dict[str, Any]] = {
    "zero_action": {},
    "cop_gait_in_env": {"env_id": "BipedSlopeResidual-v0", "residual_scale": 0.0},
    "cop_gait_batched_predict": {"batched_cop": True},
    "zero_action_one_thread": {"n_threads": 1},
}


def _vector(seconds: float) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for name, kwargs in VECTOR_CASES.items():
        try:
            out[name] = measure_vector(seconds, **kwargs)
        except Exception as exc:
            out[name] = _not_available(exc)
    zero, one = out.get("zero_action"), out.get("zero_action_one_thread")
    if isinstance(zero, dict) and isinstance(one, dict):
        out["thread_scaling"] = zero["env_steps_per_s"] / one["env_steps_per_s"]
    return out


COP_BATCH_SIZES = (8, 16, 48, 128)  # rows of the CoPWalkingPolicy.predict batches timed


def measure_cop_predict(sizes: tuple[int, ...] = COP_BATCH_SIZES, steps: int = 200) -> dict[str, Any]:
    """us per ``CoPWalkingPolicy.predict`` call on ``n`` rows: vectorised over the rows, and one
    WalkingGait per row, on the observations of 8 walking robots (repeated to ``n`` rows)."""
    import gymnasium as gym

    import biped_slope_env  # noqa: F401
    from biped_slope_env.policies.cop_walking import VECTORIZE_FROM, CoPWalkingPolicy

    envs = [gym.make("BipedSlope-v0") for _ in range(8)]
    obs = np.stack([e.reset(seed=SEED + i)[0] for i, e in enumerate(envs)])
    policy, starts, trajectory = CoPWalkingPolicy(envs[0]), np.ones(8, dtype=bool), []
    for _ in range(steps):
        trajectory.append(obs.copy())
        action, _ = policy.predict(obs, episode_start=starts)
        for i, e in enumerate(envs):
            obs[i], _, term, trunc, _ = e.step(action[i])
            starts[i] = term or trunc
            if starts[i]:
                obs[i] = e.reset()[0]
    out: dict[str, Any] = {"vectorize_from": VECTORIZE_FROM, "steps": steps}
    for n in sizes:
        rows = np.concatenate([np.array(trajectory)] * math.ceil(n / 8), axis=1)[:, :n]
        us = {}
        for name, vectorize_from in (("vectorised", 2), ("per_row", n + 1)):
            pi = CoPWalkingPolicy(envs[0], vectorize_from=vectorize_from)
            t0 = time.perf_counter()
            for o in rows:
                pi.predict(o)
            us[name] = 1e6 * (time.perf_counter() - t0) / steps
        out[str(n)] = {
            **{f"{k}_us": v for k, v in us.items()},
            "per_row_over_vectorised": us["per_row"] / us["vectorised"],
        }
    for e in envs:
        e.close()
    return out


# --- PPO -------------------------------------------------------------------------------------------
def _walker2d_vec_env(n_envs: int):
    """The PPO peer's envs: Gymnasium's Walker2d-v5 in SB3's DummyVecEnv."""
    import gymnasium as gym
    from stable_baselines3.common.vec_env import DummyVecEnv

    return DummyVecEnv([functools.partial(gym.make, "Walker2d-v5")] * n_envs)


def measure_ppo(
    config: str | Path, overrides: list[str], rollouts: int = PPO_ROLLOUTS, walker2d: bool = False
) -> dict[str, Any] | str:
    """Env steps/s of ``model.learn`` for the config, over ``rollouts`` whole rollouts.

    ``walker2d``: the same PPO (config, hyperparameters, normalisation, seed) on Walker2d-v5 in a
    DummyVecEnv of the config's ``n_envs`` instead of the config's env.
    """
    try:
        import torch
        from stable_baselines3.common.callbacks import BaseCallback

        from biped_slope_env.experiments.train import build_model, make_vec_env

        cfg, overrides = _ppo_config(config, overrides)
    except Exception as exc:
        return _not_available(exc)

    class _Timer(BaseCallback):
        def __init__(self):
            super().__init__()
            self.collect = 0.0
            self._t0 = 0.0

        def _on_rollout_start(self) -> None:
            self._t0 = time.perf_counter()

        def _on_rollout_end(self) -> None:
            self.collect += time.perf_counter() - self._t0

        def _on_step(self) -> bool:
            return True

    torch.set_num_threads(int(cfg.get("torch_threads", 1)))
    try:
        venv = _walker2d_vec_env(cfg["n_envs"]) if walker2d else make_vec_env(cfg)
    except Exception as exc:
        return _not_available(exc)
    try:
        with tempfile.TemporaryDirectory() as run_dir:
            model, venv = build_model(cfg, Path(run_dir), venv)
            steps = rollouts * cfg["hyperparameters"]["n_steps"] * cfg["n_envs"]
            timer = _Timer()
            t0 = time.perf_counter()
            model.learn(total_timesteps=steps, callback=timer, progress_bar=False)
            wall = time.perf_counter() - t0
    finally:
        venv.close()
    done = int(model.num_timesteps)
    return {
        "config": str(config),
        "overrides": list(overrides),
        "env_id": "Walker2d-v5" if walker2d else cfg["env_id"],
        "env_kwargs": {} if walker2d else cfg["env_kwargs"],
        "n_envs": cfg["n_envs"],
        "vec_env": "DummyVecEnv" if walker2d else cfg["vec_env"],
        "n_steps": cfg["hyperparameters"]["n_steps"],
        "n_epochs": cfg["hyperparameters"]["n_epochs"],
        "batch_size": cfg["hyperparameters"]["batch_size"],
        "env_steps": done,
        "wall_s": wall,
        "env_steps_per_s": done / wall,
        "collect_env_steps_per_s": done / timer.collect if timer.collect > 0 else math.nan,
        "update_s_per_rollout": (wall - timer.collect) / rollouts,
    }


# --- memory ----------------------------------------------------------------------------------------
def measure_memory(n: int = 4) -> dict[str, Any]:
    """RSS growth per BipedSlope-v0 created (and reset) in this process, after a first one."""
    import gymnasium as gym

    import biped_slope_env  # noqa: F401

    first = gym.make("BipedSlope-v0")
    first.reset(seed=SEED)
    before = _rss_mb()
    envs = []
    for k in range(n):
        e = gym.make("BipedSlope-v0")
        e.reset(seed=k)
        e.step(np.zeros(6))
        envs.append(e)
    after = _rss_mb()
    for e in [first, *envs]:
        e.close()
    return {
        "envs": n,
        "rss_mb_per_env": (after["rss_mb"] - before["rss_mb"]) / n,
        "process_peak_rss_mb": after.get("peak_rss_mb", math.nan),
    }


# --- the report -----------------------------------------------------------------------------------
def _targets(res: dict[str, Any]) -> dict[str, Any]:
    """The issue's targets against this run: wall clock (the definition), and from CPU time."""
    loops, out = res["loops"], {}
    cop, walker = loops.get("cop_walking"), loops.get("walker2d_v5")

    def met(value, target, higher):
        if value is None or target is None:
            return None
        return bool(value >= target if higher else value <= target)

    def check(name, value, target, higher=True, cpu=None):
        out[name] = {"target": target, "value": value, "met": met(value, target, higher)}
        if cpu is not None:  # (value, target) from CPU time
            out[name].update(value_cpu_time=cpu[0], target_cpu_time=cpu[1], met_cpu_time=met(*cpu, higher))

    have_cop = isinstance(cop, dict)
    goal = TARGETS["fraction_in_physics_with_cop_walking"]
    if have_cop:
        check(
            "fraction_in_physics_with_cop_walking",
            cop["fraction_of_raw"],
            goal,
            cpu=(cop["cpu_fraction_of_raw"], goal),
        )
    else:
        check("fraction_in_physics_with_cop_walking", None, goal)
    if have_cop and isinstance(walker, dict):
        extra = TARGETS["overhead_above_walker2d_us"]
        check(
            "overhead_us_with_cop_walking",
            cop["overhead_us"],
            walker["overhead_us"] + extra,
            higher=False,
            cpu=(cop["cpu_overhead_us"], walker["cpu_overhead_us"] + extra),
        )
    else:
        check("overhead_us_with_cop_walking", None, None)
    sub = res["workers"].get("subproc")
    check(
        "worker_scaling_2_over_1_subproc",
        sub["ratio_2_over_1"] if isinstance(sub, dict) else None,
        TARGETS["worker_scaling_2_over_1"],
    )
    vec = res["vector"]
    for case, name in (("zero_action", "vector_zero_action"), ("cop_gait_in_env", "vector_cop_gait")):
        r, goal = vec.get(case), TARGETS[f"{name}_fraction_of_limit"]
        if isinstance(r, dict):
            check(
                f"{name}_fraction_of_limit",
                r["fraction_of_limit"],
                goal,
                cpu=(r["cpu_fraction_of_limit"], goal),
            )
        else:
            check(f"{name}_fraction_of_limit", None, goal)
    ppo, walker_ppo = res["ppo"], res["ppo_walker2d"]
    check(
        "ppo_residual_over_walker2d",
        ppo["env_steps_per_s"] / walker_ppo["env_steps_per_s"]
        if isinstance(ppo, dict) and isinstance(walker_ppo, dict)
        else None,
        TARGETS["ppo_residual_over_walker2d"],
    )
    ppo = res["ppo"]
    check(
        "ppo_env_steps_per_s",
        ppo["env_steps_per_s"] if isinstance(ppo, dict) else None,
        TARGETS["ppo_env_steps_per_s"],
    )
    return out


def _cpu_name() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def _load() -> list[float] | None:
    """1, 5 and 15 min load averages (how busy the shared machine was), where the OS tells."""
    try:
        return [round(v, 2) for v in os.getloadavg()]
    except OSError:
        return None


def _fmt(v: Any, nd: int = 1) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:,.{nd}f}"
    return str(v)


def _vector_markdown(vec: dict[str, Any]) -> list[str]:
    lines = [
        "",
        f"Vector env (`BipedSlopeVecEnv`, {VECTOR_ENVS} envs in one process), env steps/s against the "
        "physical limit = cores x raw single-thread control steps/s (`mj_step(nstep=frame_skip)`, measured "
        "after each block on copies of the envs' states):",
        "",
        "| case | env | actions | threads | env steps/s | raw control steps/s (1 thread) | cores | limit "
        "| fraction of limit | CPU us per env step | raw CPU us | fraction (CPU time) | cores in use |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name in VECTOR_CASES:
        r = vec.get(name)
        if not isinstance(r, dict):
            lines.append(f"| {name} | {r} |" + " |" * 11)
            continue
        env = r["env_id"] + (f" {r['env_kwargs']}" if r["env_kwargs"] else "")
        lines.append(
            f"| {name} | {env} | {r['actions']} | {r['n_threads']} | {_fmt(r['env_steps_per_s'], 0)} | "
            f"{_fmt(r['raw_control_steps_per_s_one_thread'], 0)} | {r['cores']} | "
            f"{_fmt(r['physical_limit_env_steps_per_s'], 0)} | {_fmt(r['fraction_of_limit'], 3)} | "
            f"{_fmt(r['cpu_us_per_env_step'])} | {_fmt(r['raw_cpu_us_per_control_step'])} | "
            f"{_fmt(r['cpu_fraction_of_limit'], 3)} | {_fmt(r['cores_in_use'], 2)} |"
        )
    if "thread_scaling" in vec:
        lines += [
            "",
            f"Thread scaling (zero action, all threads over one): {_fmt(vec['thread_scaling'], 2)}.",
        ]
    return lines


def to_markdown(res: dict[str, Any]) -> str:
    """The result as markdown tables."""
    lines = [
        "# bench-speed",
        "",
        f"`{res['command']}` on {res['machine']}; "
        + ", ".join(f"{k} {v}" for k, v in res["versions"].items())
        + ".",
        f"Load average (1, 5, 15 min) at the start {res['load_average_at_start']}, at the end "
        f"{res['load_average_at_end']}.",
        "Medians over blocks of control steps; each block is compared with bare `mj_step` replayed on the",
        "states it visited (raw). Overhead = loop - raw per control step; fraction = raw / loop.",
        "",
        "| loop | control Hz | loop us | controller us | env.step us | raw us | physics steps/s | raw steps/s"
        " | fraction of raw | overhead us | fraction (CPU time) | overhead us (CPU time) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, r in res["loops"].items():
        if isinstance(r, str):
            lines.append(f"| {name} | {r} |" + " |" * 10)
            continue
        lines.append(
            f"| {name} | {_fmt(r['control_hz'], 0)} | {_fmt(r['loop_us'])} | {_fmt(r['controller_us'])} | "
            f"{_fmt(r['env_step_us'])} | {_fmt(r['raw_mj_step_us'])} | {_fmt(r['physics_steps_per_s'], 0)} | "
            f"{_fmt(r['raw_physics_steps_per_s'], 0)} | {_fmt(r['fraction_of_raw'], 3)} | "
            f"{_fmt(r['overhead_us'])} | {_fmt(r['cpu_fraction_of_raw'], 3)} | {_fmt(r['cpu_overhead_us'])} |"
        )
    lines.append("")
    lines += [f"- {name}: {r['what']}" for name, r in res["loops"].items() if isinstance(r, dict)]
    raw, ctrl = res["raw_mj_step_per_s"], res["controller_us_per_call"]["cop_walking"]
    lines += [
        "",
        f"Raw mj_step/s of the model on the visited states: standing {_fmt(raw['standing'], 0)}, walking "
        f"{_fmt(raw['walking'], 0)}. CoPWalkingPolicy.predict: {_fmt(ctrl)} us per call (in the loop).",
    ]
    cost = res.get("terrain_cost")
    if isinstance(cost, dict):
        lines += [
            "",
            f"Terrain cost (walking, ramps {RAMPS_KWARGS['slope_range_deg']} deg over the plane): loop "
            f"{_fmt(cost['loop_ratio'], 3)}x, env.step {_fmt(cost['env_step_ratio'], 3)}x, raw mj_step "
            f"{_fmt(cost['raw_mj_step_ratio'], 3)}x.",
        ]
    lines += [
        "",
        f"Workers ({res['workers']['env']}), env steps/s:",
        "",
        "| vec env | 1 worker | 2 workers | 2 / 1 |",
    ]
    notes: dict[str, str] = {}
    lines.append("|---|---|---|---|")
    for kind in WORKER_KINDS:
        w = res["workers"].get(kind)
        if isinstance(w, dict):
            lines.append(
                f"| {notes.get(kind, kind)} | {_fmt(w['1']['env_steps_per_s'], 0)} | "
                f"{_fmt(w['2']['env_steps_per_s'], 0)} | "
                f"{_fmt(w['ratio_2_over_1'], 2)} |"
            )
        else:
            lines.append(f"| {kind} | {w} | | |")
    lines += _vector_markdown(res["vector"])
    cop = res.get("cop_predict")
    if isinstance(cop, dict):
        lines += [
            "",
            "`CoPWalkingPolicy.predict` on n rows of walking observations, us per call (the policy runs the "
            f"vectorised gait from {cop['vectorize_from']} rows):",
            "",
            "| rows | vectorised us | one WalkingGait per row us | per row / vectorised |",
            "|---|---|---|---|",
        ]
        for n in COP_BATCH_SIZES:
            r = cop[str(n)]
            lines.append(
                f"| {n} | {_fmt(r['vectorised_us'])} | {_fmt(r['per_row_us'])} | "
                f"{_fmt(r['per_row_over_vectorised'], 2)} |"
            )
    lines += ["", "PPO training throughput (the same config and hyperparameters on both envs):", ""]
    lines += [
        "| env | vec env | env steps | wall s | env steps/s | collection env steps/s "
        "| update s per rollout |",
        "|---|---|---|---|---|---|---|",
    ]
    for ppo in (res["ppo"], res["ppo_walker2d"]):
        if isinstance(ppo, dict):
            lines.append(
                f"| {ppo['env_id']} | {ppo['n_envs']} envs {ppo['vec_env']} | {ppo['env_steps']} | "
                f"{_fmt(ppo['wall_s'], 2)} | {_fmt(ppo['env_steps_per_s'], 0)} | "
                f"{_fmt(ppo['collect_env_steps_per_s'], 0)} | {_fmt(ppo['update_s_per_rollout'], 2)} |"
            )
        else:
            lines.append(f"| {ppo} | | | | | | |")
    ppo = res["ppo"]
    if isinstance(ppo, dict):
        lines += [
            "",
            f"`{ppo['config']}` ({ppo['env_kwargs']}, n_steps {ppo['n_steps']}, n_epochs {ppo['n_epochs']}, "
            f"batch {ppo['batch_size']}"
            + (f"; overrides {', '.join(ppo['overrides'])}" if ppo["overrides"] else "")
            + ").",
        ]
    mem = res["memory"]
    sub = res["workers"].get("subproc")
    peaks = sub["2"]["worker_peak_rss_mb"] if isinstance(sub, dict) else []
    lines += [
        "",
        f"Memory: {_fmt(mem['rss_mb_per_env'])} MB RSS per env created in one process; peak RSS per worker "
        f"process: {', '.join(_fmt(p) for p in peaks) or '-'} MB.",
        "",
        "| target | value | goal | met | value (CPU time) | goal (CPU time) | met (CPU time) |",
        "|---|---|---|---|---|---|---|",
    ]

    def goal_met(name, target, met):
        goal = "-" if target is None else ("<= " if "overhead" in name else ">= ") + _fmt(target, 3)
        return goal, "not available" if met is None else ("yes" if met else "no")

    for name, t in res["targets"].items():
        goal, met = goal_met(name, t["target"], t["met"])
        row = f"| {name} | {_fmt(t['value'], 3)} | {goal} | {met} |"
        if "value_cpu_time" in t:
            goal, met = goal_met(name, t["target_cpu_time"], t["met_cpu_time"])
            row += f" {_fmt(t['value_cpu_time'], 3)} | {goal} | {met} |"
        else:
            row += " | | |"
        lines.append(row)
    return "\n".join(lines) + "\n"


def bench_speed(
    json_path: str | Path | None = None,
    md_path: str | Path | None = None,
    seconds: float = 3.0,
    config: str | Path = DEFAULT_CONFIG,
    ppo_overrides: list[str] | tuple[str, ...] = (),
    ppo_rollouts: int = PPO_ROLLOUTS,
    start_method: str | None = None,
    argv: list[str] | None = None,
) -> dict[str, Any]:
    """Run every measurement; print the markdown, write the JSON and markdown; return the result."""
    if not (isinstance(seconds, int | float) and math.isfinite(seconds) and seconds > 0):
        raise ValueError(f"seconds must be a finite number > 0, got {seconds!r}")
    if isinstance(ppo_rollouts, bool) or not isinstance(ppo_rollouts, int) or ppo_rollouts < 1:
        raise ValueError(f"ppo_rollouts must be a positive integer, got {ppo_rollouts!r}")
    if start_method is not None and start_method not in START_METHODS:
        raise ValueError(f"start_method must be one of {START_METHODS} or None, got {start_method!r}")
    import torch

    torch.set_num_threads(1)
    res: dict[str, Any] = {
        "command": " ".join(argv) if argv else "bench_speed()",
        "machine": f"{platform.system()} {platform.machine()}, {os.cpu_count()} CPU cores, {_cpu_name()}",
        "load_average_at_start": _load(),
        "versions": versions(),
        "settings": {"seconds": seconds, "block": BLOCK, "min_blocks": MIN_BLOCKS, "seed": SEED},
    }
    res["memory"] = measure_memory()
    res["loops"] = {
        "zero_action": _loop_zero(seconds),
        "standing_hold": _loop_policy(seconds, "hold"),
        "cop_walking": _loop_policy(seconds, "cop"),
        "cop_walking_ramps": _loop_policy(seconds, "cop", RAMPS_KWARGS),
        "residual_sb3": _loop_residual(seconds, config),
        "walker2d_v5": _loop_walker(seconds),
    }
    stand, walk = res["loops"]["standing_hold"], res["loops"]["cop_walking"]
    res["raw_mj_step_per_s"] = {
        "standing": stand["raw_physics_steps_per_s"] if isinstance(stand, dict) else stand,
        "walking": walk["raw_physics_steps_per_s"] if isinstance(walk, dict) else walk,
    }
    res["controller_us_per_call"] = {"cop_walking": walk["controller_us"] if isinstance(walk, dict) else walk}
    res["vector"] = _vector(seconds)
    try:
        res["cop_predict"] = measure_cop_predict()
    except Exception as exc:
        res["cop_predict"] = _not_available(exc)
    res["terrain_cost"] = _terrain_cost(walk, res["loops"]["cop_walking_ramps"])
    res["workers"] = _workers(seconds, start_method)
    res["ppo"] = measure_ppo(config, list(ppo_overrides), ppo_rollouts)
    res["ppo_walker2d"] = measure_ppo(config, list(ppo_overrides), ppo_rollouts, walker2d=True)
    res["targets"] = _targets(res)
    res["load_average_at_end"] = _load()

    md = to_markdown(res)
    print(md, end="")
    if json_path:
        Path(json_path).write_text(json.dumps(res, indent=2) + "\n")
    if md_path:
        Path(md_path).write_text(md)
    return res
