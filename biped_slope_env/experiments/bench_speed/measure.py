"""Speed measurements: a control loop against bare ``mj_step`` on the states it visited, a vector env
against the physical limit, worker processes, the batched controller, PPO throughput, memory.

Every timing is a median over blocks, and each block is compared with its raw counterpart measured
right after it, so the load of a shared machine hits both sides of a ratio alike. The CPU-time figures
(``cpu_*``) are the same from the CPU time of the thread (or process) per block: on a machine whose
cores other jobs keep busy, wall-clock blocks include time spent descheduled, CPU time does not.

The worker processes of :func:`measure_workers` import this module (their env factory lives here), so
SB3 and torch are imported only inside the functions that use them.
"""

from __future__ import annotations

import functools
import math
import os
import platform
import resource
import statistics
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
import psutil

from biped_slope_env.envs.rows import BaseRows
from biped_slope_env.model import constants as C
from biped_slope_env.policies.cop_walking import VECTORIZE_FROM
from biped_slope_env.policies.registry import make_policy
from biped_slope_env.training.config import TrainConfig, as_kwargs
from biped_slope_env.training.ppo import activation, build_model, make_vec_env
from biped_slope_env.vector.engine import BipedSlopeVecEnv, ThreadedVecEnv, usable_cores

BLOCK = 50  # control steps per timed block (each followed by the raw replay of its states)
MIN_BLOCKS = 3  # timed blocks per measurement at the least (after one untimed warm-up block)
RAW_STEPS = 5  # control steps of bare mj_step per env copy after each vector block (the raw rate)
VECTOR_ENVS = 16  # envs of the BipedSlopeVecEnv measured
COP_BATCH_SIZES = (8, 16, 48, 128)  # rows of the CoPWalkingPolicy.predict batches timed
WORKER_KINDS = ("subproc", "async")
SEED = 0

Act = Callable[[np.ndarray, bool], np.ndarray]  # (observation, episode start) -> action


def not_available(exc: BaseException | str) -> str:
    """How a part that could not run is reported: ``"not available: <why>"``."""
    why = exc if isinstance(exc, str) else f"{type(exc).__name__}: {exc}"
    return f"not available: {why}"


def or_not_available(fn: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
    """``fn(*args, **kwargs)``, or :func:`not_available` of the exception it raised."""
    try:
        return fn(*args, **kwargs)
    except Exception as exc:
        return not_available(exc)


# --- the machine -----------------------------------------------------------------------------------
def cpu_name() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def machine() -> str:
    return f"{platform.system()} {platform.machine()}, {os.cpu_count()} CPU cores, {cpu_name()}"


def load_average() -> list[float]:
    """1, 5 and 15 min load averages (how busy the shared machine is)."""
    return [round(v, 2) for v in psutil.getloadavg()]


# --- memory ----------------------------------------------------------------------------------------
def rss_mb(pid: int | None = None) -> float:
    """Resident memory of a process (default: this one) [MB]."""
    return psutil.Process(pid).memory_info().rss / 2**20


def peak_rss_mb() -> float:
    """Peak resident memory of this process [MB] (``ru_maxrss``: KiB on Linux, bytes on macOS)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / (2**20 if sys.platform == "darwin" else 2**10)


def measure_memory(n: int = 4) -> dict[str, Any]:
    """RSS growth per BipedSlope-v0 created (and reset and stepped) in this process, after a first one."""
    first = gym.make("BipedSlope-v0")
    first.reset(seed=SEED)
    before = rss_mb()
    envs = []
    for k in range(n):
        e = gym.make("BipedSlope-v0")
        e.reset(seed=k)
        e.step(np.zeros(e.action_space.shape))
        envs.append(e)
    after = rss_mb()
    for e in [first, *envs]:
        e.close()
    return {"envs": n, "rss_mb_per_env": (after - before) / n, "process_peak_rss_mb": peak_rss_mb()}


# --- a control loop against raw mj_step ------------------------------------------------------------
def measure_loop(
    env: gym.Env, act: Act, seconds: float, block: int = BLOCK, min_blocks: int = MIN_BLOCKS, seed: int = SEED
) -> dict[str, Any]:
    """Time ``act(obs, episode_start)`` + ``env.step`` against bare mj_step on the same states.

    The loop runs naturally (reset on a fall; resets not timed): an untimed warm-up block, then blocks of
    ``block`` control steps until ``seconds`` have passed (at least ``min_blocks``). Every visited MjData
    state (``mjSTATE_INTEGRATION`` without the control, plus the control the step applied) is recorded,
    and right after each block the same states are replayed with ``mj_step(frame_skip)`` on a second
    MjData of the same model: the raw limit of exactly those states. Per block ``fraction = raw / loop``
    and ``overhead = loop - raw``; returns medians over the blocks (times in us per control step).
    """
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
        # The same from the thread's CPU time per block (both sides include their state save/restore,
        # about 1 us each).
        "cpu_fraction_of_raw": statistics.median(r / lp for lp, r in cpu_rows),
        "cpu_overhead_us": statistics.median((lp - r) * us for lp, r in cpu_rows),
    }


def zero_act(env: gym.Env, dtype: Any = None) -> Act:
    """A zero action of the env's action shape, in ``dtype`` (default: the action space's)."""
    zero = np.zeros(env.action_space.shape, dtype=dtype or env.action_space.dtype)
    return lambda obs, start: zero


def policy_act(policy: Any) -> Act:
    """The SB3-style ``predict`` of an observation-only controller, as the residual wrapper calls it."""
    starts = {True: np.array([True]), False: np.array([False])}

    def act(obs, start):
        return policy.predict(obs[: C.OBS_SENSOR_DIM], episode_start=starts[start], deterministic=True)[0]

    return act


def ppo_act(cfg: TrainConfig, env: gym.Env) -> Act:
    """The forward pass of an (untrained) SB3 PPO policy of the config's architecture on ``env``."""
    import torch
    from stable_baselines3 import PPO

    torch.set_num_threads(cfg.torch_threads)
    pk = as_kwargs(cfg.policy_kwargs)
    pk["activation_fn"] = activation(pk["activation_fn"])
    model = PPO(cfg.policy, env, policy_kwargs=pk, device="cpu", seed=SEED, verbose=0)
    return lambda obs, start: model.predict(obs, deterministic=True)[0]


def measure_env_loop(
    what: str, env_id: str, make_act: Callable[[gym.Env], Act], seconds: float, **env_kwargs: Any
) -> dict[str, Any]:
    """:func:`measure_loop` on ``gym.make(env_id, **env_kwargs)`` with the action of ``make_act(env)``."""
    env = gym.make(env_id, **env_kwargs)
    try:
        return {"what": what, **measure_loop(env, make_act(env), seconds)}
    finally:
        env.close()


def terrain_cost(plane: dict[str, Any] | str, ramps: dict[str, Any] | str) -> dict[str, Any] | str:
    """Two :func:`measure_loop` results, on ramps against the plane: loop, env.step and raw mj_step time
    per control step, and their ratios (or the one that is "not available")."""
    if isinstance(plane, str) or isinstance(ramps, str):
        return plane if isinstance(plane, str) else ramps
    keys = ("loop_us", "env_step_us", "raw_mj_step_us")
    return {
        "plane": {k: plane[k] for k in keys},
        "ramps": {k: ramps[k] for k in keys},
        **{f"{k[:-3]}_ratio": ramps[k] / plane[k] for k in keys},
    }


# --- worker processes ------------------------------------------------------------------------------
def _make_env(env_id: str) -> gym.Env:
    """Env factory of the worker processes (module level, so it pickles by reference)."""
    return gym.make(env_id)


def measure_workers(
    kind: str, n: int, seconds: float, env_id: str = "BipedSlope-v0", start_method: str | None = None
) -> dict[str, Any]:
    """Env steps/s of ``n`` worker processes, one env each, zero actions, autoreset.

    ``kind`` "subproc": SB3's SubprocVecEnv, "async": Gymnasium's AsyncVectorEnv. ``start_method`` of
    the processes (multiprocessing's): None for each library's default (SB3: forkserver, as
    ``biped-slope train`` uses; Gymnasium: the platform's). ``worker_peak_rss_mb``: the RSS of each
    worker after the timed blocks (its peak: a worker's memory does not shrink while it steps).
    """
    fns = [functools.partial(_make_env, env_id)] * n
    if kind == "subproc":
        from stable_baselines3.common.vec_env import SubprocVecEnv

        venv = SubprocVecEnv(fns, start_method=start_method)
        venv.seed(SEED)
        venv.reset()
        actions = np.zeros((n, *venv.action_space.shape), dtype=venv.action_space.dtype)
    elif kind == "async":
        venv = gym.vector.AsyncVectorEnv(fns, context=start_method)
        venv.reset(seed=SEED)
        actions = np.zeros(venv.action_space.shape, dtype=venv.action_space.dtype)
    else:
        raise ValueError(f"kind must be one of {WORKER_KINDS}, got {kind!r}")
    try:
        for _ in range(20):
            venv.step(actions)
        rates = []
        t_end = time.perf_counter() + seconds
        while len(rates) < MIN_BLOCKS or time.perf_counter() < t_end:
            t0 = time.perf_counter()
            for _ in range(BLOCK):
                venv.step(actions)
            rates.append(venv.num_envs * BLOCK / (time.perf_counter() - t0))
        peaks = [rss_mb(p.pid) for p in venv.processes]
    finally:
        venv.close()
    return {"env_steps_per_s": statistics.median(rates), "blocks": len(rates), "worker_peak_rss_mb": peaks}


def measure_worker_scaling(seconds: float, start_method: str | None = None) -> dict[str, Any]:
    """:func:`measure_workers` with 1 and 2 workers of each kind, and the ratio 2 / 1."""
    out: dict[str, Any] = {"env": "BipedSlope-v0, zero action", "start_method": start_method or "default"}
    for kind in WORKER_KINDS:
        try:
            one = measure_workers(kind, 1, seconds, start_method=start_method)
            two = measure_workers(kind, 2, seconds, start_method=start_method)
        except Exception as exc:
            out[kind] = not_available(exc)
            continue
        out[kind] = {"1": one, "2": two, "ratio_2_over_1": two["env_steps_per_s"] / one["env_steps_per_s"]}
    return out


# --- a vector env against the physical limit -------------------------------------------------------
def measure_vector(
    seconds: float,
    env_id: str = "BipedSlope-v0",
    n_envs: int = VECTOR_ENVS,
    n_threads: int | None = None,
    batched_cop: bool = False,
    phases: bool = True,
    rows: bool = True,
    **env_kwargs: Any,
) -> dict[str, Any]:
    """Env steps/s of ``BipedSlopeVecEnv(n_envs, env_id)`` against the physical limit (``phases``: the
    engine's three-phase step, or each env's whole ``step`` per thread; ``rows``: ``BipedSlope-v0``'s
    after-physics phase over the rows, or each env's own).

    The limit is ``cores x raw single-thread control steps/s`` (``mj_step(nstep=frame_skip)``), the raw
    rate measured after each timed block on copies of the envs' states at its end (each stepped
    ``RAW_STEPS`` control steps on one thread with its last control). Zero actions, or with
    ``batched_cop`` the actions of one ``CoPWalkingPolicy.predict`` on all the observations
    (``episode_start`` from the dones). Medians over blocks of ``BLOCK`` vector steps.
    """

    venv = BipedSlopeVecEnv(
        n_envs, env_id=env_id, seed=SEED, n_threads=n_threads, phases=phases, rows=rows, **env_kwargs
    )
    try:
        obs = venv.reset()
        zero = np.zeros((n_envs, *venv.action_space.shape), dtype=venv.action_space.dtype)
        starts = np.ones(n_envs, dtype=bool)
        if batched_cop:
            policy = make_policy("cop", venv)
        models, datas = venv.get_attr("model"), venv.get_attr("data")
        frame_skip = int(venv.get_attr("frame_skip")[0])
        spec = int(mujoco.mjtState.mjSTATE_INTEGRATION)
        replays = [mujoco.MjData(m) for m in models]
        state = [np.empty(mujoco.mj_stateSize(m, spec)) for m in models]
        resets, blocks, pc, cpu, thread_cpu = 0, [], time.perf_counter, time.process_time, time.thread_time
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
                blocks.append((n_vec / t_vec, n_raw / t_raw, c_vec / n_vec, c_raw / n_raw, c_vec / t_vec))
            n_blocks += 1
        threads, row_steps = venv.n_threads, venv.steps.row_steps
    finally:
        venv.close()
    cores = usable_cores()
    rates, raw_rates = [r[0] for r in blocks], [r[1] for r in blocks]
    return {
        "env_id": env_id,
        "env_kwargs": env_kwargs,
        "n_envs": n_envs,
        "n_threads": threads,
        "phases": phases,
        "rows": rows,
        "row_steps": row_steps,
        "actions": "CoPWalkingPolicy.predict, batched" if batched_cop else "zero",
        "cores": cores,
        "frame_skip": frame_skip,
        "blocks": len(rates),
        "resets": resets,
        "env_steps_per_s": statistics.median(rates),
        "raw_control_steps_per_s_one_thread": statistics.median(raw_rates),
        "physical_limit_env_steps_per_s": cores * statistics.median(raw_rates),
        "fraction_of_limit": statistics.median(v / (cores * r) for v, r, *_ in blocks),
        # From CPU time: the CPU per env step of all the threads against the raw CPU per control step,
        # i.e. the fraction of the limit reached with every core free and the threads scaling perfectly;
        # and how many cores the process had (CPU time over wall time).
        "cpu_us_per_env_step": 1e6 * statistics.median(r[2] for r in blocks),
        "raw_cpu_us_per_control_step": 1e6 * statistics.median(r[3] for r in blocks),
        "cpu_fraction_of_limit": statistics.median(r[3] / r[2] for r in blocks),
        "cores_in_use": statistics.median(r[4] for r in blocks),
    }


# --- one env step by phase -------------------------------------------------------------------------
PROFILE_IDS = ("BipedSlope-v0", "BipedSlopeLoco-v0")


def measure_phase_profile(env_id: str, steps: int = 2000, block: int = 200) -> dict[str, Any]:
    """us per control step in each phase of one env's step (zero action, reset on a fall, resets not
    timed): ``before_physics`` (the action into ctrl), ``physics`` (``frame_skip`` mj_step, with the
    locomotion task's servo at the physics rate), ``after_physics`` (sensors, heat, checks, reward, info,
    observation), called on the unwrapped env as its ``step`` calls them; medians over blocks."""
    env = gym.make(env_id)
    core = env.unwrapped
    zero = np.zeros(env.action_space.shape, dtype=env.action_space.dtype)
    env.reset(seed=SEED)
    pc, rows = time.perf_counter, []
    for _ in range(max(steps // block, 2) + 1):
        t = [0.0, 0.0, 0.0]
        for _ in range(block):
            t0 = pc()
            core.before_physics(zero)
            t1 = pc()
            core.physics()
            t2 = pc()
            _, _, terminated, truncated, _ = core.after_physics()
            t3 = pc()
            t[0] += t1 - t0
            t[1] += t2 - t1
            t[2] += t3 - t2
            if terminated or truncated:
                env.reset()
        rows.append([1e6 * x / block for x in t])
    env.close()
    rows = rows[1:]  # the first block warms the caches up
    phases = ("before_physics", "physics", "after_physics")
    out = {f"{p}_us": statistics.median(r[i] for r in rows) for i, p in enumerate(phases)}
    total = statistics.median(sum(r) for r in rows)
    out.update(
        {
            "step_us": total,
            "python_us": total - out["physics_us"],
            "python_share": statistics.median((r[0] + r[2]) / sum(r) for r in rows),
            "control_steps": len(rows) * block,
        }
    )
    return out


def measure_rows_profile(n_envs: int = VECTOR_ENVS, steps: int = 400) -> dict[str, Any]:
    """us per env step of ``BipedSlope-v0``'s after-physics phase over ``n_envs`` rows
    (:class:`~biped_slope_env.envs.rows.BaseRows`: the gather, the rows' math, the infos, the state
    written back) against each env's own ``after_physics``, on ``n_envs`` envs (zero action, one
    thread), the two in alternate control steps, each right after that step's physics (the caches as
    the step leaves them); medians over blocks of 20 steps."""
    envs = [gym.make("BipedSlope-v0").unwrapped for _ in range(n_envs)]
    for i, e in enumerate(envs):
        e.reset(seed=SEED + i)
    rows, idx = BaseRows(envs), list(range(n_envs))
    zero = np.zeros((n_envs, envs[0].action_space.shape[0]))
    pc, blocks = time.perf_counter, []
    for _ in range(max(steps // 20, 2) + 1):
        t = [0.0, 0.0]
        for k in range(20):
            for e in envs:
                e.views.ctrl[:] = 0.0
                e.physics()
            t0 = pc()
            if k % 2 == 0:
                results = rows.step(idx, zero)
            else:
                results = [e.resume_step([0.0] * len(zero[0])) for e in envs]
            t[k % 2] += pc() - t0
            for i, r in enumerate(results):
                if r is None or r[2] or r[3]:
                    envs[i].reset(seed=SEED + i)
        blocks.append([1e6 * x / (10 * n_envs) for x in t])
    for e in envs:
        e.close()
    blocks = blocks[1:]  # the first block warms the caches up
    out = {
        "n_envs": n_envs,
        "rows_us": statistics.median(b[0] for b in blocks),
        "env_after_physics_us": statistics.median(b[1] for b in blocks),
        "rows_over_env": statistics.median(b[0] / b[1] for b in blocks),
        "control_steps": 20 * len(blocks),
    }
    return out


# --- the batched controller ------------------------------------------------------------------------
def measure_cop_predict(sizes: tuple[int, ...] = COP_BATCH_SIZES, steps: int = 200) -> dict[str, Any]:
    """us per ``CoPWalkingPolicy.predict`` call on ``n`` rows: vectorised over the rows, and one
    WalkingGait per row, on the observations of 8 walking robots (repeated to ``n`` rows)."""
    envs = [gym.make("BipedSlope-v0") for _ in range(8)]
    obs = np.stack([e.reset(seed=SEED + i)[0] for i, e in enumerate(envs)])
    policy, starts, trajectory = make_policy("cop", envs[0]), np.ones(8, dtype=bool), []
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
            pi = make_policy("cop", envs[0], vectorize_from=vectorize_from)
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
class ReplayPhysicsEnv(gym.Env):
    """The config env's physics and nothing else: the PPO ceiling of any engine for that env.

    Each ``step`` sets the MjData to the next of ``states`` (``mjSTATE_INTEGRATION`` without the
    control) and ``ctrls``, states a real episode visited (:func:`walking_states`), and runs
    ``mj_step(nstep=frame_skip)``, as the env's own physics phase does; it returns a zero observation of
    the env's space, reward 0, and truncates after ``max_episode_steps``. No sensor read, reward or
    check: what the env's Python costs beyond this is its overhead. ``offset`` staggers the envs of a
    vector env over the recording.
    """

    def __init__(self, recording: dict[str, Any], offset: int = 0):
        self.model = recording["model"]
        self.data = mujoco.MjData(self.model)
        self.observation_space, self.action_space = recording["spaces"]
        self.states, self.ctrls = recording["states"], recording["ctrls"]
        self.frame_skip, self.spec = recording["frame_skip"], recording["spec"]
        self.max_episode_steps = recording["max_episode_steps"]
        self._zero = np.zeros(self.observation_space.shape, self.observation_space.dtype)
        self._k = offset % len(self.states)
        self._t = 0

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        self._t = 0
        return self._zero.copy(), {}

    def step(self, action):
        k = self._k = (self._k + 1) % len(self.states)
        mujoco.mj_setState(self.model, self.data, self.states[k], self.spec)
        self.data.ctrl[:] = self.ctrls[k]
        mujoco.mj_step(self.model, self.data, nstep=self.frame_skip)
        self._t += 1
        return self._zero.copy(), 0.0, False, self._t >= self.max_episode_steps, {}


class NullEnv(ReplayPhysicsEnv):
    """:class:`ReplayPhysicsEnv` without the physics: an env that costs nothing, PPO's own ceiling."""

    def step(self, action):
        self._t += 1
        return self._zero.copy(), 0.0, False, self._t >= self.max_episode_steps, {}


def walking_states(cfg: TrainConfig, steps: int = 1000) -> dict[str, Any]:
    """``steps`` control steps of the config's env at a zero action (for the residual env: its base
    gait walking), seeded :data:`SEED`: every state before a step and the control the step applied, with
    what :class:`ReplayPhysicsEnv` needs of the env (its model, spaces, frame skip, time limit)."""
    env = gym.make(cfg.env_id, max_episode_steps=cfg.max_episode_steps, **cfg.env_kwargs)
    try:
        base = env.unwrapped
        model, data = base.model, base.data
        spec = int(mujoco.mjtState.mjSTATE_INTEGRATION) & ~int(mujoco.mjtState.mjSTATE_CTRL)
        states = np.empty((steps, mujoco.mj_stateSize(model, spec)))
        ctrls = np.empty((steps, model.nu))
        env.reset(seed=SEED)
        zero = np.zeros(env.action_space.shape, env.action_space.dtype)
        for i in range(steps):
            mujoco.mj_getState(model, data, states[i], spec)
            _, _, terminated, truncated, _ = env.step(zero)
            ctrls[i] = data.ctrl
            if terminated or truncated:
                env.reset()
        return {
            "model": model,
            "spaces": (env.observation_space, env.action_space),
            "states": states,
            "ctrls": ctrls,
            "frame_skip": int(base.frame_skip),
            "spec": spec,
            "max_episode_steps": cfg.max_episode_steps or env.spec.max_episode_steps,
        }
    finally:
        env.close()


PPO_PEERS = ("env", "walker2d", "physics_only", "null")


def measure_ppo(config: str | Path, overrides: list[str], rollouts: int, peer: str = "env") -> dict[str, Any]:
    """Env steps/s of ``model.learn`` for the config, over ``rollouts`` whole rollouts, with the time
    split into collection and update; the model and envs are built by ``biped-slope train``'s own
    functions (:mod:`biped_slope_env.training.ppo`).

    ``peer`` (:data:`PPO_PEERS`): the same PPO (config, hyperparameters, normalisation, seed) on
    ``"env"``, the config's env; ``"walker2d"``, Gymnasium's Walker2d-v5 in SB3's DummyVecEnv of the
    config's ``n_envs``; ``"physics_only"``, :class:`ReplayPhysicsEnv` of the config's env on the
    config's vec env (the ceiling of any engine with that physics); ``"null"``, an env of the config
    env's spaces that does nothing (PPO's own cost per step).
    """
    if peer not in PPO_PEERS:
        raise ValueError(f"peer must be one of {PPO_PEERS}, got {peer!r}")
    import torch
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import DummyVecEnv

    class Timer(BaseCallback):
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

    cfg = TrainConfig.load(config, overrides)
    hp = cfg.hyperparameters
    torch.set_num_threads(cfg.torch_threads)
    if peer == "walker2d":
        venv = DummyVecEnv([functools.partial(gym.make, "Walker2d-v5")] * cfg.n_envs)
    elif peer == "env":
        venv = make_vec_env(cfg)
    else:
        rec = walking_states(cfg)
        if peer == "null":
            venv = DummyVecEnv([functools.partial(NullEnv, rec)] * cfg.n_envs)
        else:  # the config's vec env, threaded by default: the physics of the envs on every core
            fns = [functools.partial(ReplayPhysicsEnv, rec, 97 * k) for k in range(cfg.n_envs)]
            if cfg.vec_env == "threaded" and cfg.n_envs > 1:
                venv = ThreadedVecEnv(fns, n_threads=min(cfg.n_envs, usable_cores()))
            else:
                venv = DummyVecEnv(fns)
    try:
        with tempfile.TemporaryDirectory() as run_dir:
            model, venv = build_model(cfg, Path(run_dir), venv)
            steps = rollouts * hp.n_steps * cfg.n_envs
            timer = Timer()
            t0 = time.perf_counter()
            model.learn(total_timesteps=steps, callback=timer, progress_bar=False)
            wall = time.perf_counter() - t0
    finally:
        venv.close()
    done = int(model.num_timesteps)
    return {
        "config": str(config),
        "overrides": list(overrides),
        "peer": peer,
        "env_id": "Walker2d-v5" if peer == "walker2d" else cfg.env_id,
        "env_kwargs": {} if peer == "walker2d" else cfg.env_kwargs,
        "n_envs": cfg.n_envs,
        "vec_env": "DummyVecEnv" if peer in ("walker2d", "null") else cfg.vec_env,
        "n_steps": hp.n_steps,
        "n_epochs": hp.n_epochs,
        "batch_size": hp.batch_size,
        "env_steps": done,
        "wall_s": wall,
        "env_steps_per_s": done / wall,
        "collect_env_steps_per_s": done / timer.collect if timer.collect > 0 else math.nan,
        "update_s_per_rollout": (wall - timer.collect) / rollouts,
    }


def measure_bare_physics(seconds: float, n_data: int = VECTOR_ENVS) -> dict[str, Any]:
    """The ceiling of any engine: control steps/s of bare ``mj_step(nstep=frame_skip)`` on ``n_data``
    MjData of the standing robot, stepped in one thread, then split over one thread per usable core
    (no env Python at all), and the ratio: the physics' own thread scaling on this machine."""
    model = mujoco.MjModel.from_xml_path(C.SCENE_XML)
    datas = []
    for _ in range(n_data):
        d = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, d, 0)
        datas.append(d)
    frame_skip, cores = 10, usable_cores()

    def run(block: list, steps: int) -> None:
        for _ in range(steps):
            for d in block:
                mujoco.mj_step(model, d, nstep=frame_skip)

    def rate(n_threads: int, steps: int) -> float:
        blocks = [datas[i::n_threads] for i in range(n_threads)]
        threads = [threading.Thread(target=run, args=(b, steps)) for b in blocks]
        t0 = time.perf_counter()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        return n_data * steps / (time.perf_counter() - t0)

    one = many = 0.0
    t_end = time.perf_counter() + seconds
    while one == 0.0 or time.perf_counter() < t_end:  # best of rounds, each thread count in turn
        one, many = max(one, rate(1, RAW_STEPS)), max(many, rate(cores, RAW_STEPS))
    return {"n_data": n_data, "threads": cores, "one_thread": one, "all_threads": many, "scaling": many / one}
