"""N envs in one process, their physics stepped by a pool of threads.

``mujoco.mj_step`` releases the GIL, so threads that each step their own envs run the physics on
several cores at once, without the pickling and process wake-ups of a process per env. A BipedSlope env's
``step`` is three phases (``before_physics``: the action into ``ctrl``; ``physics``: ``mj_step(model,
data, nstep=frame_skip)``; ``after_physics``: sensors, checks, reward, info, observation), and the engine
runs them apart (:class:`EnvSteps`, the one step loop of every N-env path): each thread takes its
contiguous block of envs, runs every env's first phase, then the physics of the whole block with no
env Python between the ``mj_step`` calls, then every env's last phase. The envs of
:class:`BipedSlopeVecEnv`, :func:`make_vector_env` and training's threaded vec env have no wrapper: the
result is the step's, and the vector env keeps their time limit over the rows (:class:`RowTimeLimit`,
from each env's ``elapsed_steps``), their autoreset, and a training run's curriculum and episode
statistics (:class:`ThreadedVecEnv`'s books). An env with wrappers of its own (a user's ``gym.make``
env under ``TimeLimit``) has its own ``step`` return the result through them. Envs under a wrapper that
changes the action (:func:`phased`) are stepped whole instead, each block's ``env.step`` calls in its
thread. Either way every env is the ordinary single env, stepped exactly as it would be alone, so env
``i`` seeded ``s`` gives bit-identical observations and rewards to a single env seeded ``s`` with the
same actions (``tests/vector/``). Where every env is ``BipedSlope-v0``, or every env
``BipedSlopeResidual-v0`` with one ``residual_scale`` (``rows``, the default), the last phase of the
envs in a nominal episode on the plane runs as one array step over their rows
(:func:`~biped_slope_env.envs.rows.rows_of`: ``BaseRows``, ``ResidualRows``; the same bits), after all
the threads' physics.

- :class:`ThreadedVecEnv`: SB3's ``DummyVecEnv`` (auto-reset with ``terminal_observation`` and
  ``TimeLimit.truncated`` in the info, seeding ``seed(s)`` -> env ``i`` gets ``s + i``, options,
  ``get_attr``/``set_attr``/``env_method``) whose ``step`` runs the envs in the thread pool. Where it
  differs from ``DummyVecEnv``: the rewards are float64, the envs' own values, as ``SubprocVecEnv``
  stacks them (``DummyVecEnv`` rounds them into a float32 buffer), so that a run on it is the same run
  as on ``SubprocVecEnv``; a ``VecMonitor`` on top sums them into its float32 returns from float64, so
  its episode returns can differ from ``DummyVecEnv``'s in the last digits, and
  ``VecNormalize.get_original_reward()`` is float64. A wrong number of actions raises ``ValueError``
  and a scalar (or any non-sequence) ``TypeError``, as ``SyncVectorEnv`` does, before any env steps
  (``DummyVecEnv`` raises ``IndexError`` for too few after stepping the first envs, and drops extra
  ones).
- :class:`BipedSlopeVecEnv`: a ``ThreadedVecEnv`` of ``BipedSlope-v0`` or ``BipedSlopeResidual-v0``.
- :class:`ThreadedSyncVectorEnv`: Gymnasium's ``SyncVectorEnv`` (its autoreset modes) on the same
  threads; :func:`make_vector_env` is the ``vector_entry_point`` of both ids, so
  ``gym.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point", **kwargs)`` returns it.
"""

from __future__ import annotations

import copy
import functools
import os
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, SyncVectorEnv
from gymnasium.vector.utils import concatenate, iterate
from gymnasium.wrappers import OrderEnforcing, PassiveEnvChecker, RecordEpisodeStatistics, TimeLimit
from stable_baselines3.common.vec_env import DummyVecEnv
from stable_baselines3.common.vec_env.base_vec_env import VecEnvStepReturn

from biped_slope_env.envs.rows import rows_of
from biped_slope_env.model import constants as C
from biped_slope_env.validation import check_int

ENV_IDS = (
    "BipedSlope-v0",
    "BipedSlopeResidual-v0",
    "BipedSlopeGait-v0",
    "BipedSlopeLoco-v0",
    "BipedSlopeLoco-v1",
    "BipedSlopeLoco-v2",
)


def usable_cores() -> int:
    """The CPU cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def split_blocks(n_envs: int, n_blocks: int) -> list[range]:
    """Contiguous blocks of env indices, sizes differing by at most one."""
    q, r = divmod(n_envs, n_blocks)
    blocks, lo = [], 0
    for b in range(n_blocks):
        hi = lo + q + (b < r)
        blocks.append(range(lo, hi))
        lo = hi
    return blocks


class EnvThreads:
    """Runs a function on every block of env indices, each block in its own thread.

    ``n_threads`` (default: the usable cores, at most ``n_envs``) threads in all: the calling thread
    runs the first block, a pool of ``n_threads - 1`` the others.
    """

    def __init__(self, n_envs: int, n_threads: int | None = None):
        n_envs = check_int("num_envs", n_envs, 1)
        if n_threads is None:
            n_threads = min(n_envs, usable_cores())
        self.n_threads = check_int("n_threads", n_threads, 1, n_envs)
        self.blocks = split_blocks(n_envs, self.n_threads)
        self._pool = (
            ThreadPoolExecutor(self.n_threads - 1, thread_name_prefix="env") if self.n_threads > 1 else None
        )

    def run_blocks(self, fn: Callable[[range], None]) -> None:
        """Runs ``fn(block)`` for every block of env indices, each block in its own thread."""
        if self._pool is None:
            fn(self.blocks[0])
            return
        futures = [self._pool.submit(fn, b) for b in self.blocks[1:]]
        try:
            fn(self.blocks[0])
        finally:
            for f in futures:
                f.result()  # re-raises an env's exception here

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True)
            self._pool = None


# Wrappers that pass the action down unchanged and only act on what the env's step returns (or on
# reset): an env under them can be stepped by phases.
PHASE_WRAPPERS = (TimeLimit, OrderEnforcing, PassiveEnvChecker, RecordEpisodeStatistics)


def stepped_bare(env: gym.Env, max_steps: int) -> gym.Env:
    """The env to step where only bookkeeping wraps it (``OrderEnforcing``, ``PassiveEnvChecker`` and a
    ``TimeLimit`` of at least ``max_steps`` steps, by its spec, which the caller's episodes never
    reach): its core, whose step is the wrapped env's step; else ``env`` itself. The caller keeps
    resetting ``env``."""
    layer = env
    while isinstance(layer, gym.Wrapper):
        if isinstance(layer, TimeLimit):
            spec = layer.spec  # TimeLimit's spec carries its limit
            if spec is None or spec.max_episode_steps is None or spec.max_episode_steps < max_steps:
                return env
        elif not isinstance(layer, OrderEnforcing | PassiveEnvChecker):
            return env
        layer = layer.env
    return layer


def phased(envs: Sequence[gym.Env]) -> list[Any] | None:
    """The envs' cores (``env.unwrapped``) when every env can be stepped by phases, else None.

    An env can when its core has the three phases of a BipedSlope env's ``step``
    (``before_physics``, ``physics``, ``after_physics``) and every wrapper above it passes the action
    down unchanged: :data:`PHASE_WRAPPERS` and their subclasses (e.g. rl-zoo3's ``PatchedTimeLimit``),
    or a wrapper class with ``passes_action = True`` (the curricula of :mod:`biped_slope_env.wrappers`).
    """
    cores = []
    for env in envs:
        layer = env
        while isinstance(layer, gym.Wrapper):
            if not (isinstance(layer, PHASE_WRAPPERS) or getattr(type(layer), "passes_action", False)):
                return None
            layer = layer.env
        if not all(hasattr(layer, m) for m in ("before_physics", "physics", "after_physics", "take_step")):
            return None
        cores.append(layer)
    return cores


class EnvSteps:
    """One control step of N envs: the step loop of every N-env path (:class:`ThreadedVecEnv`,
    :class:`ThreadedSyncVectorEnv`, the evaluation runner's
    :func:`~biped_slope_env.eval.runner.run_episodes`).

    Each thread takes its block of envs. By phases (where :func:`phased` allows it and ``phases`` is
    true): every env's ``before_physics``, then the physics of the whole block with no env Python between
    the ``mj_step`` calls (``mj_step`` releases the GIL, so the other threads run meanwhile), then every
    env's ``after_physics``, whose result is the step's where the env has no wrapper, and is otherwise
    handed by its core to the env's own ``step`` (``take_step``), called through its wrappers as usual
    (a user's time limit, statistics or curriculum wrappers). Otherwise each env's whole
    ``step`` in its thread. Each env runs exactly the code of its own ``step``, in the same order, so env
    ``i`` is bit-identical to the single env either way (``tests/vector``). What a done env does next
    (autoreset, a new episode) is the caller's.

    With ``rows`` (the default) and every env ``BipedSlope-v0`` (or every env ``BipedSlopeResidual-v0``
    with one ``residual_scale``), the envs that are ``rows_ready()`` at a step (the plane, a nominal
    episode, the base observation) take their control (the clipped action, or the composed residual:
    the rows' ``controls``) straight into ``ctrl``, and their after-physics phase runs after all the
    threads' physics as one :class:`~biped_slope_env.envs.rows.BaseRows`
    (:class:`~biped_slope_env.envs.rows.ResidualRows`) step over their rows; each env's ``step`` then returns
    its row's result through its wrappers, as above (``tests/envs/test_rows.py``). ``row_steps`` counts
    the env steps that ran so.
    """

    def __init__(self, envs: Sequence[gym.Env], threads: EnvThreads, phases: bool = True, rows: bool = True):
        self.envs, self.threads = list(envs), threads
        self.cores = phased(self.envs) if phases else None
        # an env that is its core (no wrapper: the vector env keeps the time limit) takes its result as is
        self.bare = [e is c for e, c in zip(self.envs, self.cores, strict=True)] if self.cores else []
        # BipedSlope-v0's after-physics over the rows (envs.rows), where every core is that env
        self.rows = rows_of(self.cores) if rows and self.cores else None
        self.row_steps = 0  # env steps whose after-physics ran as rows (the rest: each env's own)

    @property
    def by_phases(self) -> bool:
        """Whether the envs step by phases (else each env's whole ``step``)."""
        return self.cores is not None

    def step(self, actions: Sequence[Any], active: Sequence[bool] | None = None) -> list[tuple | None]:
        """``(obs, reward, terminated, truncated, info)`` of every env (None where ``active`` is false:
        that env does not step)."""
        envs, cores = self.envs, self.cores
        out: list[tuple | None] = [None] * len(envs)
        if cores is None:

            def block(indices: range) -> None:  # this thread's block of envs, each stepped whole
                for i in indices:
                    if active is None or active[i]:
                        out[i] = envs[i].step(actions[i])

            self.threads.run_blocks(block)
            return out
        a = np.asarray(actions)
        if a.dtype.kind == "f" and not np.isfinite(a).all():  # the env's own error, before any env steps
            for i in np.flatnonzero(~np.isfinite(a.reshape(len(a), -1)).all(axis=1)):
                if active is None or active[i]:
                    cores[i].before_physics(actions[i])

        # The rows: the envs whose after-physics runs as array code (envs.rows), their actions clipped
        # at once (the env's own clip, elementwise: the same bits).
        fast, ctrl, rows = [False] * len(envs), None, self.rows
        if rows is not None and a.shape == (len(envs), C.N_ACTUATORS) and a.dtype.kind in "fiu":
            fast = [(active is None or active[i]) and c.rows_ready() for i, c in enumerate(cores)]
            if any(fast):
                ctrl = rows.controls(a)

        def after_rows(idx: list[int]) -> None:  # the after-physics of these envs as rows
            for i, result in zip(idx, rows.step(idx, ctrl[idx]), strict=True):
                if result is None:  # left to the env (a MuJoCo warning, a diverged state)
                    result = cores[i].resume_step(ctrl[i].tolist())
                else:
                    self.row_steps += 1
                out[i] = self._through_wrappers(i, result, actions[i])

        def phases(indices: range) -> None:  # this thread's block of envs, by phases
            mine = [i for i in indices if active is None or active[i]]
            for i in mine:
                if fast[i]:
                    cores[i].views.ctrl[:] = ctrl[i]
                else:
                    cores[i].before_physics(actions[i])
            for i in mine:  # no env Python between the mj_step calls
                cores[i].physics()
            for i in mine:
                if not fast[i]:
                    if rows is not None:
                        rows.stale[i] = True  # the env's own step: its state is read again
                    out[i] = self._through_wrappers(i, cores[i].after_physics(), actions[i])

        self.threads.run_blocks(phases)
        if ctrl is not None:  # after every thread's physics (measured: faster than a block's rows each)
            after_rows([i for i, f in enumerate(fast) if f])
        return out

    def _through_wrappers(self, i: int, result: tuple, action: Any) -> tuple:
        """Env ``i``'s step result as its wrappers return it: the core's result where the env has none,
        else the env's own ``step``, through its wrappers, to the result its core was handed."""
        if self.bare[i]:
            return result
        self.cores[i].take_step(result)
        return self.envs[i].step(action)


class RowTimeLimit:
    """A vector env's time limit over its rows: row ``i`` is truncated once its core has stepped
    ``max_episode_steps`` times since its reset (the core's ``elapsed_steps``), as Gymnasium's
    ``TimeLimit`` truncates one env; None: no limit (the envs keep their own). With a limit, a step
    before the vector env's first reset raises ``ResetNeeded``, as the envs' ``OrderEnforcing`` would."""

    def __init__(self, cores: Sequence[Any], max_episode_steps: int | None):
        self.cores = list(cores)
        limit = max_episode_steps
        self.max_episode_steps = None if limit is None else check_int("max_episode_steps", limit, 1)
        self.reset_done = False

    def check_reset(self) -> None:
        if self.max_episode_steps is not None and not self.reset_done:
            raise gym.error.ResetNeeded("reset the vector env before its first step")

    def truncated(self, i: int, truncated: bool) -> bool:
        """Row ``i``'s truncation after a step: the env's own, or the limit's."""
        limit = self.max_episode_steps
        return truncated or (limit is not None and self.cores[i].elapsed_steps >= limit)


class RowEpisodeStatistics:
    """Each row's episode return and length, written into the info of the step that ends its episode as
    ``info["episode"] = {"r", "l", "t"}``, as Gymnasium's ``RecordEpisodeStatistics`` writes it for one
    env (the same sum of the rewards as the env returns them, in order; ``t`` the episode's wall time
    [s]), which SB3 reads for ``rollout/ep_rew_mean``."""

    def __init__(self, n: int):
        self.returns, self.lengths, self.starts = [0.0] * n, [0] * n, [-1.0] * n

    def after_reset(self, i: int) -> None:
        self.returns[i], self.lengths[i], self.starts[i] = 0.0, 0, time.perf_counter()

    def after_step(self, i: int, reward: float, done: bool, info: dict[str, Any]) -> None:
        self.returns[i] += reward
        self.lengths[i] += 1
        if done:
            if "episode" in info:
                raise ValueError(f"env {i}'s info already has an 'episode' entry (its own statistics)")
            t = round(time.perf_counter() - self.starts[i], 6)
            info["episode"] = {"r": self.returns[i], "l": self.lengths[i], "t": t}
            self.starts[i] = time.perf_counter()


class ThreadedVecEnv(DummyVecEnv):
    """SB3's ``DummyVecEnv`` with ``step`` run by :class:`EnvThreads` (see the module docstring).

    ``ThreadedVecEnv(env_fns, n_threads=None)``: ``env_fns`` as for ``DummyVecEnv``; every env must be
    independent of the others (its own MjData), which holds for any env made by ``gym.make``.
    ``max_episode_steps``: the time limit of envs that have none of their own (the bare envs of
    :class:`BipedSlopeVecEnv`; :class:`RowTimeLimit`); None: the envs' own.

    The books a training run keeps, over the rows rather than per-env wrappers (training's threaded vec
    env, ``training.ppo.make_vec_env``): ``curriculum``, a curriculum of
    :mod:`biped_slope_env.wrappers.curriculum` over the ``num_envs`` rows (``SlopeRows``,
    ``CommandRows``: each env's reset options and level), and ``episode_statistics``
    (:class:`RowEpisodeStatistics`). Each is the same run as its wrapper on every env
    (``SlopeCurriculum``, ``CommandCurriculum``; ``RecordEpisodeStatistics``) would be, in the same
    order after the time limit. ``env_method`` and ``get_attr`` reach the curriculum as they would reach
    its wrappers: ``env_method`` of a name in its ``ROW_METHODS`` calls it for each index (and
    ``env_method("reset", ...)`` resets as the vector env does, with the curriculum's draw); ``get_attr``
    of a name in its ``ROW_ATTRS`` reads each index's entry, and of one in its ``SHARED_ATTRS``
    (``levels``) its value.
    """

    def __init__(
        self,
        env_fns: Sequence[Callable[[], gym.Env]],
        n_threads: int | None = None,
        phases: bool = True,
        rows: bool = True,
        max_episode_steps: int | None = None,
        curriculum: Any = None,
        episode_statistics: bool = False,
    ):
        env_fns = list(env_fns)
        self.threads = EnvThreads(len(env_fns), n_threads)
        super().__init__(env_fns)
        # The rewards as the envs return them (float64, as SubprocVecEnv stacks them; DummyVecEnv rounds
        # them to float32): a run on it is the same run as on SubprocVecEnv.
        self.buf_rews = np.zeros(self.num_envs, dtype=np.float64)
        self.steps = EnvSteps(self.envs, self.threads, phases, rows)
        self.time_limit = RowTimeLimit(self.envs, max_episode_steps)
        if curriculum is not None:
            if getattr(curriculum, "n", None) != self.num_envs:
                raise ValueError(
                    f"curriculum must have one row per env ({self.num_envs}), got "
                    f"{getattr(curriculum, 'n', None)} rows"
                )
            check = getattr(curriculum, "check_env", None)
            for env in self.envs if check is not None else ():
                check(env)
        self.curriculum = curriculum
        self.statistics = RowEpisodeStatistics(self.num_envs) if episode_statistics else None

    def _reset_row(self, i: int, seed: int | None = None, options: dict[str, Any] | None = None):
        """Env ``i``'s reset, with the curriculum's options and the statistics' books around it."""
        env, cur = self.envs[i], self.curriculum
        if cur is not None:
            options = cur.reset_options(i, env.unwrapped, seed, options)
        obs, info = env.reset(seed=seed, options=options) if options else env.reset(seed=seed)
        if cur is not None:
            cur.after_reset(i, info)
        if self.statistics is not None:
            self.statistics.after_reset(i)
        return obs, info

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list[Any]:
        cur = getattr(self, "curriculum", None)  # None while DummyVecEnv's __init__ runs
        if cur is not None and method_name in cur.ROW_METHODS:
            method = getattr(cur, method_name)
            return [method(i, *method_args, **method_kwargs) for i in self._get_indices(indices)]
        if cur is not None and method_name == "reset":
            return [self._reset_row(i, *method_args, **method_kwargs) for i in self._get_indices(indices)]
        return super().env_method(method_name, *method_args, indices=indices, **method_kwargs)

    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        cur = getattr(self, "curriculum", None)  # None while DummyVecEnv's __init__ runs
        if cur is not None and attr_name in cur.ROW_ATTRS:
            values = getattr(cur, attr_name)
            return [values[i].item() for i in self._get_indices(indices)]
        if cur is not None and attr_name in cur.SHARED_ATTRS:
            return [getattr(cur, attr_name)] * len(list(self._get_indices(indices)))
        return super().get_attr(attr_name, indices)

    @property
    def n_threads(self) -> int:
        return self.threads.n_threads

    def step_async(self, actions: np.ndarray) -> None:
        if not hasattr(actions, "__len__") or getattr(actions, "ndim", 1) == 0:  # as SyncVectorEnv
            raise TypeError(
                f"actions must be a sequence of one action per env, shape ({self.num_envs}, "
                f"*{self.action_space.shape}); got {type(actions).__name__} {actions!r}"
            )
        n = len(actions)
        if n != self.num_envs:
            raise ValueError(
                f"got {n} actions for {self.num_envs} envs: step needs one action per env, shape "
                f"({self.num_envs}, *{self.action_space.shape})"
            )
        self.time_limit.check_reset()
        self.actions = actions

    def reset(self):
        for i in range(self.num_envs):  # DummyVecEnv.reset, each env's reset through the books
            obs, self.reset_infos[i] = self._reset_row(i, self._seeds[i], self._options[i] or None)
            self._save_obs(i, obs)
        self._reset_seeds()  # seeds and options are used once
        self._reset_options()
        self.time_limit.reset_done = True
        return self._obs_from_buf()

    def step_wait(self) -> VecEnvStepReturn:
        envs, infos = self.envs, [{}] * self.num_envs
        rews, dones = self.buf_rews, self.buf_dones
        limit, cur, stats = self.time_limit, self.curriculum, self.statistics
        for i, (obs, reward, terminated, truncated, info) in enumerate(self.steps.step(self.actions)):
            rews[i] = reward
            truncated = limit.truncated(i, truncated)
            done = terminated or truncated
            if cur is not None:  # after the time limit, as the wrappers sit above the TimeLimit
                cur.after_step(i, envs[i].unwrapped, terminated, truncated, info)
            if stats is not None:
                stats.after_step(i, reward, done, info)
            dones[i] = done  # DummyVecEnv.step_wait's loop body, env i
            info["TimeLimit.truncated"] = truncated and not terminated
            if done:
                info["terminal_observation"] = obs
                obs, self.reset_infos[i] = self._reset_row(i)
            self._save_obs(i, obs)
            infos[i] = info
        self.buf_infos = infos  # a new list of the envs' new dicts each step: no copy needed
        return self._obs_from_buf(), np.copy(rews), np.copy(dones), list(infos)

    def close(self) -> None:
        super().close()
        self.threads.close()


def _check_env_id(env_id: Any) -> str:
    if env_id not in ENV_IDS:
        raise ValueError(f"env_id must be one of {ENV_IDS}, got {env_id!r}")
    return env_id


def bare_env(env_id: str, env_kwargs: dict[str, Any]) -> gym.Env:
    """The id's env with no wrapper, for a vector env that keeps its time limit (:class:`RowTimeLimit`)
    and its books. Without Gymnasium's passive env checker: every id passes the full checkers
    (``tests/envs/test_gym_api.py``)."""
    return gym.make(env_id, disable_env_checker=True, **env_kwargs).unwrapped


def _env_fns(env_id: str, num_envs: int, max_episode_steps: int | None, env_kwargs: dict[str, Any]):
    """The envs' makers and their time limit (``max_episode_steps``, else the id's registered one)."""
    fn = functools.partial(bare_env, _check_env_id(env_id), env_kwargs)
    limit = gym.spec(env_id).max_episode_steps if max_episode_steps is None else max_episode_steps
    return [fn] * check_int("num_envs", num_envs, 1), limit


class BipedSlopeVecEnv(ThreadedVecEnv):
    """``num_envs`` envs of ``env_id`` (``BipedSlope-v0`` or ``BipedSlopeResidual-v0``) in one process.

    ``BipedSlopeVecEnv(num_envs, env_id="BipedSlope-v0", seed=None, n_threads=None,
    max_episode_steps=None, **env_kwargs)``: each env is ``gym.make(env_id, **env_kwargs)`` (every
    keyword argument of the id: slopes, randomisation, ``residual_scale`` ...; ``max_episode_steps``
    defaults to the registration's). ``seed``: env ``i``'s first reset is seeded ``seed + i`` (SB3's
    ``VecEnv.seed``). ``n_threads``: threads stepping the physics, default the usable cores.
    ``phases``: step by phases (:class:`EnvSteps`, the default), or each env's whole ``step`` in a
    thread. ``rows``: ``BipedSlope-v0``'s after-physics phase over the rows (``envs.rows``; the default)
    or each env's own (the same bits).
    """

    def __init__(
        self,
        num_envs: int,
        env_id: str = "BipedSlope-v0",
        seed: int | None = None,
        n_threads: int | None = None,
        max_episode_steps: int | None = None,
        phases: bool = True,
        rows: bool = True,
        **env_kwargs: Any,
    ):
        if max_episode_steps is not None:
            check_int("max_episode_steps", max_episode_steps, 1)
        if seed is not None:
            check_int("seed", seed, 0)
        fns, limit = _env_fns(env_id, num_envs, max_episode_steps, env_kwargs)
        super().__init__(fns, n_threads=n_threads, phases=phases, rows=rows, max_episode_steps=limit)
        self.env_id = env_id
        if seed is not None:
            self.seed(seed)


class ThreadedSyncVectorEnv(SyncVectorEnv):
    """Gymnasium's ``SyncVectorEnv`` with ``step`` run by :class:`EnvThreads`, every autoreset mode.

    ``ThreadedSyncVectorEnv(env_fns, n_threads=None, **sync_vector_env_kwargs)``; ``max_episode_steps``
    as for :class:`ThreadedVecEnv`.
    """

    def __init__(
        self,
        env_fns: Sequence[Callable[[], gym.Env]],
        n_threads: int | None = None,
        phases: bool = True,
        rows: bool = True,
        max_episode_steps: int | None = None,
        **kwargs: Any,
    ):
        env_fns = list(env_fns)
        self.threads = EnvThreads(len(env_fns), n_threads)
        super().__init__(env_fns, **kwargs)
        self.steps = EnvSteps(self.envs, self.threads, phases, rows)
        self.time_limit = RowTimeLimit(self.envs, max_episode_steps)

    def reset(self, *, seed: Any = None, options: dict[str, Any] | None = None):
        out = super().reset(seed=seed, options=options)
        self.time_limit.reset_done = True
        return out

    def step(self, actions):
        self.time_limit.check_reset()
        mode = self.autoreset_mode
        try:
            actions = list(iterate(self.action_space, actions))
        except TypeError as e:  # a scalar or other non-iterable: what SyncVectorEnv raises
            raise TypeError(
                f"actions must be a batch of {self.num_envs} actions (batched action space "
                f"{self.action_space}); got {type(actions).__name__}: {e}"
            ) from None
        except (ValueError, IndexError, KeyError) as e:
            raise ValueError(
                f"actions do not fit the batched action space {self.action_space}: {e}"
            ) from None
        if len(actions) != self.num_envs:  # checked before any env steps
            raise ValueError(
                f"got {len(actions)} actions for {self.num_envs} envs: step needs one action per env "
                f"(batched action space {self.action_space})"
            )
        env_infos: list[dict[str, Any]] = [{}] * self.num_envs
        final: list[tuple[Any, dict[str, Any]] | None] = [None] * self.num_envs
        obs, rews, terms, truncs = self._env_obs, self._rewards, self._terminations, self._truncations

        if mode == AutoresetMode.DISABLED and self._autoreset_envs.any():  # before any env steps
            i = int(np.flatnonzero(self._autoreset_envs)[0])
            raise RuntimeError(f"env {i} is done: reset it before stepping (autoreset mode DISABLED)")
        resetting = mode == AutoresetMode.NEXT_STEP and self._autoreset_envs
        active = None if not np.any(resetting) else ~resetting
        results = self.steps.step(actions, active)
        for i in range(self.num_envs):  # SyncVectorEnv.step's loop body, env i
            if results[i] is None:  # NEXT_STEP: this env resets instead
                obs[i], env_infos[i] = self.envs[i].reset()
                rews[i], terms[i], truncs[i] = 0.0, False, False
                continue
            obs[i], rews[i], terms[i], truncs[i], env_infos[i] = results[i]
            truncs[i] = self.time_limit.truncated(i, truncs[i])
            if mode == AutoresetMode.SAME_STEP and (terms[i] or truncs[i]):
                final[i] = (obs[i], env_infos[i])
                obs[i], env_infos[i] = self.envs[i].reset()
        infos: dict[str, Any] = {}
        for i in range(self.num_envs):  # merged in env order, as SyncVectorEnv does
            if final[i] is not None:
                infos = self._add_info(infos, {"final_obs": final[i][0], "final_info": final[i][1]}, i)
            infos = self._add_info(infos, env_infos[i], i)
        self._observations = concatenate(self.single_observation_space, obs, self._observations)
        self._autoreset_envs = np.logical_or(terms, truncs)
        return (
            copy.deepcopy(self._observations) if self.copy else self._observations,  # as SyncVectorEnv
            np.copy(rews),
            np.copy(terms),
            np.copy(truncs),
            infos,
        )

    def close_extras(self, **kwargs: Any) -> None:
        super().close_extras(**kwargs)
        self.threads.close()


def make_vector_env(
    env_id: str,
    num_envs: int = 1,
    n_threads: int | None = None,
    max_episode_steps: int | None = None,
    autoreset_mode: str | AutoresetMode = AutoresetMode.NEXT_STEP,
    **env_kwargs: Any,
) -> ThreadedSyncVectorEnv:
    """``num_envs`` envs of ``env_id`` as a Gymnasium ``VectorEnv`` (:class:`ThreadedSyncVectorEnv`)."""
    fns, limit = _env_fns(env_id, num_envs, max_episode_steps, env_kwargs)
    try:
        autoreset_mode = AutoresetMode(autoreset_mode)
    except ValueError:
        allowed = [m.value for m in AutoresetMode]
        raise ValueError(f"autoreset_mode must be one of {allowed}, got {autoreset_mode!r}") from None
    return ThreadedSyncVectorEnv(
        fns, n_threads=n_threads, autoreset_mode=autoreset_mode, max_episode_steps=limit
    )


# The vector entry points of the ids (biped_slope_env/__init__.py registers them).
make_biped_slope_vector_env = functools.partial(make_vector_env, "BipedSlope-v0")
make_biped_slope_residual_vector_env = functools.partial(make_vector_env, "BipedSlopeResidual-v0")
make_biped_slope_gait_vector_env = functools.partial(make_vector_env, "BipedSlopeGait-v0")
make_biped_slope_loco_vector_env = functools.partial(make_vector_env, "BipedSlopeLoco-v0")
make_biped_slope_loco_v1_vector_env = functools.partial(make_vector_env, "BipedSlopeLoco-v1")
make_biped_slope_loco_v2_vector_env = functools.partial(make_vector_env, "BipedSlopeLoco-v2")
