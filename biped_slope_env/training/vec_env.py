"""``BatchedSubprocVecEnv``: SB3's SubprocVecEnv with several envs per worker process.

SB3's ``SubprocVecEnv`` runs one env per process and exchanges one pair of pipe messages per env and
step. With a 300-400 us env step, that exchange (pickling, two process wake-ups) costs about as much as
the step itself, and with more processes than cores they also preempt each other. Here ``n_workers``
processes each step a contiguous block of the envs in a loop and answer with one message per block, so
the exchange is paid once per worker and step (``biped-slope bench-speed`` measures both).

Semantics are SubprocVecEnv's, env by env: the same auto-reset (``terminal_observation`` and
``TimeLimit.truncated`` in the info, the reset info in ``reset_infos``), the same seeding
(``seed(s)`` gives env ``i`` the seed ``s + i``), options, ``get_attr``/``set_attr``/``env_method``
with indices, rewards and dones stacked as NumPy arrays; a run on it equals a run on SubprocVecEnv
with the same seeds (``tests/test_vec_env.py``).
"""

from __future__ import annotations

import multiprocessing as mp
import warnings
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import CloudpickleWrapper, VecEnv, VecEnvIndices
from stable_baselines3.common.vec_env.subproc_vec_env import _stack_obs


def _worker(remote, parent_remote, env_fns_wrapper: CloudpickleWrapper) -> None:  # noqa: C901
    from stable_baselines3.common.env_util import is_wrapped
    from stable_baselines3.common.vec_env.patch_gym import _patch_env

    parent_remote.close()
    envs = [_patch_env(fn()) for fn in env_fns_wrapper.var]
    reset_infos: list[dict[str, Any]] = [{} for _ in envs]
    while True:
        try:
            cmd, data = remote.recv()
            if cmd == "step":
                out = []
                for i, (env, action) in enumerate(zip(envs, data, strict=True)):
                    observation, reward, terminated, truncated, info = env.step(action)
                    done = terminated or truncated
                    info["TimeLimit.truncated"] = truncated and not terminated
                    if done:
                        info["terminal_observation"] = observation
                        observation, reset_infos[i] = env.reset()
                    out.append((observation, reward, done, info, reset_infos[i]))
                remote.send(out)
            elif cmd == "reset":
                out = []
                for i, (env, seed, options) in enumerate(zip(envs, *data, strict=True)):
                    maybe_options = {"options": options} if options else {}
                    observation, reset_infos[i] = env.reset(seed=seed, **maybe_options)
                    out.append((observation, reset_infos[i]))
                remote.send(out)
            elif cmd == "render":
                remote.send([env.render() for env in envs])
            elif cmd == "close":
                for env in envs:
                    env.close()
                remote.close()
                break
            elif cmd == "get_spaces":
                remote.send((envs[0].observation_space, envs[0].action_space))
            elif cmd == "env_method":
                local, (name, args, kwargs) = data
                remote.send([envs[i].get_wrapper_attr(name)(*args, **kwargs) for i in local])
            elif cmd == "get_attr":
                local, name = data
                remote.send([envs[i].get_wrapper_attr(name) for i in local])
            elif cmd == "has_attr":
                ok = True
                for env in envs:
                    try:
                        env.get_wrapper_attr(data)
                    except AttributeError:
                        ok = False
                remote.send(ok)
            elif cmd == "set_attr":
                local, (name, value) = data
                for i in local:
                    setattr(envs[i], name, value)
                remote.send(None)
            elif cmd == "is_wrapped":
                local, wrapper_class = data
                remote.send([is_wrapped(envs[i], wrapper_class) for i in local])
            else:
                raise NotImplementedError(f"`{cmd}` is not implemented in the worker")
        except (EOFError, KeyboardInterrupt):
            break


def split_envs(n_envs: int, n_workers: int) -> list[range]:
    """Contiguous blocks of env indices, one per worker, sizes differing by at most one."""
    if isinstance(n_envs, bool) or not isinstance(n_envs, int) or n_envs < 1:
        raise ValueError(f"need at least one env, got {n_envs!r}")
    if isinstance(n_workers, bool) or not isinstance(n_workers, int) or not 1 <= n_workers <= n_envs:
        raise ValueError(f"n_workers must be an integer in [1, n_envs = {n_envs}], got {n_workers!r}")
    q, r = divmod(n_envs, n_workers)
    blocks, lo = [], 0
    for w in range(n_workers):
        hi = lo + q + (w < r)
        blocks.append(range(lo, hi))
        lo = hi
    return blocks


class BatchedSubprocVecEnv(VecEnv):
    """``len(env_fns)`` envs in ``n_workers`` processes (contiguous blocks; see the module docstring).

    ``start_method``: multiprocessing's, default forkserver where available (as SubprocVecEnv).
    """

    def __init__(
        self,
        env_fns: Sequence[Callable[[], gym.Env]],
        n_workers: int = 2,
        start_method: str | None = None,
    ):
        self.waiting = False
        self.closed = False
        env_fns = list(env_fns)
        self.blocks = split_envs(len(env_fns), n_workers)
        self._where = [(w, i) for w, b in enumerate(self.blocks) for i in range(len(b))]
        if start_method is None:
            start_method = "forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn"
        ctx = mp.get_context(start_method)
        self.remotes, self.work_remotes = zip(*[ctx.Pipe() for _ in self.blocks], strict=True)
        self.processes = []
        for work_remote, remote, block in zip(self.work_remotes, self.remotes, self.blocks, strict=True):
            args = (work_remote, remote, CloudpickleWrapper([env_fns[i] for i in block]))
            process = ctx.Process(target=_worker, args=args, daemon=True)
            process.start()
            self.processes.append(process)
            work_remote.close()
        self.remotes[0].send(("get_spaces", None))
        observation_space, action_space = self.remotes[0].recv()
        super().__init__(len(env_fns), observation_space, action_space)

    @property
    def n_workers(self) -> int:
        return len(self.blocks)

    def step_async(self, actions: np.ndarray) -> None:
        for remote, block in zip(self.remotes, self.blocks, strict=True):
            remote.send(("step", [actions[i] for i in block]))
        self.waiting = True

    def step_wait(self):
        results = [r for remote in self.remotes for r in remote.recv()]
        self.waiting = False
        obs, rews, dones, infos, self.reset_infos = zip(*results, strict=True)
        return _stack_obs(obs, self.observation_space), np.stack(rews), np.stack(dones), infos

    def reset(self):
        for remote, block in zip(self.remotes, self.blocks, strict=True):
            remote.send(("reset", ([self._seeds[i] for i in block], [self._options[i] for i in block])))
        results = [r for remote in self.remotes for r in remote.recv()]
        obs, self.reset_infos = zip(*results, strict=True)
        self._reset_seeds()
        self._reset_options()
        return _stack_obs(obs, self.observation_space)

    def close(self) -> None:
        if self.closed:
            return
        if self.waiting:
            for remote in self.remotes:
                remote.recv()
        for remote in self.remotes:
            remote.send(("close", None))
        for process in self.processes:
            process.join()
        for remote in self.remotes:
            remote.close()
        self.closed = True

    def get_images(self) -> Sequence[np.ndarray | None]:
        if self.render_mode != "rgb_array":
            warnings.warn(
                f"The render mode is {self.render_mode}, but this method assumes it is `rgb_array` to "
                "obtain images.",
                stacklevel=2,
            )
            return [None] * self.num_envs
        for remote in self.remotes:
            remote.send(("render", None))
        return [img for remote in self.remotes for img in remote.recv()]

    def has_attr(self, attr_name: str) -> bool:
        for remote in self.remotes:
            remote.send(("has_attr", attr_name))
        return all([remote.recv() for remote in self.remotes])

    def _call(self, cmd: str, payload: Any, indices: VecEnvIndices) -> list[Any]:
        """Send ``cmd`` to the workers of ``indices`` (in order) and gather the answers in that order."""
        indices = list(self._get_indices(indices))
        per_worker: dict[int, list[int]] = {}
        for i in indices:
            w, local = self._where[i]
            per_worker.setdefault(w, []).append(local)
        for w, local in per_worker.items():
            self.remotes[w].send((cmd, (local, payload)))
        answers = {w: self.remotes[w].recv() for w in per_worker}
        if cmd == "set_attr":
            return []
        by_env = {}
        for w, local in per_worker.items():
            for li, value in zip(local, answers[w], strict=True):
                by_env[self.blocks[w][li]] = value
        return [by_env[i] for i in indices]

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        return self._call("get_attr", attr_name, indices)

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        self._call("set_attr", (attr_name, value), indices)

    def env_method(self, method_name: str, *method_args, indices: VecEnvIndices = None, **method_kwargs):
        return self._call("env_method", (method_name, method_args, method_kwargs), indices)

    def env_is_wrapped(self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None) -> list[bool]:
        return self._call("is_wrapped", wrapper_class, indices)
