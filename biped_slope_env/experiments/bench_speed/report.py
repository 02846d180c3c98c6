"""The markdown of a ``biped-slope bench-speed`` result: a table per measurement of
:mod:`biped_slope_env.experiments.bench_speed.measure`, the prose around them, and the targets against
the run."""

from __future__ import annotations

from typing import Any

from tabulate import tabulate

from biped_slope_env.experiments.bench_speed.measure import COP_BATCH_SIZES, VECTOR_ENVS, WORKER_KINDS


def _ran(part: Any) -> bool:
    return isinstance(part, dict)  # a part that did not run is its "not available: <why>" string


# (header, key, decimals) per column of a table
LOOP_COLUMNS = (
    ("control Hz", "control_hz", 0),
    ("loop us", "loop_us", 1),
    ("controller us", "controller_us", 1),
    ("env.step us", "env_step_us", 1),
    ("raw us", "raw_mj_step_us", 1),
    ("physics steps/s", "physics_steps_per_s", 0),
    ("raw steps/s", "raw_physics_steps_per_s", 0),
    ("fraction of raw", "fraction_of_raw", 3),
    ("overhead us", "overhead_us", 1),
    ("fraction (CPU time)", "cpu_fraction_of_raw", 3),
    ("overhead us (CPU time)", "cpu_overhead_us", 1),
)
VECTOR_COLUMNS = (
    ("env", "env", 0),
    ("actions", "actions", 0),
    ("threads", "n_threads", 0),
    ("env steps/s", "env_steps_per_s", 0),
    ("raw control steps/s (1 thread)", "raw_control_steps_per_s_one_thread", 0),
    ("cores", "cores", 0),
    ("limit", "physical_limit_env_steps_per_s", 0),
    ("rows", "rows", 0),
    ("fraction of limit", "fraction_of_limit", 3),
    ("CPU us per env step", "cpu_us_per_env_step", 1),
    ("raw CPU us", "raw_cpu_us_per_control_step", 1),
    ("fraction (CPU time)", "cpu_fraction_of_limit", 3),
    ("cores in use", "cores_in_use", 2),
)
WORKER_COLUMNS = (("1 worker", "1", 0), ("2 workers", "2", 0), ("2 / 1", "ratio_2_over_1", 2))
COP_COLUMNS = (
    ("vectorised us", "vectorised_us", 1),
    ("one WalkingGait per row us", "per_row_us", 1),
    ("per row / vectorised", "per_row_over_vectorised", 2),
)
PROFILE_COLUMNS = (
    ("before_physics us", "before_physics_us", 1),
    ("physics us", "physics_us", 1),
    ("after_physics us", "after_physics_us", 1),
    ("step us", "step_us", 1),
    ("Python us", "python_us", 1),
    ("Python share", "python_share", 3),
)
PPO_RESULTS = ("ppo", "ppo_walker2d", "ppo_physics_only", "ppo_null")  # the result keys, in order
PPO_COLUMNS = (
    ("vec env", "vec", 0),
    ("env steps", "env_steps", 0),
    ("wall s", "wall_s", 2),
    ("env steps/s", "env_steps_per_s", 0),
    ("collection env steps/s", "collect_env_steps_per_s", 0),
    ("update s per rollout", "update_s_per_rollout", 2),
)


def _fmt(v: Any, nd: int = 1) -> str:
    if v is None:
        return "-"
    return f"{v:,.{nd}f}" if isinstance(v, float) else str(v)


def _table(first: str, columns: tuple, parts: dict[str, Any]) -> list[str]:
    """A markdown table of ``parts`` (name: dict of figures, or "not available: <why>"), one per row."""
    rows = [
        [name, *(_fmt(p[key], nd) for _, key, nd in columns)] if _ran(p) else [name, p]
        for name, p in parts.items()
    ]
    return tabulate(
        rows, [first, *(h for h, _, _ in columns)], tablefmt="github", disable_numparse=True
    ).splitlines()


def _goal(name: str, goal: float | None, met: bool | None) -> list[str]:
    sign = "<= " if "overhead" in name else ">= "
    return [
        "-" if goal is None else sign + _fmt(goal, 3),
        "not available" if met is None else ("yes" if met else "no"),
    ]


def _ppo_label(name: str, p: Any) -> str:
    """A PPO run's row: its env id, and for the ceilings what of the env ran."""
    if not _ran(p):
        return name
    labels = {"physics_only": f"{p['env_id']}, physics only", "null": "null env"}
    return labels.get(p.get("peer"), p["env_id"])


def to_markdown(res: dict[str, Any], ramps_slope_deg: tuple[float, float]) -> str:
    """A ``biped-slope bench-speed`` result as markdown tables (``ramps_slope_deg``: the slope range of
    the ramps of its ``terrain_cost``)."""
    loops, vec, workers, cop, ppo = (
        res["loops"],
        res["vector"],
        res["workers"],
        res["cop_predict"],
        res["ppo"],
    )
    raw, ctrl, cost = (
        res["raw_mj_step_per_s"],
        res["controller_us_per_call"]["cop_walking"],
        res["terrain_cost"],
    )
    lines = [
        "# bench-speed",
        "",
        f"`{res['command']}` on {res['machine']}; "
        + ", ".join(f"{k} {v}" for k, v in res["versions"].items())
        + ".",
        f"Load average (1, 5, 15 min) at the start {res['load_average_at_start']}, at the end "
        f"{res['load_average_at_end']}.",
        "Medians over blocks of control steps; each block is compared with bare `mj_step` replayed on the",
        "states it visited (raw). Overhead = loop - raw per control step; fraction = raw / loop.",
        "",
        *_table("loop", LOOP_COLUMNS, loops),
        "",
        *(f"- {name}: {r['what']}" for name, r in loops.items() if _ran(r)),
        "",
        f"Raw mj_step/s of the model on the visited states: standing {_fmt(raw['standing'], 0)}, walking "
        f"{_fmt(raw['walking'], 0)}. CoPWalkingPolicy.predict: {_fmt(ctrl)} us per call (in the loop).",
    ]
    if _ran(cost):
        lines += [
            "",
            f"Terrain cost (walking, ramps {ramps_slope_deg} deg over the plane): loop "
            f"{_fmt(cost['loop_ratio'], 3)}x, env.step {_fmt(cost['env_step_ratio'], 3)}x, raw mj_step "
            f"{_fmt(cost['raw_mj_step_ratio'], 3)}x.",
        ]
    by_workers = {}  # the rates of 1 and 2 workers in the columns "1" and "2"
    for kind in WORKER_KINDS:
        w = workers[kind]
        by_workers[kind] = (
            {**w, "1": w["1"]["env_steps_per_s"], "2": w["2"]["env_steps_per_s"]} if _ran(w) else w
        )
    lines += [
        "",
        f"Workers ({workers['env']}), env steps/s:",
        "",
        *_table("vec env", WORKER_COLUMNS, by_workers),
    ]
    cases = {  # the env id and its kwargs in the column "env"
        name: {**r, "env": r["env_id"] + (f" {r['env_kwargs']}" if r["env_kwargs"] else "")} if _ran(r) else r
        for name, r in vec.items()
        if name not in ("thread_scaling", "bare_physics")
    }
    lines += [
        "",
        f"Vector env (`BipedSlopeVecEnv`, {VECTOR_ENVS} envs in one process), env steps/s against the "
        "physical limit = cores x raw single-thread control steps/s (`mj_step(nstep=frame_skip)`, measured "
        "after each block on copies of the envs' states):",
        "",
        *_table("case", VECTOR_COLUMNS, cases),
    ]
    if "thread_scaling" in vec:
        lines += [
            "",
            f"Thread scaling (zero action, all threads over one): {_fmt(vec['thread_scaling'], 2)}.",
        ]
    bare = vec.get("bare_physics")
    if isinstance(bare, dict):
        lines += [
            "",
            f"The ceiling, bare `mj_step` on {bare['n_data']} MjData with no env Python: "
            f"{_fmt(bare['one_thread'], 0)} control steps/s on one thread, {_fmt(bare['all_threads'], 0)} on "
            f"{bare['threads']} (scaling {_fmt(bare['scaling'], 2)}; a fraction of the limit of "
            f"{_fmt(bare['scaling'] / bare['threads'], 2)} at best).",
        ]
        best = bare["scaling"] / bare["threads"]  # the fraction of the limit bare mj_step reaches
        over = {
            name: vec[name]["fraction_of_limit"] / best
            for name in ("zero_action", "cop_gait_in_env", "cop_gait_batched_predict")
            if _ran(vec.get(name))
        }
        if over:
            lines += [
                "",
                "Each case's fraction of the limit over that best fraction (the engine's share of what the "
                "threads' physics alone reaches on this machine): "
                + ", ".join(f"{n} {_fmt(v, 2)}" for n, v in over.items())
                + ".",
            ]
    if _ran(cop):
        lines += [
            "",
            "`CoPWalkingPolicy.predict` on n rows of walking observations, us per call (the policy runs the "
            f"vectorised gait from {cop['vectorize_from']} rows):",
            "",
            *_table("rows", COP_COLUMNS, {str(n): cop[str(n)] for n in COP_BATCH_SIZES}),
        ]
    if "phase_profile" in res:  # results made before 0.6.0 have no profile
        lines += [
            "",
            "One env's step by phase, us per control step (zero action; the Python share is the step outside "
            "`physics`, which runs under the GIL):",
            "",
            *_table("env", PROFILE_COLUMNS, res["phase_profile"]),
        ]
    rp = res.get("rows_profile")  # results made before 0.6.0 have none
    if _ran(rp):
        lines += [
            "",
            f"`BipedSlope-v0`'s after-physics phase over {rp['n_envs']} rows (`envs.rows.BaseRows`: gather, "
            f"math, infos, state written back) against each env's own `after_physics`, us per env step: "
            f"{_fmt(rp['rows_us'])} against {_fmt(rp['env_after_physics_us'])} "
            f"({_fmt(rp['rows_over_env'], 2)}x).",
        ]
    ppo_rows = {  # by env id, the vec env and its size in the column "vec"
        _ppo_label(name, p): {**p, "vec": f"{p['n_envs']} envs {p['vec_env']}"} if _ran(p) else p
        for name, p in ((n, res[n]) for n in PPO_RESULTS if n in res)  # results before 0.6.0: two
    }
    lines += [
        "",
        "PPO training throughput (the same config and hyperparameters on every env; physics only: the "
        "config env's `mj_step` on the states of a walk, no env Python; null: an env that does nothing):",
        "",
    ]
    lines += _table("env", PPO_COLUMNS, ppo_rows)
    rounds = [
        res[n]["rounds_env_steps_per_s"]
        for n in PPO_RESULTS
        if _ran(res.get(n)) and "rounds_env_steps_per_s" in res[n]
    ]
    if rounds:
        lines += [
            "",
            f"Each the fastest of {len(rounds[0])} rounds, every env in turn in each round; the rounds' env "
            "steps/s: "
            + "; ".join(
                f"{_ppo_label(n, res[n])} " + ", ".join(_fmt(v, 0) for v in res[n]["rounds_env_steps_per_s"])
                for n in PPO_RESULTS
                if _ran(res.get(n))
            )
            + ".",
        ]
    if _ran(ppo):
        overrides = f"; overrides {', '.join(ppo['overrides'])}" if ppo["overrides"] else ""
        lines += [
            "",
            f"`{ppo['config']}` ({ppo['env_kwargs']}, n_steps {ppo['n_steps']}, n_epochs {ppo['n_epochs']}, "
            f"batch {ppo['batch_size']}{overrides}).",
        ]
    sub = workers.get("subproc")
    peaks = ", ".join(_fmt(p) for p in sub["2"]["worker_peak_rss_mb"]) if _ran(sub) else ""
    lines += [
        "",
        f"Memory: {_fmt(res['memory']['rss_mb_per_env'])} MB RSS per env created in one process; "
        f"peak RSS per worker process: {peaks or '-'} MB.",
        "",
    ]
    rows = []
    for name, t in res["targets"].items():
        rows.append([name, _fmt(t["value"], 3), *_goal(name, t["target"], t["met"])])
        if "value_cpu_time" in t:
            rows[-1] += [_fmt(t["value_cpu_time"], 3), *_goal(name, t["target_cpu_time"], t["met_cpu_time"])]
    heads = ["target", "value", "goal", "met", "value (CPU time)", "goal (CPU time)", "met (CPU time)"]
    lines += tabulate(rows, heads, tablefmt="github", disable_numparse=True).splitlines()
    return "\n".join(lines) + "\n"
