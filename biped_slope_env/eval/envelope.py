"""The envelope of the analytic gait: where it stops succeeding, one axis at a time.

For each axis (:data:`AXES`) everything else stays nominal (flat floor, no randomisation);
:func:`episode_setup` and :func:`tasks_at` build the episodes of a point on an axis, and
:func:`run_envelope` bisects for the 50 % success point of a policy: both ends of the axis's bracket
are run first (the nominal end must succeed in >= 50 % of the episodes, the far end in < 50 %, else
the point lies outside the bracket and the table says so), then ``halvings`` midpoints, each with
``episodes`` episodes (seeds ``seed, seed+1, ...``, the same at every point). The axes advance
together, one round of tasks per halving, sharded over ``workers``
(:func:`biped_slope_env.eval.runner.run_tasks`). Success, as everywhere: no fall and a mean speed
>= 1 cm/s (``0.01 m/s x seconds``).

The result per axis: the last value with >= 50 % success (``last_pass``) and the first with < 50 %
(``first_fail``), their successes and Wilson 95 % intervals (``scipy.stats.binomtest``), and the 50 %
point interpolated linearly between them. The jobs ``biped-slope envelope``
(:mod:`biped_slope_env.experiments.envelope`) and ``biped-slope hard`` (its cells are points of these
axes) use it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from biped_slope_env.errors import UsageError
from biped_slope_env.eval.metrics import default_success_distance
from biped_slope_env.eval.runner import Task, run_tasks
from biped_slope_env.eval.sections import success_counts
from biped_slope_env.sim.terrain import FLOOR_AHEAD_M
from biped_slope_env.validation import check_int

KINK_AT_M = 0.1  # [m] from the start to the kink: the toes (75 mm ahead of the ankles) stay before it,
# and half the success distance of a 20 s episode (0.2 m) lies past it
FRICTION_SLOPE_DEG = 10.0  # the friction_uphill axis's gradient: slipping sends the robot back, a failure
# (downhill, a robot sliding forward without falling would count as a success)
PUSH_TIME_S = (2.0, 10.0)  # window of the push [s]


@dataclass(frozen=True)
class Axis:
    """One axis of the envelope: its unit, the nominal end (``good``), the far end (``bad``)."""

    name: str
    unit: str
    good: float
    bad: float
    meaning: str
    integer: bool = False


AXES: dict[str, Axis] = {
    a.name: a
    for a in (
        Axis("uphill", "deg", 10.0, 30.0, "plane of this gradient, uphill"),
        Axis("downhill", "deg", 10.0, 30.0, "plane of this gradient, downhill"),
        Axis(
            "cross_slope",
            "deg",
            10.0,
            30.0,
            "flat along the walk, this cross slope (sign alternates by seed)",
        ),
        Axis(
            "kink_up_down",
            "deg",
            10.0,
            60.0,
            f"ramps: +d/2 then -d/2 deg, kink {KINK_AT_M} m ahead (a crest of gradient change d)",
        ),
        Axis(
            "kink_down_up",
            "deg",
            10.0,
            60.0,
            f"ramps: -d/2 then +d/2 deg, kink {KINK_AT_M} m ahead (a valley of gradient change d)",
        ),
        Axis("friction", "-", 0.9, 0.05, "flat floor, this friction coefficient (floor and soles)"),
        Axis(
            "friction_uphill",
            "-",
            0.9,
            0.05,
            f"{FRICTION_SLOPE_DEG:g} deg uphill, this friction coefficient (floor and soles)",
        ),
        Axis("push_lateral", "N s", 0.2, 5.0, f"flat, one lateral push (+-y) at a time in {PUSH_TIME_S} s"),
        Axis("push_fore_aft", "N s", 0.2, 5.0, f"flat, one fore-aft push (+-x) at a time in {PUSH_TIME_S} s"),
        Axis(
            "action_latency", "steps", 0.0, 5.0, "flat, the action applied this many 10 ms steps late", True
        ),
        Axis("mass_scale", "x", 1.0, 3.0, "flat, every link's mass and inertia scaled by this factor"),
        Axis(
            "com_offset", "m", 0.0, 0.05, "flat, each link's CoM moved by up to this much per axis (random)"
        ),
    )
}


def episode_setup(axis: str, value: float, seed: int) -> tuple[float, float, dict | None, dict | None]:
    """(slope label, cross label, env kwargs, reset options) of one episode at ``value`` on ``axis``."""
    if axis not in AXES:
        raise UsageError(f"unknown axis {axis!r}; allowed: {list(AXES)}")
    v = float(value)
    rand = None
    if axis == "uphill":
        return v, 0.0, None, None
    if axis == "downhill":
        return -v, 0.0, None, None
    if axis == "cross_slope":
        return 0.0, v if seed % 2 == 0 else -v, None, None
    if axis in ("kink_up_down", "kink_down_up"):
        first = v / 2 if axis == "kink_up_down" else -v / 2
        profile = [[KINK_AT_M, first], [FLOOR_AHEAD_M - KINK_AT_M, -first]]
        return first, 0.0, {"terrain": "ramps"}, {"profile": profile, "cross_slope_deg": 0.0}
    if axis == "friction":
        rand = {"friction": [v, v]}
    elif axis == "friction_uphill":
        return FRICTION_SLOPE_DEG, 0.0, {"randomization": {"friction": [v, v]}}, None
    elif axis in ("push_lateral", "push_fore_aft"):
        direction = "lateral" if axis == "push_lateral" else "fore_aft"
        rand = {"push_impulse": [v, v], "push_direction": direction, "push_time": list(PUSH_TIME_S)}
    elif axis == "action_latency":
        rand = {"action_latency": [int(v), int(v)]}
    elif axis == "mass_scale":
        rand = {"mass_scale": [v, v]}
    elif axis == "com_offset":
        rand = {"com_offset": v}
    return 0.0, 0.0, {"randomization": rand}, None


def tasks_at(policy: str, axis: str, value: float, episodes: int, seed: int) -> list[Task]:
    """The tasks of ``episodes`` seeds at one point of an axis."""
    out = []
    for i in range(episodes):
        slope, cross, kwargs, options = episode_setup(axis, value, seed + i)
        out.append(Task(policy, slope, cross, seed + i, kwargs, options))
    return out


def point(axis: str, value: float, records: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Summary of one point: successes, falls, Wilson interval, mean speed."""
    speeds = [r["mean_speed_mps"] for r in records if not r["fell"]]
    return {
        "axis": axis,
        "value": value,
        **success_counts(records),
        "speed_mps": sum(speeds) / len(speeds) if speeds else None,
    }


def _midpoint(a: Axis, good: float, bad: float) -> float | None:
    if a.integer:
        return None if abs(bad - good) <= 1 else float(round((good + bad) / 2))
    return (good + bad) / 2


def _result(a: Axis, points: list[dict[str, Any]]) -> dict[str, Any]:
    """The axis's bracket of the 50 % point from its evaluated points (in the order they ran)."""
    sign = 1.0 if a.bad > a.good else -1.0
    ordered = sorted(points, key=lambda p: sign * p["value"])
    passes = [p for p in ordered if p["success_rate"] >= 0.5]
    last_pass = passes[-1] if passes else None
    beyond = [p for p in ordered if last_pass is None or sign * p["value"] > sign * last_pass["value"]]
    first_fail = next((p for p in beyond if p["success_rate"] < 0.5), None)
    if last_pass is None:
        where, estimate = "below the bracket (the nominal end fails)", None
    elif first_fail is None:
        where, estimate = "beyond the bracket (the far end succeeds)", None
    else:
        where = "inside"
        r0, r1 = last_pass["success_rate"], first_fail["success_rate"]
        t = (r0 - 0.5) / (r0 - r1)
        estimate = last_pass["value"] + t * (first_fail["value"] - last_pass["value"])
    return {
        "axis": a.name,
        "unit": a.unit,
        "meaning": a.meaning,
        "bracket": [a.good, a.bad],
        "where": where,
        "last_pass": last_pass,
        "first_fail": first_fail,
        "p50": estimate,
        "points": ordered,
    }


def run_envelope(
    axes: Sequence[str] | None = None,
    policy: str = "cop",
    episodes: int = 10,
    seconds: float = 20.0,
    halvings: int = 5,
    seed: int = 0,
    workers: int = 2,
    backend: str = "auto",
    address: str | None = None,
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Bisect every axis (module docstring); returns (per-axis results, every episode record)."""
    names = list(AXES) if axes is None else [a.strip() for a in axes if a.strip()]
    unknown = [a for a in names if a not in AXES]
    if unknown or not names:
        raise UsageError(f"axes must name some of {list(AXES)}, got {list(axes or [])}")
    if episodes < 10:
        raise UsageError(f"episodes must be >= 10 per point for the 50 % point, got {episodes}")
    check_int("halvings", halvings, 0)
    success_distance = default_success_distance(seconds)
    run = {"workers": workers, "backend": backend, "address": address}
    points: dict[str, list[dict[str, Any]]] = {n: [] for n in names}
    records: list[dict[str, Any]] = []
    bracket = {n: [AXES[n].good, AXES[n].bad] for n in names}

    def evaluate_round(values: dict[str, float], desc: str) -> None:
        batch, keys = [], []
        for n, v in values.items():
            t = tasks_at(policy, n, v, episodes, seed)
            batch += t
            keys += [(n, v)] * len(t)
        recs = run_tasks(batch, seconds, success_distance, desc=desc, **run)
        by: dict[tuple[str, float], list[dict[str, Any]]] = {}
        for key, r in zip(keys, recs, strict=True):
            r = {**r, "axis": key[0], "axis_value": key[1]}
            records.append(r)
            by.setdefault(key, []).append(r)
        for (n, v), rs in by.items():
            points[n].append(point(n, v, rs))

    evaluate_round({n: AXES[n].good for n in names}, "envelope: nominal ends")
    evaluate_round({n: AXES[n].bad for n in names}, "envelope: far ends")
    live = [n for n in names if points[n][0]["success_rate"] >= 0.5 > points[n][1]["success_rate"]]
    for h in range(halvings):
        mids = {}
        for n in live:
            m = _midpoint(AXES[n], *bracket[n])
            if m is not None:
                mids[n] = m
        if not mids:
            break
        evaluate_round(mids, f"envelope: halving {h + 1}/{halvings}")
        for n, m in mids.items():
            if points[n][-1]["success_rate"] >= 0.5:
                bracket[n][0] = m
            else:
                bracket[n][1] = m
    return [_result(AXES[n], points[n]) for n in names], records


def _fmt_point(p: dict[str, Any] | None, unit: str) -> str:
    if p is None:
        return "-"
    lo, hi = p["success_ci"]
    return f"{p['value']:g} {unit}: {p['successes']}/{p['episodes']} [{lo * 100:.0f}, {hi * 100:.0f} %]"


def markdown(result: dict[str, Any]) -> str:
    m = result["meta"]
    lines = [
        "# The analytic gait's envelope",
        "",
        f"Command: `{m['command']}`",
        "",
        f"`{m['policy']}` (`CoPWalkingPolicy`), one axis at a time, everything else nominal (flat, no "
        f"randomisation). Bisection with {m['episodes_per_point']} episodes of {m['seconds']:g} s per point "
        f"(seeds {m['seed']}..{m['seed'] + m['episodes_per_point'] - 1}, the same at every point), "
        f"{m['halvings']} halvings; success = no fall and >= {m['success_distance_m']:g} m "
        "(1 cm/s). Intervals: Wilson 95 % (scipy.stats.binomtest). The 50 % point is interpolated "
        "between the last point with >= 50 % success and the first with < 50 %.",
        "",
        "| axis | 50 % point | last >= 50 % | first < 50 % | what varies |",
        "|---|---|---|---|---|",
    ]
    for a in result["axes"]:
        p50 = a["where"] if a["p50"] is None else f"{a['p50']:.3g} {a['unit']}"
        lines.append(
            f"| {a['axis']} | {p50} | {_fmt_point(a['last_pass'], a['unit'])} | "
            f"{_fmt_point(a['first_fail'], a['unit'])} | {a['meaning']} |"
        )
    lines += [
        "",
        "## Every point",
        "",
        "| axis | value | success [95 % CI] | falls | speed [cm/s]* |",
        "|---|---|---|---|---|",
    ]
    for a in result["axes"]:
        for p in a["points"]:
            lo, hi = p["success_ci"]
            v = "-" if p["speed_mps"] is None else f"{p['speed_mps'] * 100:.2f}"
            lines.append(
                f"| {a['axis']} | {p['value']:g} {a['unit']} | {p['successes']}/{p['episodes']} "
                f"[{lo * 100:.0f}, {hi * 100:.0f} %] | {p['falls']} | {v} |"
            )
    lines.append("\n\\* mean over the episodes without a fall.")
    return "\n".join(lines) + "\n"


def p50_of(result: dict[str, Any], axis: str) -> float | None:
    """The 50 % point of ``axis`` in an envelope result (None if outside its bracket)."""
    for a in result["axes"]:
        if a["axis"] == axis:
            return a["p50"]
    raise KeyError(axis)
