"""``biped-slope evaluate``: run a policy on a grid of slopes, measure each episode, summarise with 95 % CIs.

    biped-slope evaluate --policy {cop,hold,zero,PATH} --slopes -5 0 5 [--cross-slopes 0] --episodes 10
                         --seconds 60 --seed 0 --json FILE [--md FILE] [--success-distance M]
                         [--randomization {default,TERM,...}] [--ramps LOW HIGH] [--workers N]
                         [--backend B] [--address ADDR]

``--ramps LOW HIGH`` replaces the slopes by ramps (``terrain="ramps"``): every episode walks a profile
of segments whose gradients the env draws from [LOW, HIGH] deg (seeded; lengths 0.3-1.0 m), one cell
per cross slope, labelled ``slope_deg`` null (``ramps`` in the table); each record holds its profile.

Every (slope, cross slope) pair of the grid gets ``--episodes`` episodes with the seeds ``seed, seed+1,
...`` (the seed draws the small initial root velocity; the same seeds on every cell and for every
policy). ``PATH`` is a model folder written by ``biped-slope train`` (``model.zip``, ``vecnormalize.pkl``,
``meta.json``); the env it was trained on (for a residual, ``BipedSlopeResidual-v0`` with its base
controller) is rebuilt from ``meta.json``. The policy sees only its observation; the measurements below
read the simulator.

Per episode (the keys of the JSON's ``episodes``; see ``DEFINITIONS``): distance along the slope,
mean speed, fall and why, heading drift, CoP margin to the support polygon, cost of transport, the
fraction of steps with a saturated actuator. Per cell (``summary``): success and fall rates with Wilson
95 % intervals, means with Student-t 95 % intervals.

Success: no fall, the full episode, and at least ``--success-distance`` along the slope; by default
0.6 m per 60 s (1 cm/s on average, the walking baseline's criterion), scaled linearly with ``--seconds``.

``--randomization`` turns on domain randomisation (``biped_slope_env.randomization``): ``default`` (every
term at its default range) or the names of terms, each at its default range; each episode's draw is in
its record (``randomization``, ``friction_insufficient``).

Episodes are independent (each reset with its seed). They run ``EPISODE_BATCH`` at a time side by
side in one process (:func:`run_episodes`: one batched policy forward per control step, the physics in
threads), and the batches are sharded over ``--workers``: local processes by default, Ray tasks with
``--backend ray`` or an ``--address`` / ``RAY_ADDRESS`` (:mod:`biped_slope_env.distributed`); the records
are the same on every backend and, for the analytic controllers, bit for bit those of one episode at a
time (a network's batched forward pass may differ in the last bits).

Cost of transport (mechanical, positive work only): ``CoT = W+ / (m g d)`` with ``W+`` the sum, over
control steps and the six drives, of ``max(tau_i * dq_i, 0)``, ``tau_i`` the drive's output torque
(constant over a control step) and ``dq_i`` the change of its motor-axis coordinate (the encoder angle:
a joint, or a hip tendon); ``m`` the robot's mass, ``g`` gravity and ``d`` the distance walked along
the slope. Negative work (braking) is not credited; ``cost_of_transport_abs`` counts it as positive.
The CoT is undefined (null) below 1 cm of progress. It is the work at the output shafts, not the
electrical energy (no winding losses).

Thermal load: the hottest winding over the episode (the env's two-node RE25 model, from ambient at
reset) and, per drive, the RMS of its torque over its peak torque; ``rms_torque_over_continuous`` is
the largest over the continuous rating (0.5 of the peak), > 1 meaning a drive above its continuous
torque on average.

:func:`run_episodes` is the one episode runner (:func:`run_episode` for one), shared with
``biped-slope benchmark``, ``robustness``, ``hard``, ``envelope`` and ``sweep`` through :func:`run_tasks`.
"""

from __future__ import annotations

import json
import math
import platform
import shlex
import sys
from collections import OrderedDict
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np

import biped_slope_env  # noqa: F401  (registers the env ids)
from biped_slope_env import constants as C
from biped_slope_env import motor
from biped_slope_env.errors import UsageError

NAMED_POLICIES = ("cop", "hold", "zero")
SUCCESS_SPEED = 0.01  # [m/s]: 0.6 m in 60 s, the success criterion of the walking baseline
LOADED_FOOT_FRACTION = 0.02  # a foot is in the support polygon when it carries > 2 % of the weight
MIN_COT_DISTANCE = 0.01  # [m]: below this forward distance the cost of transport is undefined (null)

DEFINITIONS = {
    "policy": "the policy spec: cop, hold, zero or the model folder (the benchmark's label)",
    "slope_deg": "gradient along the walking direction, positive uphill [deg]",
    "cross_slope_deg": "gradient across it, positive = left side higher [deg]",
    "seed": "reset seed of the episode (draws the small initial root velocity)",
    "steps": "control steps run (100 Hz by default)",
    "distance_m": "displacement of the robot's centre of mass along the slope's walking direction, at the "
    "end of the episode (info['distance']) [m]",
    "mean_speed_mps": "distance_m / duration_s [m/s]",
    "duration_s": "simulated time until the episode ended (fall, divergence or the time limit) [s]",
    "fell": "the env terminated the episode (a fall); a divergence is not a fall, nor a success",
    "end_reason": "'time_limit', a fall ('tilt', 'height', 'contact') or a divergence ('mujoco_warning:...', "
    "'diverged')",
    "success": "end_reason == 'time_limit' and distance_m >= success_distance_m",
    "heading_drift_deg": "yaw of the hip structure about the floor normal at the end minus at the start "
    "(x axis projected on the slope plane; positive = turned left) [deg]",
    "cop_margin_min_m": "smallest signed distance of the CoP (info['cop']) to the edge of the support "
    "polygon over the steps with load (positive inside) [m]; the polygon is the convex hull, in the "
    "slope plane, of the load-cell positions of the feet that carry more than 2 % of the weight",
    "cop_margin_mean_m": "mean of the same signed distance over the steps with load [m]",
    "cop_margin_p05_m": "its 5th percentile over the steps with load [m] (0 = the CoP on an edge: the "
    "foot about to tip)",
    "positive_work_j": "mechanical positive work of the six drives at their output shafts: per control "
    "step and actuator W = tau * dq (tau constant over the step, dq the change of the motor-axis "
    "coordinate), summed over max(W, 0) [J]",
    "cost_of_transport": "positive_work_j / (m g distance_m), m the robot's mass; null when distance_m < "
    "0.01 m (dimensionless)",
    "cost_of_transport_abs": "the same with |W| (positive and negative work) instead of max(W, 0)",
    "saturation_fraction": "fraction of control steps with any actuator at |ctrl| >= 1 after clipping",
    "return": "sum of the env's rewards",
    "winding_temp_max_c": "hottest motor winding over the episode and the six drives "
    "(info['winding_temp_c'], the RE25's two-node thermal model of biped_slope_env.motor, from ambient "
    "at reset) [deg C]",
    "winding_temp_end_c": "the six windings' temperatures at the end, actuator order [deg C]",
    "rms_torque_normalised": "RMS over the episode of each drive's torque over its peak torque, actuator "
    "order (the continuous rating is 1 / motor.PEAK_FACTOR = 0.5)",
    "rms_torque_over_continuous": "the largest of rms_torque_normalised over the continuous rating (> 1: a "
    "drive above its continuous torque on average)",
    "friction_insufficient": "the env's flag at reset: the sampled floor friction cannot hold the slope "
    "(mu < tan(steepest gradient) + margin); null when the env does not report it",
    "randomization": "the values the env drew for the episode (info['randomization'] at reset; a "
    "non-finite value, such as push_time without a push, as null); null when randomisation is off",
}


def command_line(argv: Sequence[str] | None = None) -> str:
    """The command as typed: ``biped-slope <job> ...`` or ``agents/<job>.py ...`` (from ``sys.argv``)."""
    argv = list(sys.argv if argv is None else argv)
    if argv and (argv[0].endswith(("biped_slope_env/cli.py", "-c")) or not argv[0].endswith(".py")):
        argv[0] = "biped-slope"
    return shlex.join(argv)


def default_success_distance(seconds: float) -> float:
    """0.6 m per 60 s (1 cm/s on average), scaled linearly with the episode length [m]."""
    return SUCCESS_SPEED * seconds


# --- statistics ---------------------------------------------------------------------------------------
def wilson_interval(successes: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (95 % by default)."""
    if n <= 0:
        return (math.nan, math.nan)
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return (max(0.0, centre - half), min(1.0, centre + half))


def mean_interval(values: Iterable[float | None]) -> dict[str, Any]:
    """Mean and Student-t 95 % interval of the finite values (None/NaN left out)."""
    from scipy import stats

    v = np.array([x for x in values if x is not None and math.isfinite(x)], dtype=float)
    n = len(v)
    if n == 0:
        return {"mean": None, "ci": [None, None], "n": 0}
    m = float(v.mean())
    if n == 1:
        return {"mean": m, "ci": [None, None], "n": 1}
    half = float(stats.t.ppf(0.975, n - 1) * v.std(ddof=1) / math.sqrt(n))
    return {"mean": m, "ci": [m - half, m + half], "n": n}


# --- geometry ---------------------------------------------------------------------------------------
def _pairs(n: int) -> tuple[np.ndarray, np.ndarray]:
    i, j = np.triu_indices(n, k=1)
    return i, j


_PAIRS = {n: _pairs(n) for n in (4, 8)}


def support_margin(p: np.ndarray, points: np.ndarray) -> float:
    """Signed distance of ``p`` to the boundary of the convex hull of ``points`` (2-D): positive inside.

    The hull's edges are the point pairs with every other point on one side of their line; inside, the
    margin is the smallest distance to an edge line, outside it is minus the distance to the nearest
    edge segment. NaN if the points span no area.
    """
    n = len(points)
    i, j = _PAIRS[n] if n in _PAIRS else _pairs(n)
    a, e = points[i], points[j] - points[i]
    length = np.hypot(e[:, 0], e[:, 1])
    ok = length > 1e-9
    a, e, length = a[ok], e[ok], length[ok]
    side = e[:, :1] * (points[None, :, 1] - a[:, None, 1]) - e[:, 1:] * (points[None, :, 0] - a[:, None, 0])
    tol = 1e-12
    left, right = (side >= -tol).all(axis=1), (side <= tol).all(axis=1)
    edge = (left | right) & ~(left & right)  # all points on one line: no area
    if not edge.any():
        return math.nan
    a, e, length = a[edge], e[edge], length[edge]
    sign = np.where(left[edge], 1.0, -1.0)
    d_line = sign * (e[:, 0] * (p[1] - a[:, 1]) - e[:, 1] * (p[0] - a[:, 0])) / length
    if (d_line >= 0).all():
        return float(d_line.min())
    t = np.clip(((p - a) * e).sum(axis=1) / (length * length), 0.0, 1.0)
    closest = a + t[:, None] * e
    return -float(np.hypot(closest[:, 0] - p[0], closest[:, 1] - p[1]).min())


def actuator_coordinate_matrix(model: mujoco.MjModel) -> np.ndarray:
    """Matrix A (nu x nq) with A @ qpos = each actuator's motor-axis coordinate (joint or fixed tendon)."""
    A = np.zeros((model.nu, model.nq))
    for i in range(model.nu):
        trn, tid = model.actuator_trntype[i], model.actuator_trnid[i, 0]
        if trn == mujoco.mjtTrn.mjTRN_JOINT:
            A[i, model.jnt_qposadr[tid]] = 1.0
        elif trn == mujoco.mjtTrn.mjTRN_TENDON:
            adr, num = model.tendon_adr[tid], model.tendon_num[tid]
            for w in range(adr, adr + num):
                if model.wrap_type[w] != mujoco.mjtWrap.mjWRAP_JOINT:
                    raise ValueError(
                        f"actuator {i} drives a spatial tendon; only fixed tendons are supported"
                    )
                A[i, model.jnt_qposadr[model.wrap_objid[w]]] += model.wrap_prm[w]
        else:
            raise ValueError(f"actuator {i} has an unsupported transmission {trn}")
    return A


# --- one episode --------------------------------------------------------------------------------------
class EpisodeMeter:
    """Measures one episode from the simulator (the policy never sees any of this)."""

    def __init__(self, env: gym.Env):
        base = env.unwrapped
        self.base = base
        model = base.model
        self.index = base.index
        self.A = actuator_coordinate_matrix(model)
        self.gear = model.actuator_gear[:, 0].copy()
        self.mass = float(model.body_subtreemass[self.index.torso])
        self.g = float(np.linalg.norm(model.opt.gravity))
        self.dt = float(base.dt)
        self.loaded = LOADED_FOOT_FRACTION * self.mass * self.g
        # Joint-side torque over the drive's peak torque: actuator force x gear / tau_max.
        self.torque_scale = self.gear / np.array([d.torque_limit for d in motor.DRIVES])

    def start(self) -> None:
        data = self.base.data
        self.r = self.base.slope_frame.copy()
        self.yaw0 = self._yaw()
        self.q_prev = self.A @ data.qpos
        self.work_pos = 0.0
        self.work_abs = 0.0
        self.saturated = 0
        self.steps = 0
        self.margins: list[float] = []
        self.torque_sq = np.zeros(len(self.gear))
        self.winding_max = -math.inf
        self.winding_end: list[float] | None = None

    def _yaw(self) -> float:
        x_body = self.base.data.xmat[self.index.torso].reshape(3, 3)[:, 0]
        x = self.r.T @ x_body
        return math.atan2(x[1], x[0])

    def step(self, info: dict[str, Any]) -> None:
        data = self.base.data
        self.steps += 1
        if np.any(np.abs(data.ctrl) >= 1.0):
            self.saturated += 1
        q = self.A @ data.qpos
        w = data.actuator_force * self.gear * (q - self.q_prev)
        self.q_prev = q
        self.work_pos += float(np.maximum(w, 0.0).sum())
        self.work_abs += float(np.abs(w).sum())
        self.torque_sq += (data.actuator_force * self.torque_scale) ** 2
        windings = info.get("winding_temp_c")
        if windings is not None:
            self.winding_max = max(self.winding_max, float(np.max(windings)))
            self.winding_end = [float(t) for t in windings]
        cop = np.asarray(info["cop"], dtype=float)
        if np.isfinite(cop).all():
            f = data.sensordata[C.OBS_LOAD_CELLS]
            per_foot = f.reshape(2, 4).sum(axis=1)
            feet = per_foot > self.loaded
            if feet.any():
                sites = self.index.load_cell_sites.reshape(2, 4)[feet].ravel()
                # In the frame info["cop"] is in: the slope's (on ramps, the segment's under the ankles).
                pts = (data.site_xpos[sites] - self.index.ankle_midpoint(data)) @ self.base.slope_frame[:, :2]
                margin = support_margin(cop, pts)
                if math.isfinite(margin):
                    self.margins.append(margin)

    def heading_drift_deg(self) -> float:
        d = self._yaw() - self.yaw0
        return math.degrees((d + math.pi) % (2 * math.pi) - math.pi)


def run_episode(
    env: gym.Env,
    policy,
    slope_deg: float | None,
    cross_slope_deg: float,
    seed: int,
    steps: int,
    success_distance: float,
    reset_options: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Run one episode of at most ``steps`` control steps on the given slope and measure it.

    ``policy`` has the SB3 ``predict(obs, state, episode_start, deterministic)`` interface and gets
    ``episode_start=True`` on the first observation. Returns the record documented in ``DEFINITIONS``.
    The env is reset with ``reset_options`` if given (e.g. a ramps ``profile``; ``slope_deg`` and
    ``cross_slope_deg`` then only label the record), else with the slope and cross slope; a
    ``slope_deg`` of None leaves the slope to the env (on ramps: a profile drawn from its kwargs).
    On ramps the record also holds the episode's ``profile``. (:func:`run_episodes` with one env.)
    """
    job = (slope_deg, cross_slope_deg, seed, reset_options)
    return run_episodes([env], policy, [job], steps, success_distance)[0]


class _Row:
    """One env of :func:`run_episodes` and the episode it is running."""

    def __init__(self, env: gym.Env):
        self.env = env
        self.job: int | None = None  # index of the episode running, None when idle

    def start(
        self, job: int, slope: float | None, cross: float, seed: int, options: dict[str, Any] | None = None
    ) -> np.ndarray:
        self.job, self.slope, self.cross, self.seed = job, slope, cross, seed
        if options is None:
            options = {"cross_slope_deg": cross}
            if slope is not None:
                options["slope_deg"] = slope
        obs, info = self.env.reset(seed=int(seed), options=options)
        self.drawn, self.insufficient = info.get("randomization"), info.get("friction_insufficient")
        self.profile = info.get("profile")
        self.meter = EpisodeMeter(self.env)
        self.meter.start()
        self.ret, self.info, self.end_reason, self.done = 0.0, info, "time_limit", False
        return obs

    def step(self, action: np.ndarray, steps: int) -> np.ndarray:
        obs, reward, terminated, truncated, info = self.env.step(action)
        self.ret += float(reward)
        self.meter.step(info)
        self.info = info
        if terminated:
            self.end_reason, self.done = str(info["termination_reason"]), True
        elif truncated:
            self.end_reason, self.done = str(info.get("truncation_reason") or "time_limit"), True
        elif self.meter.steps >= steps:
            self.done = True
        return obs

    def record(self, steps: int, success_distance: float) -> dict[str, Any]:
        meter, end_reason = self.meter, self.end_reason
        duration = meter.steps * meter.dt
        distance = float(self.info["distance"])
        fell = end_reason in ("tilt", "height", "contact")
        weight_distance = meter.mass * meter.g * distance
        cot_ok = distance >= MIN_COT_DISTANCE
        margins = np.array(meter.margins)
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
            "cop_margin_min_m": float(margins.min()) if len(margins) else None,
            "cop_margin_mean_m": float(margins.mean()) if len(margins) else None,
            "cop_margin_p05_m": float(np.percentile(margins, 5)) if len(margins) else None,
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
        }
        if self.profile is not None:
            rec["profile"] = self.profile
        return rec


def run_episodes(
    envs: Sequence[gym.Env],
    policy,
    jobs: Sequence[tuple],
    steps: int,
    success_distance: float,
    n_threads: int = 1,
) -> list[dict[str, Any]]:
    """Run the episodes ``jobs`` (slope [deg] or None, cross slope [deg], seed[, reset options]) side
    by side on ``envs``.

    Each env runs one episode at a time, taking the next job when its episode ends; every control step,
    one batched ``policy.predict`` on the observations of all the envs (``episode_start`` true on a
    row's first observation of an episode; an idle row's action is not used), then the running envs
    step, in ``n_threads`` threads (:class:`biped_slope_env.vector.EnvThreads`). Each episode is what
    :func:`run_episode` alone gives for its job (the env reset with the job's seed, the policy's row
    restarted): bit for bit for a policy whose rows are independent (the analytic controllers), up to
    the last bits of a batched matrix product for a network. Returns the records in job order.
    """
    from biped_slope_env.vector import EnvThreads

    rows = [_Row(env) for env in envs]
    records: list[dict[str, Any] | None] = [None] * len(jobs)
    pending = iter(enumerate(jobs))
    obs = np.zeros((len(rows), *envs[0].observation_space.shape))
    starts = np.zeros(len(rows), dtype=bool)

    def next_job(i: int) -> None:
        job = next(pending, None)
        rows[i].job = None
        if job is not None:
            obs[i] = rows[i].start(job[0], *job[1])
            starts[i] = True

    for i in range(len(rows)):
        next_job(i)
    threads = EnvThreads(len(rows), min(n_threads, len(rows)))
    actions = np.zeros((len(rows), *envs[0].action_space.shape))

    def step(i: int) -> None:
        if rows[i].job is not None:
            obs[i] = rows[i].step(actions[i], steps)

    try:
        while any(r.job is not None for r in rows):
            actions[:] = policy.predict(obs, state=None, episode_start=starts.copy(), deterministic=True)[0]
            starts[:] = False
            threads.run(step)
            for i, r in enumerate(rows):
                if r.job is not None and r.done:
                    records[r.job] = r.record(steps, success_distance)
                    next_job(i)
    finally:
        threads.close()
    return records  # type: ignore[return-value]


def jsonable(x: Any) -> Any:
    """Plain JSON types for a (nested) info value: arrays to lists, numpy scalars to Python numbers."""
    if isinstance(x, dict):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, float) and not math.isfinite(x):
        return None  # e.g. push_time = inf: no push this episode
    return x


# --- policies -----------------------------------------------------------------------------------------
class ZeroPolicy:
    """Zero torque on every actuator (the robot's passive behaviour)."""

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        obs = np.asarray(observation)
        return np.zeros((*obs.shape[:-1], C.N_ACTUATORS), np.float32), state


# The episode length is set by run_episode's loop; the env's own time limit is moved out of the way.
NO_TIME_LIMIT = 2**31 - 1


def check_randomization(value: Any) -> Any:
    """A randomisation setting for the env kwargs: None, "default", or {term: range}; names checked.

    A list (or comma-separated string) of term names turns each named term on at its default range;
    "none" (or ``["none"]``) is off.
    """
    from biped_slope_env.randomization import DEFAULT_RANGES, Randomization

    if value is None or value in ("none", [], ["none"], ("none",)):
        return None
    if isinstance(value, str):
        value = "default" if value == "default" else [v.strip() for v in value.split(",") if v.strip()]
    if isinstance(value, list | tuple):
        if "default" in value:
            if len(value) > 1:
                raise UsageError(f"randomization: 'default' turns every term on; name no others, got {value}")
            value = "default"
        else:
            unknown = sorted(set(value) - set(DEFAULT_RANGES))
            if unknown:
                raise UsageError(
                    f"unknown randomization terms {unknown}; allowed: 'default' or {sorted(DEFAULT_RANGES)}"
                )
            value = {t: jsonable(DEFAULT_RANGES[t]) for t in value}
    try:
        Randomization.from_any(value)
    except ValueError as e:
        raise UsageError(str(e)) from None
    return value


def build_policy(spec: str, env_kwargs: dict[str, Any] | None = None) -> tuple[gym.Env, Any]:
    """(env, policy) for a policy spec: "cop", "hold", "zero" or the path of a trained model.

    ``env_kwargs`` (e.g. ``{"randomization": "default"}``) go to the env on top of its defaults (for
    a trained model: on top of the kwargs it was trained with, except that a model trained with
    randomisation is evaluated without it unless ``env_kwargs`` asks for it: every policy meets the
    same env).
    """
    envs, policy = build_policy_envs(spec, env_kwargs, 1)
    return envs[0], policy


def build_policy_envs(spec: str, env_kwargs: dict[str, Any] | None, n: int) -> tuple[list[gym.Env], Any]:
    """``n`` envs (as :func:`build_policy` makes them) and one policy for the batch of their observations."""
    env_kwargs = dict(env_kwargs or {})
    if spec in NAMED_POLICIES:
        envs = [gym.make("BipedSlope-v0", max_episode_steps=NO_TIME_LIMIT, **env_kwargs) for _ in range(n)]
        if spec == "cop":
            from biped_slope_env.policies.cop_walking import CoPWalkingPolicy

            return envs, CoPWalkingPolicy(envs[0])
        if spec == "hold":
            from biped_slope_env.policies.hold import HoldPolicy

            return envs, HoldPolicy(envs[0])
        return envs, ZeroPolicy()
    if not Path(spec).exists():
        raise UsageError(
            f"policy must be one of {list(NAMED_POLICIES)} or the path of a trained model, got {spec!r}"
        )
    import torch

    from biped_slope_env.training.saved_policy import SavedPolicy

    torch.set_num_threads(1)
    key = _model_key(spec)
    if key not in _MODELS:  # the model is loaded once per process; predict() keeps no state
        _MODELS[key] = SavedPolicy(spec)
    policy = _MODELS[key]
    if "randomization" in policy.env_kwargs:
        env_kwargs.setdefault("randomization", None)
    return [policy.make_env(max_episode_steps=NO_TIME_LIMIT, **env_kwargs) for _ in range(n)], policy


_MODELS: dict[tuple[str, int], Any] = {}  # SavedPolicy by model file, shared by the envs of variants


def _model_key(spec: str) -> tuple[str, int]:
    """A model's path and its file's modification time: a model written anew is loaded anew."""
    from biped_slope_env.training.saved_policy import resolve_model_files

    model, _, _ = resolve_model_files(spec)
    return str(Path(model).resolve()), model.stat().st_mtime_ns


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
    key = (spec, json.dumps(env_kwargs or {}, sort_keys=True), n)
    if spec not in NAMED_POLICIES:
        key += _model_key(spec)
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


def run_tasks(
    tasks: Sequence[tuple],
    seconds: float,
    success_distance: float,
    workers: int = 1,
    desc: str = "episodes",
    backend: str = "auto",
    address: str | None = None,
    batch: int = EPISODE_BATCH,
) -> list[dict[str, Any]]:
    """Run episodes ``(policy spec, slope, cross slope, seed[, env kwargs[, reset options]])`` with a
    progress bar (the reset options as :func:`run_episode`'s ``reset_options``).

    Consecutive tasks of the same policy and env kwargs run ``batch`` at a time side by side
    (:func:`run_episodes`: one batched policy forward per control step, the physics in threads when
    the episodes run in this process); the batches are sharded over ``workers`` on ``backend``
    (:func:`biped_slope_env.distributed.parallel_map`: "auto" = local processes, or Ray with an address).
    Each episode depends only on its task (the env is reset with the seed, the policy's row with
    ``episode_start``), so the records do not depend on the backend, the number of workers or (but for
    the last bits of a network's batched forward pass) the batch. Returned in task order.
    """
    from tqdm.auto import tqdm

    from biped_slope_env.distributed import parallel_map
    from biped_slope_env.vector import usable_cores

    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise UsageError(f"workers must be >= 1, got {workers}")
    if isinstance(batch, bool) or not isinstance(batch, int) or batch < 1:
        raise UsageError(f"batch must be an integer >= 1, got {batch!r}")
    groups: list[tuple[str, dict[str, Any] | None, list[tuple[float, float, int]]]] = []
    for t in tasks:
        if len(t) not in (4, 5, 6):
            raise ValueError(
                f"a task is (spec, slope, cross slope, seed[, env kwargs[, reset options]]), got {t!r}"
            )
        spec, slope, cross, seed = t[:4]
        kwargs, options = (tuple(t[4:]) + (None, None))[:2]
        if not groups or groups[-1][:2] != (spec, kwargs) or len(groups[-1][2]) == batch:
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


# --- summaries ----------------------------------------------------------------------------------------
SUMMARY_METRICS = (
    "distance_m",
    "mean_speed_mps",
    "heading_drift_deg",
    "cop_margin_min_m",
    "cop_margin_mean_m",
    "cop_margin_p05_m",
    "cost_of_transport",
    "saturation_fraction",
    "winding_temp_max_c",
    "rms_torque_over_continuous",
)


def summarize(records: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per (policy, slope, cross slope): rates with Wilson CIs, means with t CIs."""
    groups: dict[tuple[str, float, float], list[dict[str, Any]]] = {}
    for r in records:
        groups.setdefault((r.get("policy", ""), r["slope_deg"], r["cross_slope_deg"]), []).append(r)
    rows = []
    for (policy, slope, cross), rs in groups.items():
        n = len(rs)
        k = sum(r["success"] for r in rs)
        f = sum(r["fell"] for r in rs)
        row: dict[str, Any] = {
            "policy": policy,
            "slope_deg": slope,
            "cross_slope_deg": cross,
            "n": n,
            "successes": k,
            "success_rate": k / n,
            "success_ci": list(wilson_interval(k, n)),
            "falls": f,
            "fall_rate": f / n,
            "fall_ci": list(wilson_interval(f, n)),
            "end_reasons": {
                e: sum(r["end_reason"] == e for r in rs) for e in sorted({r["end_reason"] for r in rs})
            },
        }
        for m in SUMMARY_METRICS:
            row[m] = mean_interval(r.get(m) for r in rs)  # (records written before a metric existed lack it)
        rows.append(row)
    return rows


def _fmt(stat: dict[str, Any], scale: float = 1.0, digits: int = 2) -> str:
    if stat["mean"] is None:
        return "-"
    m = stat["mean"] * scale
    lo, hi = stat["ci"]
    if lo is None:
        return f"{m:.{digits}f}"
    return f"{m:.{digits}f} ± {(hi - lo) / 2 * scale:.{digits}f}"


def markdown_table(summary: Sequence[dict[str, Any]], with_policy: bool = False) -> str:
    """Markdown table of :func:`summarize` rows; ± is the half-width of the 95 % interval.

    The CoP margins are means over the episodes of each episode's minimum, 5th percentile and mean.
    """
    head = ["policy"] if with_policy else []
    head += [
        "slope [°]",
        "cross [°]",
        "n",
        "success [95 % CI]",
        "falls",
        "distance [m]",
        "speed [cm/s]",
        "heading drift [°]",
        "CoP margin min / 5 % / mean [mm]",
        "CoT",
        "saturated [%]",
        "hottest winding [°C]",
        "RMS torque / continuous",
    ]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in summary:
        lo, hi = r["success_ci"]
        cells = [f"`{r['policy']}`"] if with_policy else []
        cells += [
            "ramps" if r["slope_deg"] is None else f"{r['slope_deg']:g}",
            f"{r['cross_slope_deg']:g}",
            str(r["n"]),
            f"{r['success_rate'] * 100:.0f} % [{lo * 100:.0f}, {hi * 100:.0f}]",
            str(r["falls"]),
            _fmt(r["distance_m"], 1, 3),
            _fmt(r["mean_speed_mps"], 100, 2),
            _fmt(r["heading_drift_deg"], 1, 1),
            " / ".join(
                "-" if r[k]["mean"] is None else f"{r[k]['mean'] * 1000:.1f}"
                for k in ("cop_margin_min_m", "cop_margin_p05_m", "cop_margin_mean_m")
            ),
            _fmt(r["cost_of_transport"], 1, 2),
            _fmt(r["saturation_fraction"], 100, 1),
            _fmt(r["winding_temp_max_c"], 1, 1),
            _fmt(r["rms_torque_over_continuous"], 1, 2),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def check_angles(name: str, values: Sequence[float]) -> list[float]:
    from biped_slope_env.envs.biped_slope_v0 import MAX_SLOPE_DEG

    out = []
    for v in values:
        v = float(v)
        if not math.isfinite(v) or abs(v) > MAX_SLOPE_DEG:
            raise UsageError(f"{name} must be finite angles within +-{MAX_SLOPE_DEG} degrees, got {v}")
        out.append(v)
    if not out:
        raise UsageError(f"{name} must name at least one angle")
    return out


def _check_model_path(path: str) -> None:
    """UsageError unless ``path`` is a model folder whose files load (a corrupt zip names itself)."""
    from biped_slope_env.training.saved_policy import SavedPolicy

    if not Path(path).exists():
        raise UsageError(
            f"policy must be one of {list(NAMED_POLICIES)} or the path of a trained model, got {path!r}"
        )
    try:
        saved = SavedPolicy(path)
        env = saved.make_env()
    except ValueError as e:
        raise UsageError(str(e)) from None
    for what in ("observation_space", "action_space"):
        want, got = getattr(env, what).shape, getattr(saved.model, what).shape
        if want != got:
            raise UsageError(
                f"{str(saved.model_path)!r} is incompatible with its env {saved.env_id}: {what} of shape "
                f"{got}, the env has {want}"
            )
    env.close()


def check_run_args(
    episodes: int, seconds: float, seed: int, workers: int, episodes_name: str = "episodes"
) -> None:
    """Validate the common episode arguments (ValueError naming the bad one, ``episodes`` as
    ``episodes_name``: "seeds" where the episodes of a cell are its seeds)."""
    if isinstance(episodes, bool) or not isinstance(episodes, int) or episodes < 1:
        raise UsageError(f"{episodes_name} must be an integer >= 1, got {episodes!r}")
    if (
        isinstance(seconds, bool)
        or not isinstance(seconds, int | float)
        or not math.isfinite(seconds)
        or seconds <= 0
    ):
        raise UsageError(f"seconds must be a finite number > 0, got {seconds!r}")
    if not isinstance(seed, int) or seed < 0:
        raise UsageError(f"seed must be an integer >= 0, got {seed!r}")
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise UsageError(f"workers must be an integer >= 1, got {workers!r}")


def check_backend(backend: str, workers: int, address: str | None) -> str:
    """The backend episodes will run on (see :mod:`biped_slope_env.distributed`); UsageError if it
    cannot be used (unknown name, an address without Ray, Ray not installed: the message says how)."""
    from biped_slope_env.distributed import resolve_backend

    try:
        return resolve_backend(backend, workers, address)
    except (ValueError, ImportError) as e:
        raise UsageError(str(e)) from None


def versions() -> dict[str, str]:
    import stable_baselines3

    return {
        "biped_slope_env": biped_slope_env.__version__,
        "mujoco": mujoco.__version__,
        "gymnasium": gym.__version__,
        "stable_baselines3": stable_baselines3.__version__,
        "python": platform.python_version(),
    }


def evaluate(
    policy: str,
    slopes: Sequence[float],
    cross_slopes: Sequence[float] = (0.0,),
    episodes: int = 10,
    seconds: float = 60.0,
    seed: int = 0,
    json_path: str | Path | None = None,
    md_path: str | Path | None = None,
    success_distance: float | None = None,
    workers: int = 1,
    argv: Sequence[str] | None = None,
    randomization: Any = None,
    backend: str = "auto",
    address: str | None = None,
    ramps: Sequence[float] | None = None,
) -> dict[str, Any]:
    """Evaluate ``policy`` on every (slope, cross slope) of the grid; returns (and writes) the results.

    ``ramps``: (low, high) [deg]: random ramps of gradients in that range instead of the slopes.

    ``randomization``: None, "default" or term names (:func:`check_randomization`); ``backend``,
    ``address``: where the episodes run (:mod:`biped_slope_env.distributed`).
    """
    slopes = check_angles("slopes", slopes)
    cross_slopes = check_angles("cross_slopes", cross_slopes)
    check_run_args(episodes, seconds, seed, workers)
    kind = check_backend(backend, workers, address)
    if success_distance is None:
        success_distance = default_success_distance(seconds)
    elif not math.isfinite(success_distance):
        raise UsageError(f"success_distance must be finite, got {success_distance}")
    if policy not in NAMED_POLICIES:
        _check_model_path(policy)
    randomization = check_randomization(randomization)
    env_kwargs = {"randomization": randomization} if randomization is not None else {}
    if ramps is not None:
        lo, hi = check_angles("ramps", ramps) if len(ramps) == 2 else (None, None)
        if lo is None or lo > hi:
            raise UsageError(f"ramps must be two angles LOW <= HIGH [deg], got {list(ramps)}")
        env_kwargs.update(terrain="ramps", slope_range_deg=[lo, hi])
        slopes = [None]
    tasks = [
        (policy, s, c, seed + i, env_kwargs or None)
        for s in slopes
        for c in cross_slopes
        for i in range(episodes)
    ]
    records = run_tasks(
        tasks,
        seconds,
        success_distance,
        workers=workers,
        desc=f"evaluate {policy}",
        backend=backend,
        address=address,
    )
    summary = summarize(records)
    result = {
        "meta": {
            "policy": policy,
            "slopes_deg": slopes,
            "cross_slopes_deg": cross_slopes,
            "episodes_per_cell": episodes,
            "seconds": seconds,
            "seed": seed,
            "success_distance_m": success_distance,
            "randomization": randomization,
            "ramps_deg": None if ramps is None else env_kwargs["slope_range_deg"],
            "backend": kind,
            "workers": workers,
            "command": command_line(argv),
            "versions": versions(),
            "definitions": DEFINITIONS,
        },
        "summary": summary,
        "episodes": records,
    }
    table = markdown_table(summary)
    print(table)
    if json_path is not None:
        Path(json_path).parent.mkdir(parents=True, exist_ok=True)
        Path(json_path).write_text(json.dumps(result, indent=1) + "\n")
    if md_path is not None:
        rand = "" if randomization is None else f" Randomisation: `{json.dumps(randomization)}`."
        Path(md_path).parent.mkdir(parents=True, exist_ok=True)
        Path(md_path).write_text(
            f"# Evaluation of `{policy}`\n\n{episodes} episodes of {seconds:g} s per cell, seeds {seed}.."
            f"{seed + episodes - 1}; success = no fall and >= {success_distance:g} m along the slope.{rand} "
            "± is the half-width of the 95 % t interval; success intervals are Wilson's.\n\n"
            f"Command: `{result['meta']['command']}`\n\n{table}"
        )
    return result
