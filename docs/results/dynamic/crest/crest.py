"""The hard cells' crest (up 25.3 deg for 0.1 m, then down as steep) for the governed models, after the fix
of the governors' weight on ramps, and what happens there.

    python docs/results/dynamic/crest/crest.py    # from the checkout's root; writes crest.json, crest.md here

1. Every governed model whose hard cells are committed (`command_governor_w` or `climb_power_w` > 0 in its
   meta.json), in the crest cell with the hard cells' 20 seeds x 20 s: the successes now, beside the
   committed hard.json's. Before the fix the governors weighed the ramps' floor boxes too (25,604 kg), so on
   the crest's climb the command was governed to 0.01 mm/s; now it is the robot's 4.12 kg, 8.7 cm/s there.
2. `models/dynamic` in the crest cell: for each fall, where the hip structure and the ankles' midpoint are
   against the crest, the tilt and the speed (the segment the governors read is the one under the ankles).
3. The descent governor (`descent_governor_w`, 2.65 W: 0.25 m/s on -15 deg, the grid's steepest descent, is
   not capped; 19.1 cm/s on -20 deg, 15.3 on -25 deg) on `models/dynamic` and `steep25/s1`: plain -20 and
   -25 deg (8 seeds x 20 s) and the crest, with it and without. It is an env argument on top of each model's
   env, as the evaluation's world (the governor is not part of the policy).
4. The standing pose on ramps: `models/dynamic` on a plane of -1.1 deg (8 seeds x 20 s) with q_stand's ankle
   pitch offset by 0 and by -/+2.69 deg, the offset a kink from +1.59 to -1.1 deg gave every target while
   q_stand was held at the first segment's (the env now moves it with the floor, `envs.floor.restand`).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from biped_slope_env.eval.envelope import episode_setup
from biped_slope_env.eval.hard import CELLS, QUICK
from biped_slope_env.eval.metrics import default_success_distance
from biped_slope_env.eval.runner import Task, cached_policy, run_tasks
from biped_slope_env.model import constants as C
from biped_slope_env.provenance import command_line, versions

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[3]
CREST = next(c for c in CELLS if c.name == "crest")
SECONDS = QUICK.seconds
DESCENT_W = 2.65
DESCENT_MODELS = ("models/dynamic", "docs/results/dynamic/steep25/s1/model")
WORKERS = 2


def governed_runs() -> list[tuple[Path, str, float | None, int]]:
    """(committed hard.json, model, command or None, its crest successes) for every governed model."""
    out = []
    for f in sorted((ROOT / "docs/results").rglob("hard.json")):
        d = json.loads(f.read_text())
        command = d.get("meta", {}).get("command_speed_mps")
        by_policy: dict[str, list[dict]] = {}
        for r in d.get("episodes", []):
            if r.get("cell") == "crest":
                by_policy.setdefault(r["policy"], []).append(r)
        for policy, records in by_policy.items():
            meta = ROOT / policy / "meta.json"
            if not meta.exists():
                continue
            kw = json.loads(meta.read_text()).get("env_kwargs") or {}
            if kw.get("command_governor_w", 0.0) > 0.0 or kw.get("climb_power_w", 0.0) > 0.0:
                out.append((f.relative_to(ROOT), policy, command, sum(r["success"] for r in records)))
    return out


def crest_tasks(policy: str, extra: dict | None = None, command: float | None = None) -> list[Task]:
    tasks = []
    for i in range(QUICK.episodes):
        slope, cross, kw, options = episode_setup(CREST.axis, CREST.value, i)
        kw = {**(kw or {}), **(extra or {})}
        if command is not None:
            kw["command_speed_mps"] = command
        tasks.append(Task(policy, slope, cross, i, kw, options))
    return tasks


def run(tasks: list[Task]) -> list[dict]:
    return run_tasks(tasks, SECONDS, default_success_distance(SECONDS), workers=WORKERS, desc="crest")


def counts(records: list[dict]) -> dict:
    ok = [r for r in records if r["success"]]
    return {
        "episodes": len(records),
        "successes": len(ok),
        "falls": sum(r["fell"] for r in records),
        "speed_mps": sum(r["mean_speed_mps"] for r in ok) / len(ok) if ok else None,
    }


def fall_geometry(policy: str) -> list[dict]:
    """For each crest seed: at the episode's end, the hip structure's and the ankles' midpoint's x past the
    crest [m], the hip structure's tilt [deg] and the low-passed speed [m/s], and the largest target."""
    out = []
    for i in range(QUICK.episodes):
        slope, cross, kw, options = episode_setup(CREST.axis, CREST.value, i)
        env, pol = cached_policy(policy, kw)
        obs, info = env.reset(seed=i, options=options)
        u = env.unwrapped
        kink = u.floor.terrain.x[1]
        target = 0.0
        for _ in range(int(round(SECONDS / u.dt))):
            action, _ = pol.predict(obs, deterministic=True)
            obs, _, term, trunc, info = env.step(action)
            target = max(target, info["target_speed_mps"])
            if term or trunc:
                break
        torso = u.data.body("torso")
        ankles = u._views.ankles_of(u._views.xpos.tolist())
        out.append(
            {
                "seed": i,
                "end": info["termination_reason"] or info["truncation_reason"] or "time_limit",
                "time_s": u.elapsed_steps * u.dt,
                "hip_past_crest_m": float(torso.xpos[0] - kink),
                "ankles_past_crest_m": 0.5 * (ankles[0] + ankles[3]) - kink,
                "segment": u.floor.segment,
                "tilt_deg": math.degrees(math.acos(min(1.0, float(torso.xmat[8])))),
                "speed_mps": info["speed_mps"],
                "max_target_mps": target,
            }
        )
    return out


def pose_offsets(policy: str, slope_deg: float, offsets_deg: tuple[float, ...]) -> list[dict]:
    """Falls of ``policy`` on a plane of ``slope_deg`` with its standing pose's ankle pitch moved by each
    offset [deg] after reset (8 seeds x 20 s)."""
    env, pol = cached_policy(policy, None)
    pitch = [i for i, n in enumerate(C.ACTUATORS) if n in (C.ACT_ANKLE_PITCH_L, C.ACT_ANKLE_PITCH_R)]
    out = []
    for off in offsets_deg:
        falls = 0
        for seed in range(8):
            obs, _ = env.reset(seed=seed, options={"slope_deg": slope_deg, "cross_slope_deg": 0.0})
            u = env.unwrapped
            q = list(u.servo.q_stand)
            for i in pitch:
                q[i] += math.radians(off)
            u.servo.stand(q)
            for _ in range(int(round(SECONDS / u.dt))):
                action, _ = pol.predict(obs, deterministic=True)
                obs, _, term, trunc, _ = env.step(action)
                if term or trunc:
                    break
            falls += bool(term)
        out.append({"slope_deg": slope_deg, "ankle_pitch_offset_deg": off, "episodes": 8, "falls": falls})
    return out


def fmt(v: float | None, scale: float = 100.0, digits: int = 1) -> str:
    return "-" if v is None else f"{v * scale:.{digits}f}"


def main() -> None:
    runs = governed_runs()
    groups: dict[tuple[str, float | None], list[tuple[Path, int]]] = {}
    for f, policy, command, before in runs:
        groups.setdefault((policy, command), []).append((f, before))
    now = {}
    for policy, command in groups:
        now[(policy, command)] = counts(run(crest_tasks(policy, command=command)))
    descent = {}
    for policy in DESCENT_MODELS:
        for w in (0.0, DESCENT_W):
            extra = {"descent_governor_w": w} if w else None
            plain = [Task(policy, s, 0.0, seed, extra) for s in (-20.0, -25.0) for seed in range(8)]
            r = run(plain)
            descent[(policy, w)] = {
                "-20": counts([x for x in r if x["slope_deg"] == -20.0]),
                "-25": counts([x for x in r if x["slope_deg"] == -25.0]),
                "crest": counts(run(crest_tasks(policy, extra))),
            }
    geometry = fall_geometry("models/dynamic")
    offsets = pose_offsets("models/dynamic", -1.1, (0.0, -2.69, 2.69))

    result = {
        "command": command_line(),
        "versions": versions(),
        "cell": CREST.__dict__,
        "episodes": QUICK.episodes,
        "seconds": SECONDS,
        "governed": [
            {
                "policy": p,
                "command_speed_mps": c,
                "committed": [{"hard_json": str(f), "successes": b} for f, b in groups[(p, c)]],
                **now[(p, c)],
            }
            for p, c in groups
        ],
        "fall_geometry": geometry,
        "pose_offsets": offsets,
        "descent_governor_w": DESCENT_W,
        "descent": [
            {"policy": p, "descent_governor_w": w, **{k: v for k, v in d.items()}}
            for (p, w), d in descent.items()
        ],
    }
    (HERE / "crest.json").write_text(json.dumps(result, indent=1) + "\n")

    lines = [
        "Made by `python docs/results/dynamic/crest/crest.py` (20 seeds x 20 s per cell, the hard cells').",
        "",
        "Every governed model in the crest cell, with the governors' weight fixed (the robot's 4.12 kg):",
        "",
        "| model | command [m/s] | committed hard.json: successes of 20 | now: successes / falls of 20 |",
        "|---|---|---|---|",
    ]
    for p, c in groups:
        before = ", ".join(str(b) for _, b in groups[(p, c)])
        n = now[(p, c)]
        lines.append(f"| `{p}` | {'top' if c is None else c} | {before} | {n['successes']} / {n['falls']} |")
    lines += [
        "",
        "`models/dynamic`'s crest episodes, at their end (x past the crest; the governors read the segment",
        "under the ankles' midpoint):",
        "",
        "| seed | end | time [s] | hip structure past crest [cm] | ankles' midpoint past crest [cm] "
        "| tilt [deg] | speed [cm/s] | largest target [cm/s] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for g in geometry:
        lines.append(
            f"| {g['seed']} | {g['end']} | {g['time_s']:.2f} | {fmt(g['hip_past_crest_m'])} | "
            f"{fmt(g['ankles_past_crest_m'])} | {g['tilt_deg']:.1f} | {fmt(g['speed_mps'])} | "
            f"{fmt(g['max_target_mps'])} |"
        )
    lines += [
        "",
        f"The descent governor at {DESCENT_W} W (successes / falls; plain slopes of 8 seeds, the crest 20):",
        "",
        "| model | descent governor [W] | -20 deg | -25 deg | crest | speed on -20 / -25 [cm/s] |",
        "|---|---|---|---|---|---|",
    ]
    for (p, w), d in descent.items():
        cells = " | ".join(f"{d[k]['successes']} / {d[k]['falls']}" for k in ("-20", "-25", "crest"))
        lines.append(
            f"| `{p}` | {w:g} | {cells} | {fmt(d['-20']['speed_mps'])} / {fmt(d['-25']['speed_mps'])} |"
        )
    lines += [
        "",
        "`models/dynamic` on a plane of -1.1 deg, its standing pose's ankle pitch offset (8 seeds x 20 s):",
        "",
        "| ankle pitch offset [deg] | falls of 8 |",
        "|---|---|",
    ]
    lines += [f"| {o['ankle_pitch_offset_deg']:g} | {o['falls']} |" for o in offsets]
    (HERE / "crest.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
