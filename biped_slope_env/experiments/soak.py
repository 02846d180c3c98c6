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

import json
import os
import platform
import sys
import time
import traceback
from pathlib import Path
from typing import Any

import numpy as np

POLICIES = ("random", "cop")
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
    import gymnasium as gym

    import biped_slope_env  # noqa: F401  (registers the env ids)

    kwargs: dict[str, Any] = {"slope_range_deg": SLOPE_RANGE, "cross_slope_range_deg": CROSS_RANGE}
    if randomization is not None:
        kwargs["randomization"] = randomization
    return gym.make("BipedSlope-v0", max_episode_steps=10**9, **kwargs)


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


def soak(
    steps: int = 1_000_000,
    policy: str = "random",
    report_every: int = 50_000,
    seed: int = 0,
    randomization: Any = "default",
    json_path: str | Path | None = None,
    argv: list[str] | None = None,
) -> dict[str, Any]:
    """Run the soak; returns (and writes to ``json_path``) the blocks and the verdict."""
    from biped_slope_env.errors import UsageError
    from biped_slope_env.eval.checks import check_randomization
    from biped_slope_env.eval.report import command_line, versions
    from biped_slope_env.training.policies import make_policy

    if isinstance(steps, bool) or not isinstance(steps, int) or steps < 1:
        raise UsageError(f"steps must be an integer >= 1, got {steps!r}")
    if isinstance(report_every, bool) or not isinstance(report_every, int) or not 1 <= report_every <= steps:
        raise UsageError(f"report_every must be an integer in [1, steps = {steps}], got {report_every!r}")
    if policy not in POLICIES:
        raise UsageError(f"policy must be one of {list(POLICIES)}, got {policy!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise UsageError(f"seed must be an integer >= 0, got {seed!r}")
    randomization = check_randomization(randomization)

    rng = np.random.default_rng(seed)
    rss0 = rss_bytes()
    env = _make(randomization)
    pol = make_policy(policy, env) if policy != "random" else None
    errors: list[dict[str, Any]] = []
    blocks: list[dict[str, Any]] = []
    episodes = falls = pushes = insufficient = 0

    def new_episode():
        nonlocal episodes, insufficient
        episodes += 1
        obs, info = env.reset(seed=int(rng.integers(2**31)))
        insufficient += bool(info.get("friction_insufficient"))
        return obs, int(rng.integers(1, MAX_EPISODE_STEPS + 1)), True

    obs, length, start = new_episode()
    t_ep, was_active = 0, False
    w0, c0, done = time.perf_counter(), time.process_time(), 0
    t_start = w0
    while done < steps:
        n = min(report_every, steps - done)
        for _ in range(n):
            try:
                if pol is None:
                    action = rng.uniform(-1.0, 1.0, 6)
                else:
                    action, _ = pol.predict(obs, episode_start=np.array([start]))
                start = False
                obs, _, terminated, truncated, info = env.step(action)
                t_ep += 1
                active = bool(info.get("push_active"))
                pushes += active and not was_active  # onsets: a push lasts several steps
                was_active = active
                if terminated or truncated or t_ep >= length:
                    falls += bool(terminated)
                    obs, length, start = new_episode()
                    t_ep, was_active = 0, False
            except Exception as e:  # a soak records what breaks and goes on
                errors.append(
                    {
                        "step": done,
                        "type": type(e).__name__,
                        "message": str(e)[:500],
                        "traceback": traceback.format_exc(limit=5)[-2000:],
                    }
                )
                env.close()
                env = _make(randomization)
                if pol is not None:
                    pol = type(pol)(env)
                obs, length, start = new_episode()
                t_ep, was_active = 0, False
            done += 1
        w1, c1 = time.perf_counter(), time.process_time()
        blocks.append(
            {
                "steps": done,
                "wall_s": round(w1 - t_start, 3),
                "steps_per_s_wall": n / max(w1 - w0, 1e-9),
                "steps_per_s_cpu": n / max(c1 - c0, 1e-9),
                "rss_mb": rss_bytes() / 2**20,
                "episodes": episodes,
                "errors": len(errors),
            }
        )
        b = blocks[-1]
        print(
            f"soak: {done:>9,} steps  {b['steps_per_s_wall']:7.0f} steps/s "
            f"(cpu {b['steps_per_s_cpu']:7.0f})  RSS {b['rss_mb']:7.1f} MB  {episodes} episodes  "
            f"{len(errors)} errors",
            file=sys.stderr,
            flush=True,
        )
        w0, c0 = w1, c1
    env.close()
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
        "pushes": pushes,
        "friction_insufficient_episodes": insufficient,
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
    if json_path is not None:
        Path(json_path).parent.mkdir(parents=True, exist_ok=True)
        Path(json_path).write_text(json.dumps(result, indent=1) + "\n")
    return result
