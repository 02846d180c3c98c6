"""``biped-slope soak``: a long run with random resets and randomisation, watching speed and memory.

    biped-slope soak [--steps 1000000] [--policy random|cop] [--report-every 50000] [--seed 0]
                     [--randomization default] [--json FILE]

Not part of the test suite: it takes minutes (1 M steps: about 10-15 min on one core). One process,
one env (``BipedSlope-v0``, ``randomization="default"`` unless told otherwise), stepped ``--steps``
times. Episodes end at a fall, at a divergence, or at a length drawn uniformly from 1..2000 steps
(random resets); every reset has a new seed from the run's generator and a slope and cross slope drawn
by the env from +-10 and +-5 degrees. Actions: uniform in [-1, 1] (``random``; the robot mostly
falls, so the episodes are short and resets frequent) or the CoP walking gait (``cop``; long episodes,
pushes and the gait's controller in the loop). An exception in ``reset`` or ``step`` is recorded (type,
message, step) and the run goes on with a new env, so one bad case does not hide the rest.

Every ``--report-every`` steps it records the block's steps per second (wall clock and process CPU
time: the CPU figure is the one that other load on a shared machine does not move) and the resident
memory (RSS). The verdict compares the end with the start:

- memory: RSS at the end within 5 % of RSS after the first block (the first block includes the
  allocations of the first episodes: imports, MuJoCo's arena, caches); the RSS before any step is
  reported too;
- speed: the change of CPU steps per second over the run within 5 %, read from a straight line fitted
  to the blocks' rates (one block against another varies by a few per cent with the mix of episodes:
  falls, walking, pushes; the line is what a slow-down would show as). The first and last blocks'
  rates are reported too.

Writes the blocks, both checks and the run's settings to ``--json``.
"""

from __future__ import annotations

import os
import platform
import sys
import time
import traceback
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from biped_slope_env.errors import UsageError
from biped_slope_env.eval import options as opt
from biped_slope_env.eval.checks import check_randomization
from biped_slope_env.eval.outputs import write_files
from biped_slope_env.eval.runner import NO_TIME_LIMIT, Episode, EpisodeHooks, run_episodes
from biped_slope_env.policies.registry import KINDS, NAMED_POLICIES, NamedPolicy, make_policy
from biped_slope_env.provenance import command_line, versions
from biped_slope_env.validation import check_int

MAX_EPISODE_STEPS = 2000
SLOPE_RANGE = (-10.0, 10.0)
CROSS_RANGE = (-5.0, 5.0)
TOLERANCE = 0.05


def rss_bytes() -> int:
    """Resident set size of this process [bytes] (psutil if installed, else /proc/self/statm)."""
    try:
        import psutil

        return int(psutil.Process().memory_info().rss)
    except ImportError:
        pass
    statm = Path("/proc/self/statm")
    if statm.is_file():
        return int(statm.read_text().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    raise RuntimeError("cannot read the resident memory: install psutil (pip install psutil)")


def _make(randomization: Any):
    kwargs: dict[str, Any] = {"slope_range_deg": SLOPE_RANGE, "cross_slope_range_deg": CROSS_RANGE}
    if randomization is not None:
        kwargs["randomization"] = randomization
    return gym.make("BipedSlope-v0", max_episode_steps=NO_TIME_LIMIT, **kwargs)


def _within(a: float, b: float, tol: float) -> bool:
    return abs(a - b) <= tol * abs(b)


def speed_trend(rates: list[float]) -> float:
    """Relative change over the run of a least-squares line through the blocks' rates: end / start - 1
    (0 for a single block)."""
    if len(rates) < 2:
        return 0.0
    x = np.arange(len(rates), dtype=float)
    slope, intercept = np.polyfit(x, np.asarray(rates, dtype=float), 1)
    return float((intercept + slope * x[-1]) / intercept - 1.0)


class SoakHooks(EpisodeHooks):
    """The soak's part of the runner's loop: random episode lengths, the step budget, the counts
    (episodes, falls, push onsets, friction-insufficient resets) and a measurement block every
    ``report_every`` steps (steps per second of wall clock and process CPU time, the RSS)."""

    def __init__(self, rng: np.random.Generator, steps: int, report_every: int, errors: list):
        self.rng, self.steps, self.report_every, self.errors = rng, steps, report_every, errors
        self.done = self.episodes = self.falls = self.pushes = self.insufficient = 0
        self.blocks: list[dict[str, Any]] = []
        self.length, self.was_active = MAX_EPISODE_STEPS, False
        self.out_of_budget = False  # the budget ended an episode: no episode after it
        self.between = False  # an episode has ended, the next reset is under way
        self.due: int | None = None  # steps of a block ended, measured when the loop goes on
        self.w0, self.c0 = time.perf_counter(), time.process_time()
        self.t_start, self.block_start = self.w0, 0

    def jobs(self):
        """The episodes: each with a new seed from the run's generator, the slopes drawn by the env."""
        while not self.out_of_budget:
            self.episodes += 1
            yield (None, 0.0, int(self.rng.integers(2**31)), {})

    def on_reset(self, ep: Episode, obs: np.ndarray, info: dict[str, Any]) -> None:
        self.between = False
        self.insufficient += bool(info.get("friction_insufficient"))
        self.length, self.was_active = int(self.rng.integers(1, MAX_EPISODE_STEPS + 1)), False

    def before_step(self, ep: Episode, obs: np.ndarray, action: np.ndarray) -> bool:
        self.close_block()
        if self.done >= self.steps:
            self.out_of_budget = True
            return False
        return True

    def on_step(self, ep: Episode, obs, action, reward, terminated, truncated, info) -> bool:
        active = bool(info.get("push_active"))
        self.pushes += active and not self.was_active  # onsets: a push lasts several steps
        self.was_active = active
        self.count_step()
        if terminated or truncated or ep.t >= self.length:
            self.falls += bool(terminated)
            return False
        if self.done >= self.steps:
            self.out_of_budget = True
            return False
        return True

    def on_end(self, ep: Episode, record: dict[str, Any]) -> None:
        self.between = True

    def count_step(self) -> None:
        """One more step of the budget (also a step whose ``env.step`` raised); a block ends every
        ``report_every`` steps and at the end."""
        self.done += 1
        if self.done % self.report_every == 0 or self.done == self.steps:
            self.due = self.done - self.block_start

    def close_block(self) -> None:
        """Measure the block that ended, if one did."""
        if self.due is None:
            return
        n, self.due, self.block_start = self.due, None, self.done
        w1, c1 = time.perf_counter(), time.process_time()
        self.blocks.append(
            {
                "steps": self.done,
                "wall_s": round(w1 - self.t_start, 3),
                "steps_per_s_wall": n / max(w1 - self.w0, 1e-9),
                "steps_per_s_cpu": n / max(c1 - self.c0, 1e-9),
                "rss_mb": rss_bytes() / 2**20,
                "episodes": self.episodes,
                "errors": len(self.errors),
            }
        )
        b = self.blocks[-1]
        print(
            f"soak: {self.done:>9,} steps  {b['steps_per_s_wall']:7.0f} steps/s "
            f"(cpu {b['steps_per_s_cpu']:7.0f})  RSS {b['rss_mb']:7.1f} MB  {self.episodes} episodes  "
            f"{len(self.errors)} errors",
            file=sys.stderr,
            flush=True,
        )
        self.w0, self.c0 = w1, c1


def _run(env, pol, policy: str, randomization: Any, kw: dict, hooks: SoakHooks, errors: list) -> None:
    """The soak's episodes of ``pol`` on ``env`` until ``hooks`` has counted its steps. An exception is
    recorded in ``errors`` and the soak goes on with a new env (and a new policy where the kind needs
    one, built with ``kw``)."""
    jobs = hooks.jobs()
    while True:
        try:
            run_episodes([env], pol, jobs, MAX_EPISODE_STEPS, 0.0, hooks=hooks, measure=False)
            break
        except Exception as e:  # a soak records what breaks and goes on with a new env
            errors.append(
                {
                    "step": hooks.done - int(hooks.between),
                    "type": type(e).__name__,
                    "message": str(e)[:500],
                    "traceback": traceback.format_exc(limit=5)[-2000:],
                }
            )
            if not hooks.between:  # the step that raised counts (an exception in a reset: no step)
                hooks.count_step()
            hooks.between = False
            env.close()
            env = _make(randomization)
            if KINDS[policy].needs_env:
                pol = make_policy(policy, env, **kw)
    env.close()


def soak(
    steps: int = 1_000_000,
    policy: NamedPolicy = "random",
    report_every: int = 50_000,
    seed: int = 0,
    randomization: tuple[str, ...] = ("default",),
    json_path: opt.JsonPath = None,
    argv: opt.Argv = None,
) -> int:
    """The ``soak`` job: run the soak on the episode runner (:class:`SoakHooks`); print the blocks and the
    verdict, write them to ``json_path``.

    Args:
        steps: env steps in all
        policy: random actions or the gait
        report_every: steps per measurement block
        seed: seed of the run's generator (resets, actions)
        randomization: default (every term), none, or term names
        json_path: write the blocks and the verdict to this JSON file
        argv: the command line, for the record (default: this process's)

    Returns:
        The exit status: 0 if memory and speed stayed flat and nothing raised, else 1.

    Raises:
        UsageError: a bad argument (the message names what is allowed).
    """
    check_int("steps", steps, 1)
    check_int("report_every", report_every, 1, steps)
    if policy not in NAMED_POLICIES:  # the soak runs BipedSlope-v0: a saved model brings its own env
        raise UsageError(
            f"policy must be one of {list(NAMED_POLICIES)} (a kind built by name), got {policy!r}"
        )
    check_int("seed", seed, 0)
    randomization = check_randomization(randomization)

    rng = np.random.default_rng(seed)
    rss0 = rss_bytes()
    env = _make(randomization)
    kw = {"rng": rng} if policy == "random" else {}  # random actions from the soak's own generator
    pol = make_policy(policy, env, **kw)
    errors: list[dict[str, Any]] = []
    hooks = SoakHooks(rng, steps, report_every, errors)  # the clock starts here
    _run(env, pol, policy, randomization, kw, hooks, errors)
    hooks.close_block()
    blocks, episodes, falls = hooks.blocks, hooks.episodes, hooks.falls
    first, last = blocks[0], blocks[-1]
    rss_ok = _within(last["rss_mb"], first["rss_mb"], TOLERANCE)
    trend = speed_trend([b["steps_per_s_cpu"] for b in blocks])
    speed_ok = abs(trend) <= TOLERANCE
    result = {
        "meta": {
            "command": command_line(argv),
            "steps": steps,
            "policy": policy,
            "report_every": report_every,
            "seed": seed,
            "randomization": randomization,
            "slope_range_deg": SLOPE_RANGE,
            "cross_slope_range_deg": CROSS_RANGE,
            "max_episode_steps": MAX_EPISODE_STEPS,
            "tolerance": TOLERANCE,
            "machine": f"{platform.system()} {platform.machine()}, {os.cpu_count()} CPU cores",
            "load_average_end": list(os.getloadavg()) if hasattr(os, "getloadavg") else None,
            "versions": versions(),
        },
        "rss_before_mb": rss0 / 2**20,
        "rss_start_mb": first["rss_mb"],
        "rss_end_mb": last["rss_mb"],
        "rss_change": last["rss_mb"] / first["rss_mb"] - 1.0,
        "rss_flat": rss_ok,
        "steps_per_s_cpu_start": first["steps_per_s_cpu"],
        "steps_per_s_cpu_end": last["steps_per_s_cpu"],
        "speed_change_first_last": last["steps_per_s_cpu"] / first["steps_per_s_cpu"] - 1.0,
        "speed_change": trend,
        "speed_flat": speed_ok,
        "steps_per_s_wall_mean": steps / max(last["wall_s"], 1e-9),
        "episodes": episodes,
        "falls": falls,
        "pushes": hooks.pushes,
        "friction_insufficient_episodes": hooks.insufficient,
        "errors": errors,
        "ok": rss_ok and speed_ok and not errors,
        "blocks": blocks,
    }
    print(
        f"soak: RSS {first['rss_mb']:.1f} -> {last['rss_mb']:.1f} MB ({100 * result['rss_change']:+.1f} %, "
        f"{'flat' if rss_ok else 'NOT flat'}); CPU steps/s {first['steps_per_s_cpu']:.0f} (first block) -> "
        f"{last['steps_per_s_cpu']:.0f} (last), fitted change {100 * trend:+.1f} % "
        f"({'flat' if speed_ok else 'NOT flat'}); {episodes} episodes, {len(errors)} errors",
        flush=True,
    )
    write_files(result, None, json_path)
    return 0 if result["ok"] else 1
