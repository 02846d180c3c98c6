"""The push-recovery protocol: the largest push each policy survives, at fixed gait phases, by bisection.

Protocol, for each policy, slope and gait phase:

1. **When.** An unpushed episode (seed ``--seed``, cross slope 0) finds the push step: the first time
   after ``WARMUP_S`` = 2 s (the first step, from standing, is left out) that the gait, with the left
   foot as the stance foot, reaches the phase, plus the phase's delay (:data:`PHASES`):

   ``double_support``  0.4 s into SHIFT: half way through the CoP's move between the feet, both loaded
   ``early_single``    the first step of SWING: the swing foot has just left the floor
   ``late_single``     the first step of LAND: the swing foot starts down, touchdown 0.1-0.4 s later

   The phase is read where the policy keeps it: ``CoPWalkingPolicy.phase_features()`` for ``cop``; for a
   residual model on the walking gait, the residual env's phase features (``info["phase_features"]``,
   the three values it appends to the observation). A policy without a gait phase (PPO from scratch,
   ``hold``, ``zero``) is pushed at the step at which the ``cop`` gait is in that phase on the same
   slope and seed (``phase_source = "cop_clock"`` in the JSON).
2. **Push.** ``env.unwrapped.push(J * direction, duration=0.05)``: an impulse ``J`` [N s] on the hip
   structure, spread over 0.05 s, in the slope frame: ``left`` +y, ``right`` -y (lateral), ``forward``
   +x, ``backward`` -x (fore-aft, along the slope).
3. **Survive** = no fall (no termination) within ``--window`` = 5 s after the push starts; a simulation
   divergence counts as not surviving.
4. **Bisection** on ``J`` in [0, ``--max-impulse``]: if the policy falls without a push in that window
   (its unpushed run), there is nothing to find (``falls_unpushed``); if it survives ``max_impulse``,
   the result is ">= max"; else ``--iterations`` halvings of [survived, fell]. The result is the
   largest impulse survived (``survived_ns``) and the smallest that felled it (``fell_ns``); the
   bracket is their difference. Bisection assumes that a policy which survives a push survives every
   smaller one at the same moment; every trial is in the JSON (``trials``) to check it.

Sizes: by default (the benchmark's quick section) flat ground and 5 halvings of [0, 3] N s (0.09 N s);
``--full`` -5, 0 and 5 degrees and 8 halvings (0.012 N s). Each size runs all three phases and all
four directions unless ``--phases`` / ``--directions`` say otherwise.

Episodes are deterministic (the env is reset with the seed), so the steps up to the push are the same in
every trial of a chain; a chain (policy, slope, phase, direction) is one task, and the chains are
sharded over ``workers`` as the benchmark's episodes are. Each episode runs on the one episode runner
(:class:`PushHooks` on :func:`~biped_slope_env.eval.runner.run_episode`). The jobs ``biped-slope
push-recovery`` (:mod:`biped_slope_env.experiments.push_recovery`) and ``biped-slope benchmark`` run it.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from biped_slope_env.control.gait import LAND, PHASE_NAMES, SHIFT, SWING
from biped_slope_env.errors import UsageError
from biped_slope_env.eval.checks import check_angles
from biped_slope_env.eval.distributed import parallel_map
from biped_slope_env.eval.runner import Episode, EpisodeHooks, cached_policy, run_episode
from biped_slope_env.eval.sections import ONE_WORKER, Execution, options_over
from biped_slope_env.policies.registry import resolve, trained_env
from biped_slope_env.validation import check_int

WARMUP_S = 2.0
STANCE = "left"  # the stance foot at the push (in double support: the foot the CoP moves to)
PUSH_DURATION_S = 0.05
ROBOT_MASS_KG = 4.12  # to quote an impulse as a change of the robot's velocity (J / m)
FALL_REASONS = ("tilt", "height", "contact")


@dataclass(frozen=True)
class PhaseSpec:
    """A push moment: ``delay_s`` after the gait enters ``phase_id`` (ids of biped_slope_env.control.gait)."""

    phase_id: int
    delay_s: float
    what: str


PHASES: dict[str, PhaseSpec] = {
    "double_support": PhaseSpec(
        SHIFT, 0.4, "0.4 s into SHIFT: half way through the CoP's move, both feet loaded"
    ),
    "early_single": PhaseSpec(SWING, 0.0, "first step of SWING: the swing foot has just left the floor"),
    "late_single": PhaseSpec(LAND, 0.0, "first step of LAND: the swing foot starts down to touchdown"),
}
DIRECTIONS: dict[str, tuple[str, tuple[float, float, float]]] = {
    "left": ("lateral", (0.0, 1.0, 0.0)),
    "right": ("lateral", (0.0, -1.0, 0.0)),
    "forward": ("fore_aft", (1.0, 0.0, 0.0)),
    "backward": ("fore_aft", (-1.0, 0.0, 0.0)),
}


# Sizes: the benchmark's default (quick) and --full. Same protocol, fewer slopes and halvings.
@dataclass(frozen=True)
class Size:
    """The protocol's size: slopes [deg], bisection halvings, top of the search [N s], the window a
    push must be survived for [s]."""

    slopes: tuple[float, ...]
    iterations: int
    max_impulse: float
    window_s: float


QUICK = Size(slopes=(0.0,), iterations=5, max_impulse=3.0, window_s=5.0)
FULL = Size(slopes=(-5.0, 0.0, 5.0), iterations=8, max_impulse=3.0, window_s=5.0)
# Longest search for the push steps: the warm-up, two strides (3.3 s each on flat ground) and a margin.
SEARCH_S = WARMUP_S + 8.0


# --- the phase of a policy ----------------------------------------------------------------------------
def stride_fraction(sin_a: float, cos_a: float) -> float:
    """Position in the stride in [0, 1) from the phase features' sin and cos of 2 pi phase."""
    return (math.atan2(sin_a, cos_a) / (2.0 * math.pi)) % 1.0


def stance_of(fraction: float) -> str:
    """Stance foot of a stride fraction: [0, 0.5) the right foot, [0.5, 1) the left (gait.phase_fraction).

    The tolerance keeps the exact half (sin(pi) is 1e-16, not 0) on the left.
    """
    return "right" if fraction < 0.5 - 1e-6 else "left"


class PhaseTrigger:
    """Finds the push step in a stream of (phase id, stride fraction), one per control step.

    Fires once, ``delay`` steps after an entry into ``spec.phase_id`` at or after ``warmup`` steps with
    ``stance`` as the stance foot, if the gait is still in that phase then; otherwise it waits for the
    next such entry.
    """

    def __init__(self, spec: PhaseSpec, dt: float, warmup_s: float = WARMUP_S, stance: str = STANCE):
        self.spec, self.stance = spec, stance
        self.delay = int(round(spec.delay_s / dt))
        self.warmup = int(round(warmup_s / dt))
        self.prev: int | None = None
        self.entry: int | None = None
        self.step: int | None = None

    def update(self, step: int, phase_id: int, fraction: float) -> bool:
        if self.step is not None:
            return False
        entered = phase_id == self.spec.phase_id and self.prev != phase_id
        self.prev = phase_id
        if entered:
            ok = step >= self.warmup and stance_of(fraction) == self.stance
            self.entry = step if ok else None
        if self.entry is not None and phase_id != self.spec.phase_id:
            self.entry = None  # the phase ended before the delay: wait for the next entry
        if self.entry is not None and step - self.entry == self.delay:
            self.step = step
            return True
        return False


def phase_source(spec: str) -> str:
    """Where a policy's gait phase is read: "policy" (cop), "env" (a residual on the walking gait), or
    "cop_clock" (no gait phase: pushed when the cop gait would be in the phase)."""
    r = resolve(spec)
    if not r.kind.saved:
        return "policy" if r.kind.gait_phase else "cop_clock"
    env_id, kwargs = trained_env(r)
    if env_id == "BipedSlopeResidual-v0" and kwargs.get("base_policy", "cop") == "cop":
        return "env"
    return "cop_clock"


def read_phase(source: str, policy, info: dict[str, Any], row: int = 0) -> tuple[int, float] | None:
    """(phase id, stride fraction) of row ``row`` where ``source`` says (:func:`phase_source`), or None
    for ``cop_clock``; ``info`` is the env's last (for ``env``: its ``phase_features``)."""
    if source == "policy":
        f = policy.phase_features()[row]
    elif source == "env":
        f = info["phase_features"]
    else:
        return None
    return int(round(float(f[2]))), stride_fraction(float(f[0]), float(f[1]))


# --- one episode ----------------------------------------------------------------------------------------
class PushHooks(EpisodeHooks):
    """The push protocol's part of an episode of :func:`~biped_slope_env.eval.runner.run_episodes`.

    Before each step, after the policy's ``predict``: reads the policy's phase (``source``), feeds it to
    ``triggers`` and, at ``push_step``, notes the phase and requests the push ``impulse`` [N s] on the
    hip structure (so it acts from that control step on, during the action of the phase read for it).
    After each step: notes the step that ended the episode (``end_step``) and why.
    """

    def __init__(
        self,
        policy,
        source: str,
        push_step: int | None = None,
        impulse: Sequence[float] | None = None,
        triggers: dict[str, PhaseTrigger] | None = None,
        duration: float = PUSH_DURATION_S,
    ):
        self.policy, self.source, self.push_step, self.triggers = policy, source, push_step, triggers
        self.impulse = np.asarray(impulse, dtype=float) if impulse is not None else None
        self.duration = duration
        self.end_step: int | None = None
        self.end_reason: str | None = None
        self.phase_at_push: tuple[int, float] | None = None

    def before_step(self, ep: Episode, obs: np.ndarray, action: np.ndarray) -> None:
        ph = read_phase(self.source, self.policy, ep.info, ep.row)
        if ph is not None and self.triggers:
            for t in self.triggers.values():
                t.update(ep.t, *ph)
        if ep.t == self.push_step:
            self.phase_at_push = ph
            if self.impulse is not None and np.any(self.impulse != 0.0):
                ep.env.unwrapped.push(self.impulse, duration=self.duration)

    def on_step(self, ep: Episode, obs, action, reward, terminated, truncated, info) -> None:
        if terminated or truncated:
            self.end_step = ep.t - 1
            self.end_reason = str(info["termination_reason"] if terminated else info.get("truncation_reason"))


def push_episode(
    env,
    policy,
    source: str,
    slope_deg: float,
    seed: int,
    max_steps: int,
    push_step: int | None = None,
    impulse: Sequence[float] | None = None,
    triggers: dict[str, PhaseTrigger] | None = None,
    duration: float = PUSH_DURATION_S,
) -> dict[str, Any]:
    """Run one episode of at most ``max_steps`` control steps, pushing at ``push_step`` (if an impulse).

    ``triggers`` are fed the policy's phase every step (to find push steps); :class:`PushHooks` on
    :func:`~biped_slope_env.eval.runner.run_episode`, on flat ground across (cross slope 0). Returns
    the end (``end_step``: the step that ended the episode, or None), why, and the phase at
    ``push_step``.
    """
    hooks = PushHooks(policy, source, push_step, impulse, triggers, duration)
    run_episode(env, policy, float(slope_deg), 0.0, int(seed), max_steps, 0.0, hooks=hooks)
    return {
        "end_step": hooks.end_step,
        "end_reason": hooks.end_reason,
        "fell": hooks.end_reason in FALL_REASONS,
        "phase_at_push": None if hooks.phase_at_push is None else list(hooks.phase_at_push),
    }


def _survived(ep: dict[str, Any], push_step: int, window: int) -> bool:
    return ep["end_step"] is None or ep["end_step"] >= push_step + window


def _not_run(
    base: dict[str, Any], clock: dict[str, Any], phase: str, step: int | None, window: int, search_s: float
) -> dict[str, str] | None:
    """Why a chain has nothing to bisect (status and reason), or None: the phase was not reached in the
    unpushed run that sets the clock, or the policy's unpushed run fell before the push + window."""
    if step is None:
        gait = "the cop gait" if clock is not base else "the gait"
        return {
            "status": "phase_not_reached",
            "why": f"{gait} did not reach {phase} with the {STANCE} foot in stance within {search_s:g} s "
            f"(its unpushed run ended: {clock['end_reason'] or 'no'})",
        }
    if not _survived(base, step, window):
        t_end = (base["end_step"] + 1) * base["dt"]
        return {
            "status": "falls_unpushed",
            "why": f"the unpushed run ended ({base['end_reason']}) at {t_end:.2f} s, before push + window",
        }
    return None


# --- tasks (one process each; sharded by the caller) --------------------------------------------------
def baseline_task(
    spec: str, slope: float, seed: int, phases: Sequence[str], search_s: float
) -> dict[str, Any]:
    """Unpushed episode of a policy: its push steps (if it has a gait phase) and when it ended."""
    env, policy = cached_policy(spec)
    source = phase_source(spec)
    dt = float(env.unwrapped.dt)
    triggers = {p: PhaseTrigger(PHASES[p], dt) for p in phases} if source != "cop_clock" else None
    ep = push_episode(env, policy, source, slope, seed, int(round(search_s / dt)), triggers=triggers)
    return {
        "spec": spec,
        "slope_deg": float(slope),
        "source": source,
        "dt": dt,
        "push_steps": {p: t.step for p, t in triggers.items()} if triggers else None,
        "end_step": ep["end_step"],
        "end_reason": ep["end_reason"],
    }


def chain_task(
    spec: str,
    slope: float,
    seed: int,
    phase: str,
    direction: str,
    push_step: int,
    max_impulse: float,
    iterations: int,
    window_s: float,
) -> dict[str, Any]:
    """Bisection of the survivable impulse for one (policy, slope, phase, direction)."""
    env, policy = cached_policy(spec)
    source = phase_source(spec)
    dt = float(env.unwrapped.dt)
    window = int(round(window_s / dt))
    unit = np.array(DIRECTIONS[direction][1])
    trials: list[dict[str, Any]] = []

    def trial(j: float) -> bool:
        ep = push_episode(env, policy, source, slope, seed, push_step + window, push_step, j * unit)
        if source != "cop_clock":
            got = ep["phase_at_push"]
            if got is None or got[0] != PHASES[phase].phase_id:
                raise RuntimeError(
                    f"{spec} on {slope:g} deg: phase {got} at the push step {push_step}, expected "
                    f"{PHASE_NAMES[PHASES[phase].phase_id]}; the episode is not deterministic"
                )
        ok = _survived(ep, push_step, window)
        after = None if ep["end_step"] is None else round((ep["end_step"] + 1 - push_step) * dt, 3)
        trials.append({"impulse_ns": j, "survived": ok, "end_reason": ep["end_reason"], "end_after_s": after})
        return ok

    # The caller has checked that the policy survives this window unpushed (its baseline run).
    lo, hi = 0.0, float(max_impulse)
    if trial(hi):
        status, lo, hi = "survives_max", hi, None
    else:
        status = "bracketed"
        for _ in range(iterations):
            mid = 0.5 * (lo + hi)
            if trial(mid):
                lo = mid
            else:
                hi = mid
    return {
        "spec": spec,
        "slope_deg": float(slope),
        "phase": phase,
        "direction": direction,
        "axis": DIRECTIONS[direction][0],
        "phase_source": source,
        "push_step": push_step,
        "push_time_s": round(push_step * dt, 3),
        "status": status,
        "survived_ns": lo,
        "fell_ns": hi,
        "survived_dv_mps": None if lo is None else lo / ROBOT_MASS_KG,
        "trials": trials,
    }


# --- the protocol -----------------------------------------------------------------------------------
def check_options(opts: dict[str, Any]) -> dict[str, Any]:
    """Validate the protocol's options (UsageError naming the bad one); returns them with defaults."""
    defaults = {"phases": list(PHASES), "directions": list(DIRECTIONS), "seed": 0}
    o = options_over("push-recovery", QUICK, defaults, opts)
    o["slopes"] = check_angles("push slopes", o["slopes"])
    for key, allowed in (("phases", PHASES), ("directions", DIRECTIONS)):
        vals = list(o[key])
        bad = [v for v in vals if v not in allowed]
        if bad or not vals:
            raise UsageError(f"push {key} must be a non-empty list of {list(allowed)}, got {vals}")
        o[key] = vals
    it = o["iterations"]
    check_int("push iterations", it, 1, 20)
    for key, hi in (("max_impulse", 5.0), ("window_s", 60.0)):
        v = o[key]
        if isinstance(v, bool) or not isinstance(v, int | float) or not (0 < v <= hi):
            raise UsageError(f"push {key} must be a number in (0, {hi:g}], got {v!r}")
        o[key] = float(v)
    check_int("push seed", o["seed"], 0)
    return o


def run_protocol(
    use: Sequence[tuple[str, str]],
    options: dict[str, Any] | None = None,
    where: Execution = ONE_WORKER,
) -> dict[str, Any]:
    """Run the protocol for ``use`` = [(label, spec)]; returns the JSON section (meta, chains, summary)."""
    from tqdm.auto import tqdm

    o = check_options(options or {})
    search_s = SEARCH_S + o["window_s"]
    specs = {spec for _, spec in use}
    sources = {spec: phase_source(spec) for spec in specs}
    base_specs = sorted(specs | ({"cop"} if "cop_clock" in sources.values() else set()))

    def run(fn, args, desc):
        with tqdm(total=len(args), desc=desc, unit="task", file=sys.stderr) as bar:
            try:
                return parallel_map(fn, args, **where.kwargs(), progress=bar.update)
            except ImportError as e:
                raise UsageError(str(e)) from None

    base_args = [(spec, s, o["seed"], o["phases"], search_s) for spec in base_specs for s in o["slopes"]]
    baselines = {(b["spec"], b["slope_deg"]): b for b in run(baseline_task, base_args, "push: unpushed runs")}

    chains_args, skipped = [], []
    for label, spec in use:
        for s in o["slopes"]:
            b = baselines[(spec, s)]
            clock = baselines[("cop", s)] if sources[spec] == "cop_clock" else b
            window = int(round(o["window_s"] / b["dt"]))
            for p in o["phases"]:
                step = clock["push_steps"][p]
                why = _not_run(b, clock, p, step, window, search_s - o["window_s"])
                for d in o["directions"]:
                    key = {"policy": label, "slope_deg": s, "phase": p, "direction": d}
                    if why is not None:
                        skipped.append({**key, "push_step": step, **why})
                        continue
                    args = (spec, s, o["seed"], p, d, step, o["max_impulse"], o["iterations"], o["window_s"])
                    chains_args.append((label, args))
    results = run(chain_task, [a for _, a in chains_args], "push: bisections")
    chains = [{"policy": label, **r} for (label, _), r in zip(chains_args, results, strict=True)]
    for c in chains:
        c.pop("spec")
    labels = [label for label, _ in use]
    return {
        "meta": {
            **o,
            "warmup_s": WARMUP_S,
            "stance": STANCE,
            "push_duration_s": PUSH_DURATION_S,
            "phases_def": {p: PHASES[p].what for p in o["phases"]},
            "directions_def": {d: DIRECTIONS[d][1] for d in o["directions"]},
            "phase_source": {label: sources[spec] for label, spec in use},
            "resolution_ns": o["max_impulse"] / 2 ** o["iterations"],
            "definitions": DEFINITIONS,
        },
        "chains": chains,
        "not_run": skipped,
        "summary": summarize(chains + skipped, labels),
    }


DEFINITIONS = {
    "survived_ns": "largest impulse [N s] the policy survived in the bisection (no fall within window_s "
    "after the push); null when it falls unpushed",
    "fell_ns": "smallest impulse [N s] that felled it; null when it survived max_impulse",
    "survived_dv_mps": "survived_ns / 4.12 kg: the change of the robot's velocity the push gives [m/s]",
    "status": "bracketed (survived_ns < true limit <= fell_ns), survives_max, falls_unpushed, or "
    "phase_not_reached",
    "push_step": "control step at which the push starts (its time: push_time_s)",
    "phase_source": "policy (cop's phase_features), env (the residual env's phase features) or cop_clock "
    "(the step at which the cop gait is in the phase, for a policy without a gait phase)",
    "worst_ns": "per policy and axis: the smallest survived_ns over slopes, phases and both signs (a push "
    "it survives at every tested moment); null if any chain falls unpushed or was not run",
}


def summarize(chains: Sequence[dict[str, Any]], labels: Sequence[str]) -> list[dict[str, Any]]:
    """Per policy and axis (lateral, fore-aft): the worst case over slopes, phases and signs, and the best."""
    rows = []
    for label in labels:
        for axis in ("lateral", "fore_aft"):
            cs = [c for c in chains if c["policy"] == label and DIRECTIONS[c["direction"]][0] == axis]
            if not cs:
                continue
            vals = [c.get("survived_ns") for c in cs]
            complete = all(v is not None for v in vals)
            found = [v for v in vals if v is not None]
            rows.append(
                {
                    "policy": label,
                    "axis": axis,
                    "chains": len(cs),
                    "worst_ns": min(found) if complete and found else None,
                    "best_ns": max(found) if found else None,
                    "median_ns": float(np.median(found)) if found else None,
                    "falls_unpushed": sum(c["status"] == "falls_unpushed" for c in cs),
                    "not_reached": sum(c["status"] == "phase_not_reached" for c in cs),
                }
            )
    return rows


def _cell(c: dict[str, Any] | None) -> str:
    if c is None:
        return "-"
    st = c["status"]
    if st == "falls_unpushed":
        return "falls unpushed"
    if st == "phase_not_reached":
        return "phase not reached"
    if st == "survives_max":
        return f">= {c['survived_ns']:.2f}"
    return f"{c['survived_ns']:.2f}"


def markdown(section: dict[str, Any], heading: str = "#") -> str:
    """The push-recovery tables: the summary per policy, then one table per policy (slope x phase rows)
    under a heading one level below ``heading`` (the level of the section this text goes in)."""
    m = section["meta"]
    rows = section["chains"] + section["not_run"]
    labels = list(dict.fromkeys(c["policy"] for c in rows))
    lines = [
        f"Largest impulse survived [N s] (no fall within {m['window_s']:g} s of the push), found by "
        f"bisection on [0, {m['max_impulse']:g}] N s in {m['iterations']} halvings (resolution "
        f"{m['resolution_ns']:.3f} N s); push over {m['push_duration_s']:g} s on the hip structure, in "
        f"the slope frame; seed {m['seed']}, cross slope 0. 1 N s changes the 4.12 kg robot's velocity "
        f"by 0.24 m/s. Push moments, with the {m['stance']} foot in stance, after {m['warmup_s']:g} s: "
        + "; ".join(f"`{p}` {what}" for p, what in m["phases_def"].items())
        + ". Phase read from: "
        + ", ".join(f"`{k}` {v}" for k, v in m["phase_source"].items())
        + " (`cop_clock`: no gait phase of its own, pushed when the `cop` gait is in the phase).\n",
        "| policy | axis | worst case (every slope, phase, sign) | median | best | falls unpushed |",
        "|---|---|---|---|---|---|",
    ]

    def ns(v: float | None) -> str:
        return "-" if v is None else f"{v:.2f}"

    for r in section["summary"]:
        lines.append(
            f"| `{r['policy']}` | {r['axis'].replace('_', '-')} | {ns(r['worst_ns'])} | "
            f"{ns(r['median_ns'])} | {ns(r['best_ns'])} | {r['falls_unpushed']} |"
        )
    dirs = m["directions"]
    by = {(c["policy"], c["slope_deg"], c["phase"], c["direction"]): c for c in rows}
    for label in labels:
        lines += [
            "",
            f"{heading}# `{label}`",
            "",
            "| slope [°] | phase | push at [s] | " + " | ".join(f"{d} [N s]" for d in dirs) + " |",
            "|---|---|---|" + "---|" * len(dirs),
        ]
        for s in m["slopes"]:
            for p in m["phases"]:
                cs = [by.get((label, s, p, d)) for d in dirs]
                t = next((c["push_time_s"] for c in cs if c and "push_time_s" in c), None)
                lines.append(
                    f"| {s:g} | {p} | {'-' if t is None else f'{t:.2f}'} | "
                    + " | ".join(_cell(c) for c in cs)
                    + " |"
                )
    return "\n".join(lines) + "\n"
