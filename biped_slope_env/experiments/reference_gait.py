"""``biped-slope reference-gait``: record the analytic gait's stride as a clock-driven reference.

    biped-slope reference-gait [--gait paper] [--seconds 40] [--bins 50] [--out FILE.npz]

Walks the analytic gait (``cop``: the paper's ``GaitConfig``, or another of ``control.gait.GAITS``) on flat
ground in the nominal world, records the six drives' axis angles (MuJoCo's actuator lengths: the
coordinates of BipedSlopeLoco-v0's joint targets) and the gait's phase every control step, and writes
their offsets from the standing pose over one stride as a function of the stride phase
(:mod:`biped_slope_env.control.reference`: each step stretched onto half a stride by the time it took,
the steady strides averaged into ``bins`` bins). BipedSlopeLoco-v0's imitation term
(``imitation_weight``) reads the shipped table, ``biped_slope_env/model/assets/reference_gait.npz``,
made by ``biped-slope reference-gait --out biped_slope_env/model/assets/reference_gait.npz``.
"""

from __future__ import annotations

import math
from pathlib import Path

import gymnasium as gym
import numpy as np

from biped_slope_env.control.gait import GAITS
from biped_slope_env.control.reference import ReferenceGait, phase_table, step_starts, stride_phase
from biped_slope_env.eval import options as opt
from biped_slope_env.eval.outputs import output_folder
from biped_slope_env.eval.runner import NO_TIME_LIMIT
from biped_slope_env.model import constants as C
from biped_slope_env.policies.registry import make_policy
from biped_slope_env.provenance import command_line, versions
from biped_slope_env.validation import check_choice, check_int, check_number


def record(gait: str = "paper", seconds: float = 40.0, bins: int = 50, seed: int = 0) -> ReferenceGait:
    """The reference of ``gait`` (a name of ``GAITS``) from one flat walk of ``seconds``."""
    env = gym.make("BipedSlope-v0", max_episode_steps=NO_TIME_LIMIT)
    core = env.unwrapped
    obs, _ = env.reset(seed=seed, options={"slope_deg": 0.0, "cross_slope_deg": 0.0})
    policy = make_policy("cop", env, gait=GAITS[gait])
    q_stand = core.data.actuator_length.copy()
    ids, left, q = [], [], []
    for t in range(int(round(seconds / core.dt))):
        action, _ = policy.predict(obs, episode_start=np.array([t == 0]))
        s, c, phase_id = policy.phase_features()[0].tolist()
        ids.append(int(phase_id))
        left.append(math.atan2(s, c) % (2.0 * math.pi) < math.pi)  # stride phase < 0.5: left swings
        q.append(core.data.actuator_length - q_stand)
        obs, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            raise RuntimeError(f"the gait {gait!r} fell on flat ground after {t + 1} steps")
    env.close()
    phase = stride_phase(np.array(ids), np.array(left))
    table = phase_table(phase, np.array(q), bins)
    step_s = np.diff(step_starts(np.array(ids))[2:]) * core.dt
    meta = {
        "gait": gait,
        "seconds": seconds,
        "seed": seed,
        "joints": list(C.ACTUATORS),
        "steps_used": int(len(step_s)),
        "stride_s": float(2.0 * step_s.mean()),
        "speed_mps": float(info["distance"] / seconds),
        "versions": versions(),
    }
    return ReferenceGait(table, meta)


def reference_gait(
    gait: str = "paper",
    seconds: float = 40.0,
    bins: int = 50,
    seed: int = 0,
    out: str | Path | None = None,
    argv: opt.Argv = None,
) -> ReferenceGait:
    """Record the reference (module docstring), write it to ``out`` and print its summary.

    Args:
        gait: the analytic gait's configuration, a name of control.gait.GAITS
        seconds: length of the flat walk [s]
        bins: phase bins of the table over one stride
        seed: the episode's seed
        out: the .npz to write (default: a fresh runs/reference_gait/<time>/reference_gait.npz)
        argv: the command line, for the record (default: this process's)
    """
    check_choice("gait", gait, GAITS)
    check_number("seconds", seconds, 10.0, 600.0)
    check_int("bins", bins, 4, 1000)
    check_int("seed", seed, 0)
    ref = record(gait, seconds, bins, seed)
    ref.meta["command"] = command_line(argv)
    path = Path(out) if out is not None else output_folder(None, "reference_gait") / "reference_gait.npz"
    path.parent.mkdir(parents=True, exist_ok=True)
    ref.save(path)
    span = ref.table.max(axis=0) - ref.table.min(axis=0)
    print(
        f"{gait}: stride {ref.meta['stride_s']:.2f} s over {ref.meta['steps_used']} steps, "
        f"{100 * ref.meta['speed_mps']:.2f} cm/s; peak-to-peak [rad] "
        + ", ".join(f"{n} {x:.3f}" for n, x in zip(C.ACTUATORS, span.tolist(), strict=True))
        + f"\nwrote {path}"
    )
    return ref
