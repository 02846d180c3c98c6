"""The one episode runner: policies built from their specs, episodes side by side, tasks sharded.

:func:`run_episodes` runs a list of episodes on N envs side by side in one process (one batched
``predict`` per control step, the physics in threads) and measures each with
:class:`~biped_slope_env.eval.metrics.EpisodeMeter`; :func:`run_episode` is one of them;
:func:`run_tasks` groups a job's episodes by policy and variant, ``EPISODE_BATCH`` at a time, and
shards the groups over processes or Ray (:mod:`biped_slope_env.eval.distributed`). Every job
(``evaluate``, ``benchmark``, ``robustness``, ``hard``, ``envelope``, ``sweep``) runs its episodes here.
"""

from __future__ import annotations

import inspect
import json
import math
import sys
from collections import OrderedDict
from collections.abc import Iterable, Sequence
from typing import Any, NamedTuple

import gymnasium as gym
import numpy as np

from biped_slope_env.envs.biped_slope_gait_v0 import BipedSlopeGaitEnv
from biped_slope_env.envs.biped_slope_v0 import BipedSlopeEnv
from biped_slope_env.errors import UsageError
from biped_slope_env.eval.checks import check_backend
from biped_slope_env.eval.distributed import parallel_map
from biped_slope_env.eval.metrics import MIN_COT_DISTANCE, EpisodeMeter
from biped_slope_env.eval.report import jsonable
from biped_slope_env.model import motor
from biped_slope_env.policies.registry import NAMED_POLICIES, make_policy, policy_key, resolve
from biped_slope_env.sim import fixed_order
from biped_slope_env.validation import check_int
from biped_slope_env.vector.engine import EnvSteps, EnvThreads, stepped_bare, usable_cores


def run_episode(
    env: gym.Env,
    policy,
    slope_deg: float | None,
    cross_slope_deg: float,
    seed: int,
    steps: int,
    success_distance: float,
    reset_options: dict[str, Any] | None = None,
    hooks: EpisodeHooks | None = None,
) -> dict[str, Any]:
    """Run one episode of at most ``steps`` control steps on the given slope and measure it.

    ``policy`` has the SB3 ``predict(obs, state, episode_start, deterministic)`` interface and gets
    ``episode_start=True`` on the first observation. Returns the record documented in ``DEFINITIONS``.
    The env is reset with ``reset_options`` if given (e.g. a ramps ``profile``; ``slope_deg`` and
    ``cross_slope_deg`` then only label the record), else with the slope and cross slope; a
    ``slope_deg`` of None leaves the slope to the env (on ramps: a profile drawn from its kwargs).
    On ramps the record also holds the episode's ``profile``. ``hooks`` as for :func:`run_episodes`.
    (:func:`run_episodes` with one env.)
    """
    job = (slope_deg, cross_slope_deg, seed, reset_options)
    return run_episodes([env], policy, [job], steps, success_distance, hooks=hooks)[0]


class EpisodeHooks:
    """What a job adds to the loop of :func:`run_episodes`, as SB3's callbacks add to its training loop.

    Override the methods a job needs; each is a no-op here. Every method runs in the calling thread,
    row after row, and gets the :class:`Episode` of its env (``ep.env``, ``ep.row``, ``ep.job``,
    ``ep.seed``, ``ep.t`` the control steps taken, ``ep.info`` the last ``info``). A method returning
    ``False`` ends its episode (``end_reason`` "stopped", unless a fall, a truncation or ``steps`` ended
    it at the same step); anything else lets it go on. The arrays passed are the runner's buffers:
    copy what is kept.
    """

    def on_reset(self, ep: Episode, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray | None:
        """After the env's reset, before the first ``predict`` and before the meter starts: may change
        the start on the simulator (a pose) and return the observation that replaces ``obs``."""
        return None

    def before_step(self, ep: Episode, obs: np.ndarray, action: np.ndarray) -> bool | None:
        """After the batched ``predict`` of step ``ep.t`` (from 0), before the env steps: may act on the
        simulator for the step (a push) or read the policy's state for it; ``False`` ends the episode
        without the step."""
        return None

    def on_step(
        self,
        ep: Episode,
        obs: np.ndarray,
        action: np.ndarray,
        reward: float,
        terminated: bool,
        truncated: bool,
        info: dict[str, Any],
    ) -> bool | None:
        """After the env's step (``ep.t`` steps taken), with what ``env.step`` returned; ``False`` ends
        the episode after it."""
        return None

    def on_end(self, ep: Episode, record: dict[str, Any]) -> None:
        """When the episode has ended, before the env takes the next job: its record (in the env's last
        state, e.g. to render it)."""


class Episode:
    """One env of :func:`run_episodes` and the episode it is running (what :class:`EpisodeHooks` get).

    ``row``: the env's index in ``envs`` (its row of the batched observations and actions); ``job``:
    the index of the episode running (None when idle); ``slope``, ``cross``, ``seed``: its job; ``t``:
    control steps taken; ``info``: the last ``info`` (the reset's, then each step's); ``meter``: its
    :class:`~biped_slope_env.eval.metrics.EpisodeMeter`.
    """

    def __init__(self, env: gym.Env, row: int = 0):
        self.env, self.row = env, row
        self.job: int | None = None  # index of the episode running, None when idle
        self.last: tuple | None = None  # what the step just taken returned, for EpisodeHooks.on_step

    def start(
        self,
        job: int,
        slope: float | None,
        cross: float,
        seed: int,
        options: dict[str, Any] | None = None,
        hooks: EpisodeHooks | None = None,
        measure: bool = True,
    ) -> np.ndarray:
        self.job, self.slope, self.cross, self.seed = job, slope, cross, seed
        if options is None:
            options = {"cross_slope_deg": cross}
            if slope is not None:
                options["slope_deg"] = slope
        obs, info = self.env.reset(seed=int(seed), options=options)
        self.drawn, self.insufficient = info.get("randomization"), info.get("friction_insufficient")
        self.command = info.get("command_speed_mps")
        self.profile = info.get("profile")
        self.meter = EpisodeMeter(self.env) if measure else None
        self.ret, self.info, self.end_reason, self.done, self.t = 0.0, info, "time_limit", False, 0
        if hooks is not None:
            changed = hooks.on_reset(self, obs, info)
            if changed is not None:
                obs = changed
        if self.meter is not None:
            self.meter.start()
        return obs

    def take(self, result: tuple, steps: int) -> np.ndarray:
        """Account for one step's ``(obs, reward, terminated, truncated, info)``; returns its obs."""
        obs, reward, terminated, truncated, info = result
        self.last = result
        self.t += 1
        self.ret += float(reward)
        if self.meter is not None:
            self.meter.step(info)
        self.info = info
        if terminated:
            self.end_reason, self.done = str(info["termination_reason"]), True
        elif truncated:
            self.end_reason, self.done = str(info.get("truncation_reason") or "time_limit"), True
        elif self.t >= steps:
            self.done = True
        return obs

    def stop(self) -> None:
        """End the episode here (a hook's ``False``), unless it has ended already."""
        if not self.done:
            self.end_reason, self.done = "stopped", True

    def record(self, steps: int, success_distance: float) -> dict[str, Any]:
        if self.meter is None:  # not measured: what the episode was and how it ended
            return {
                "slope_deg": None if self.slope is None else float(self.slope),
                "cross_slope_deg": float(self.cross),
                "seed": int(self.seed),
                "steps": self.t,
                "end_reason": self.end_reason,
                "return": self.ret,
            }
        meter, end_reason = self.meter, self.end_reason
        duration = meter.steps * meter.dt
        distance = float(self.info["distance"])
        fell = end_reason in ("tilt", "height", "contact")
        weight_distance = meter.mass * meter.g * distance
        cot_ok = distance >= MIN_COT_DISTANCE
        margins = np.array(meter.margins)  # the min and the 5th percentile: a zero as +0.0 (fixed_order)
        rms = np.sqrt(meter.torque_sq / max(meter.steps, 1))
        rec = {
            "slope_deg": None if self.slope is None else float(self.slope),
            "cross_slope_deg": float(self.cross),
            "seed": int(self.seed),
            "steps": meter.steps,
            "duration_s": duration,
            "distance_m": distance,
            "mean_speed_mps": distance / duration if duration > 0 else 0.0,
            "fell": fell,
            "end_reason": end_reason,
            "success": end_reason == "time_limit" and meter.steps == steps and distance >= success_distance,
            "heading_drift_deg": meter.heading_drift_deg(),
            "cop_margin_min_m": fixed_order.minimum(meter.margins) if len(margins) else None,
            "cop_margin_mean_m": fixed_order.mean(meter.margins) if len(margins) else None,
            "cop_margin_p05_m": float(np.percentile(margins, 5)) + 0.0 if len(margins) else None,
            "positive_work_j": meter.work_pos,
            "cost_of_transport": meter.work_pos / weight_distance if cot_ok else None,
            "cost_of_transport_abs": meter.work_abs / weight_distance if cot_ok else None,
            "saturation_fraction": meter.saturated / max(meter.steps, 1),
            "return": self.ret,
            "winding_temp_max_c": meter.winding_max if math.isfinite(meter.winding_max) else None,
            "winding_temp_end_c": meter.winding_end,
            "rms_torque_normalised": rms.tolist(),
            "rms_torque_over_continuous": float(rms.max() * motor.PEAK_FACTOR),
            "friction_insufficient": None if self.insufficient is None else bool(self.insufficient),
            "randomization": jsonable(self.drawn) if self.drawn is not None else None,
            **({} if self.command is None else {"command_speed_mps": float(self.command)}),
        }
        if self.profile is not None:
            rec["profile"] = self.profile
        return rec


def run_episodes(
    envs: Sequence[gym.Env],
    policy,
    jobs: Iterable[tuple],
    steps: int,
    success_distance: float,
    n_threads: int = 1,
    hooks: EpisodeHooks | None = None,
    measure: bool = True,
) -> list[dict[str, Any]]:
    """Run the episodes ``jobs`` (slope [deg] or None, cross slope [deg], seed[, reset options]) side
    by side on ``envs``.

    Each env runs one episode at a time, taking the next job when its episode ends; every control step,
    one batched ``policy.predict`` on the observations of all the envs (``episode_start`` true on a
    row's first observation of an episode; an idle row's action is not used), then the running envs
    step, in ``n_threads`` threads (the vector engine's step loop,
    :class:`biped_slope_env.vector.engine.EnvSteps`: by phases where the envs allow it). Each episode is what
    :func:`run_episode` alone gives for its job (the env reset with the job's seed, the policy's row
    restarted): bit for bit for a policy whose rows are independent (the analytic controllers, and a
    saved network, whose forward pass runs on fixed blocks of rows). Returns the records in job order.

    ``hooks`` (:class:`EpisodeHooks`) see every reset, step and end, may act before a step and may end
    an episode; ``jobs`` may be an iterator (drawn one job at a time, when an env is free).
    ``measure=False`` leaves the meter out (a job that times the env itself): the records then hold
    only the job, ``steps``, ``end_reason`` and ``return``.
    """

    rows = [Episode(env, i) for i, env in enumerate(envs)]
    records: dict[int, dict[str, Any]] = {}
    pending = iter(enumerate(jobs))
    obs = np.zeros((len(rows), *envs[0].observation_space.shape))
    starts = np.zeros(len(rows), dtype=bool)

    def next_job(i: int) -> None:
        job = next(pending, None)
        rows[i].job = None
        if job is not None:
            obs[i] = rows[i].start(job[0], *job[1], hooks=hooks, measure=measure)
            starts[i] = True

    for i in range(len(rows)):
        next_job(i)
    threads = EnvThreads(len(rows), min(n_threads, len(rows)))
    # Stepped without the wrappers that only keep books (the episodes' length is this loop's); reset
    # through them (rows[i].env).
    loop = EnvSteps([stepped_bare(env, steps + 1) for env in envs], threads)
    actions = np.zeros((len(rows), *envs[0].action_space.shape))

    try:
        while any(r.job is not None for r in rows):
            actions[:] = policy.predict(obs, state=None, episode_start=starts.copy(), deterministic=True)[0]
            starts[:] = False
            if hooks is not None:
                for i, r in enumerate(rows):
                    if r.job is not None and hooks.before_step(r, obs[i], actions[i]) is False:
                        r.stop()
            results = loop.step(actions, [r.job is not None and not r.done for r in rows])
            for i, r in enumerate(rows):
                if r.job is None:
                    continue
                if results[i] is not None:
                    obs[i] = r.take(results[i], steps)
                if hooks is not None and r.last is not None:
                    if hooks.on_step(r, obs[i], actions[i], *r.last[1:]) is False:
                        r.stop()
                    r.last = None
                if r.done:
                    rec = r.record(steps, success_distance)
                    if hooks is not None:
                        hooks.on_end(r, rec)
                    records[r.job] = rec
                    next_job(i)
    finally:
        threads.close()
    return [records[k] for k in range(len(records))]


# The episode length is set by run_episode's loop; the env's own time limit is moved out of the way.
NO_TIME_LIMIT = 2**31 - 1


def build_policy(spec: str, env_kwargs: dict[str, Any] | None = None) -> tuple[gym.Env, Any]:
    """(env, policy) for a policy spec: "cop", "cop_fast", "hold", "zero" or the path of a trained model.

    ``env_kwargs`` (e.g. ``{"randomization": "default"}``) go to the env on top of its defaults (for
    a trained model: on top of the kwargs it was trained with, except that a model trained with
    randomisation is evaluated without it unless ``env_kwargs`` asks for it: every policy meets the
    same env).
    """
    envs, policy = build_policy_envs(spec, env_kwargs, 1)
    return envs[0], policy


def build_policy_envs(spec: str, env_kwargs: dict[str, Any] | None, n: int) -> tuple[list[gym.Env], Any]:
    """``n`` envs (as :func:`build_policy` makes them) and one policy for the batch of their observations
    (:func:`~biped_slope_env.policies.registry.make_policy`: a saved model is loaded once per process)."""
    env_kwargs = dict(env_kwargs or {})
    if spec in NAMED_POLICIES:
        envs = [gym.make("BipedSlope-v0", max_episode_steps=NO_TIME_LIMIT, **env_kwargs) for _ in range(n)]
        return envs, make_policy(spec, envs[0])
    import torch

    torch.set_num_threads(1)
    policy = make_policy(spec)  # a SavedPolicy: the env it was trained on comes with it
    # The world is the job's: what the model was trained on (randomisation, terrain, reward weights,
    # the training slope ranges, start temperatures) is set back to the env's defaults unless the job
    # sets it.
    for name in WORLD_KWARGS:
        if name in policy.env_kwargs:
            env_kwargs.setdefault(name, _ENV_DEFAULTS[name])
    # So is the physics a model was trained on (a cheaper training physics: timestep, frame_skip): every
    # figure comes from the default physics unless the job sets one.
    for name, default in PHYSICS_DEFAULTS.items():
        if name in policy.env_kwargs:
            env_kwargs.setdefault(name, default)
    # A model trained at a commanded speed runs at one command: the job's (``command_speed_mps``), else
    # the top of its training range, the command its README documents.
    command = env_kwargs.pop("command_speed_mps", None)
    trained = policy.env_kwargs.get("command_speed_range")
    if command is not None and trained is None:
        raise UsageError(f"{spec!r} was not trained at a commanded speed; drop the command speed")
    if trained is not None:
        v = float(trained[1]) if command is None else float(command)
        env_kwargs["command_speed_range"] = (v, v)
    return [policy.make_env(max_episode_steps=NO_TIME_LIMIT, **env_kwargs) for _ in range(n)], policy


# Each world field's default, BipedSlope-v0's World then BipedSlopeGait-v0's GaitWorld (envs.world).
_ENV_DEFAULTS = {
    name: d for cls in (BipedSlopeEnv, BipedSlopeGaitEnv) for name, d in cls.WORLD.defaults().items()
}
WORLD_KWARGS = tuple(_ENV_DEFAULTS)
"""The env arguments that describe the world rather than the policy's env (its spaces, base controller
and rates), the fields of the envs' World dataclasses: an evaluation runs every policy in the same world."""
PHYSICS_DEFAULTS = {
    name: inspect.signature(BipedSlopeEnv.__init__).parameters[name].default
    for name in ("timestep", "frame_skip")
}
"""The physics' env arguments and their defaults (1 ms, 10 steps per control step): an evaluation runs a
model trained on another physics (``configs/ppo_loco_governor25_2ms.yaml``) on the default one."""


# (envs, policy) of this process, by (spec, env kwargs, number of envs); the few most recent are kept,
# since a job's tasks come grouped by policy and variant.
_CACHE: OrderedDict[tuple, tuple[list[gym.Env], Any]] = OrderedDict()


_CACHE_SIZE = 4


EPISODE_BATCH = 8  # episodes run side by side in one process by run_tasks (run_episodes)


def cached_policy(spec: str, env_kwargs: dict[str, Any] | None = None) -> tuple[gym.Env, Any]:
    """:func:`build_policy`, built once per process for each (spec, env kwargs)."""
    envs, policy = cached_policy_envs(spec, env_kwargs, 1)
    return envs[0], policy


def cached_policy_envs(spec: str, env_kwargs: dict[str, Any] | None, n: int) -> tuple[list[gym.Env], Any]:
    """:func:`build_policy_envs`, built once per process for each (spec, env kwargs, n)."""
    key = (spec, json.dumps(env_kwargs or {}, sort_keys=True), n, *policy_key(spec))
    if key in _CACHE:
        _CACHE.move_to_end(key)
        return _CACHE[key]
    _CACHE[key] = build_policy_envs(spec, env_kwargs, n)
    while len(_CACHE) > _CACHE_SIZE:
        _, (envs, _) = _CACHE.popitem(last=False)
        for env in envs:
            env.close()
    return _CACHE[key]


def _episodes_task(
    spec: str,
    jobs: list[tuple[float, float, int]],
    seconds: float,
    success_distance: float,
    env_kwargs: dict[str, Any] | None = None,
    n_threads: int = 1,
) -> list[dict[str, Any]]:
    """The episodes ``jobs`` (slope, cross slope, seed, reset options) of one policy and variant,
    side by side (:func:`run_episodes`)."""
    envs, policy = cached_policy_envs(spec, env_kwargs, len(jobs))
    steps = max(1, int(round(seconds / envs[0].unwrapped.dt)))
    records = run_episodes(envs, policy, jobs, steps, success_distance, n_threads=n_threads)
    for rec in records:
        if not (env_kwargs and env_kwargs.get("randomization")):
            rec["randomization"] = None  # nominal values only: left out of the records
    return [{"policy": spec, **rec} for rec in records]


class Task(NamedTuple):
    """One episode for :func:`run_tasks`: the policy spec, the slope along the walk and across it [deg]
    (``slope_deg`` None: the env draws it, e.g. a ramps profile), the reset seed, the env kwargs on top of
    the policy's env (the world: randomisation, terrain, command; None: the defaults) and the reset
    options (:func:`run_episode`'s ``reset_options``). A plain tuple in this order is accepted too."""

    policy: str
    slope_deg: float | None
    cross_slope_deg: float
    seed: int
    env_kwargs: dict[str, Any] | None = None
    options: dict[str, Any] | None = None


def run_tasks(
    tasks: Sequence[Task | tuple],
    seconds: float,
    success_distance: float,
    workers: int = 1,
    desc: str = "episodes",
    backend: str = "auto",
    address: str | None = None,
    batch: int = EPISODE_BATCH,
) -> list[dict[str, Any]]:
    """Run the episodes ``tasks`` (:class:`Task`) with a progress bar.

    Consecutive tasks of the same policy and env kwargs run ``batch`` at a time side by side
    (:func:`run_episodes`: one batched policy forward per control step, the physics in threads when
    the episodes run in this process); the batches are sharded over ``workers`` on ``backend``
    (:func:`biped_slope_env.distributed.parallel_map`: "auto" = local processes, or Ray with an address).
    Each episode depends only on its task (the env is reset with the seed, the policy's row with
    ``episode_start``), so the records do not depend on the backend, the number of workers or the
    batch (``SavedPolicy.predict`` runs a network on fixed blocks of rows). Returned in task order.
    """
    from tqdm.auto import tqdm

    check_int("workers", workers, 1)
    check_int("batch", batch, 1)
    groups: list[tuple[str, dict[str, Any] | None, list[tuple[float, float, int]]]] = []
    for t in tasks:
        if not isinstance(t, Task):
            if not isinstance(t, tuple) or len(t) not in (4, 5, 6):
                raise ValueError(
                    "a task is a Task (spec, slope, cross slope, seed[, env kwargs[, reset options]]), "
                    f"got {t!r}"
                )
            t = Task(*t)
        spec, slope, cross, seed, kwargs, options = t
        size = batch if resolve(spec).kind.batched else 1  # a policy of one env runs its episodes alone
        if not groups or groups[-1][:2] != (spec, kwargs) or len(groups[-1][2]) >= size:
            groups.append((spec, kwargs, []))
        groups[-1][2].append((slope, cross, seed, options))
    # The physics of a batch in threads only where the batches run in this process, one at a time.
    threads = usable_cores() if check_backend(backend, workers, address) == "serial" else 1
    args = [(spec, jobs, seconds, success_distance, kw, threads) for spec, kw, jobs in groups]
    sizes = [len(a[1]) for a in args]
    with tqdm(total=len(tasks), desc=desc, unit="ep", file=sys.stderr) as bar:
        try:
            done = iter(sizes)  # results arrive in order on the serial backend; elsewhere roughly
            out = parallel_map(
                _episodes_task,
                args,
                workers=workers,
                address=address,
                backend=backend,
                progress=lambda n: bar.update(next(done, 0) * n),
            )
        except ImportError as e:  # Ray asked for but not installed: the message says how to install it
            raise UsageError(str(e)) from None
    return [rec for records in out for rec in records]
