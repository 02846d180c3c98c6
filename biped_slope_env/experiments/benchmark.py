"""``biped-slope benchmark``: the analytic controller against the learned policies on one seeded grid.

    biped-slope benchmark [--full] [--out DIR] [--policies cop,residual,residual_rand,scratch,fast]
                          [--no-push] [--no-robustness] [--workers N] [--backend {auto,serial,process,ray}]
                          [--address ADDR]

Policies: ``cop`` (the paper's CoP-feedback walking gait, ``CoPWalkingPolicy``), ``residual`` (the
shipped residual PPO in ``models/residual/``, on top of that gait), ``residual_rand`` (the same trained
with domain randomisation, ``models/residual_rand/``) and ``scratch`` (the shipped PPO from scratch in
``models/scratch/``); ``hold``, ``zero`` and model folders can be added. A policy that
is not available (no shipped model, or the gait module missing) is reported and left out; the others
run.

Grid: slopes along the walking direction at cross slope 0, and cross slopes at slope 0, each with the
same seeds for every policy (the seed draws the small initial root velocity):

    default (= --quick)  slopes -15, -10, -5, 0, 5, 10, 15, cross slopes -10, 10; 7 seeds; 20 s episodes
    --full               slopes -15..15 in 2.5 deg steps, cross slopes -10, -5, 5, 10; 5 seeds; 60 s

Every episode runs through :func:`biped_slope_env.eval.runner.run_episodes`; the summaries and
their 95 % intervals are those of ``biped-slope evaluate``. Success: no fall and at least 0.6 m per 60 s
along the slope (``--success-distance`` to change).

Three more sections, each at the same size switch (``--full``) and each left out with its flag:

- push recovery (``--no-push``): the largest lateral and fore-aft impulse each policy survives at three
  gait phases, by bisection (:mod:`biped_slope_env.eval.push`; default: flat ground, 5
  halvings; full: -5, 0, 5 deg, 8 halvings);
- robustness (``--no-robustness``): success with each randomisation term alone and all together
  (:mod:`biped_slope_env.eval.robustness`; default: -5, 0, 5 deg x 2 seeds x 12 s; full:
  -5..5 deg in 2.5 deg steps x 8 seeds x 20 s);
- hard cells (``--no-hard``): cells just past the analytic gait's envelope, where it succeeds in fewer
  than half of the episodes (:mod:`biped_slope_env.eval.hard`; default 10 episodes x 20 s per
  cell, full 30 x 60 s).

Statistics that separate the policies (``bands``): success pooled by band, ``gentle`` (|slope| <= 5,
cross 0), ``steep`` (the other grid cells), ``hard`` (the hard cells) and ``randomised`` (every
robustness row with a randomisation term on), with Wilson intervals; each policy against ``cop`` on
the same episodes (the same cell and seed): the exact McNemar test on success (binomial test of the
discordant pairs) and the ratio of mean speeds over the pairs where neither fell, with a paired
bootstrap 95 % interval (:mod:`biped_slope_env.eval.stats`). The quick run has at least 20
episodes per band and policy.

Episodes and bisection chains are sharded over ``--workers`` local processes, or Ray tasks with
``--backend ray`` or an ``--address`` / ``RAY_ADDRESS`` (:mod:`biped_slope_env.distributed`); the
results are the same on every backend. Writes ``benchmark.json`` (every episode, the summaries, the
grid, the sections), ``benchmark.md`` (success matrix and tables) and ``success_vs_slope.png``.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from biped_slope_env.errors import UsageError
from biped_slope_env.eval import hard as hd
from biped_slope_env.eval import options as opt
from biped_slope_env.eval import push as pr
from biped_slope_env.eval import robustness as rb
from biped_slope_env.eval.checks import check_angles, check_backend, check_run_args
from biped_slope_env.eval.metrics import DEFINITIONS, default_success_distance
from biped_slope_env.eval.outputs import output_folder, write_files
from biped_slope_env.eval.report import markdown_table
from biped_slope_env.eval.runner import Task, run_tasks
from biped_slope_env.eval.sections import Execution
from biped_slope_env.eval.stats import (
    across_seeds,
    paired_speed_ratio,
    paired_success_test,
    summarize,
    wilson_ci,
    wilson_interval,
)
from biped_slope_env.policies.registry import (  # noqa: F401  (KNOWN, resolve_policies: names of old)
    DEFAULT_POLICIES,
    KNOWN,
    SEED_MODELS,
    available_policies,
    resolve_policies,
)
from biped_slope_env.provenance import command_line, cpu, versions
from biped_slope_env.training.saved_policy import total_steps


@dataclass(frozen=True)
class Grid:
    """The benchmark's grid: slopes along the walk (at cross slope 0) and cross slopes (at slope 0)
    [deg], seeds per cell, episode length [s]."""

    slopes: tuple[float, ...]
    cross_slopes: tuple[float, ...]
    seeds: int
    seconds: float


FULL = Grid(
    slopes=tuple(-15.0 + 2.5 * i for i in range(13)),
    cross_slopes=(-10.0, -5.0, 5.0, 10.0),
    seeds=5,
    seconds=60.0,
)
QUICK = Grid(
    slopes=(-15.0, -10.0, -5.0, 0.0, 5.0, 10.0, 15.0), cross_slopes=(-10.0, 10.0), seeds=7, seconds=20.0
)


def grid_cells(slopes: Sequence[float], cross_slopes: Sequence[float]) -> list[tuple[float, float]]:
    """The slope sweep at cross slope 0, then the cross-slope sweep at slope 0 (no cell twice)."""
    cells = [(float(s), 0.0) for s in slopes]
    cells += [(0.0, float(c)) for c in cross_slopes if (0.0, float(c)) not in cells]
    return cells


def plot_success(summary: Sequence[dict[str, Any]], labels: Sequence[str], path: str | Path) -> None:
    """Success rate (Wilson 95 % bars) against slope and against cross slope, one line per policy."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True, gridspec_kw={"width_ratios": [3, 2]})
    for k, (ax, field, other, title) in enumerate(
        (
            (axes[0], "slope_deg", "cross_slope_deg", "along the slope (cross slope 0)"),
            (axes[1], "cross_slope_deg", "slope_deg", "across the slope (slope 0)"),
        )
    ):
        for j, label in enumerate(labels):
            rows = sorted(
                (r for r in summary if r["policy"] == label and r[other] == 0.0), key=lambda r: r[field]
            )
            if not rows:
                continue
            x = np.array([r[field] for r in rows]) + (j - (len(labels) - 1) / 2) * 0.25
            y = np.array([r["success_rate"] for r in rows]) * 100
            # Wilson bounds bracket the rate; the clip only removes rounding below zero.
            lo = np.maximum(y - np.array([r["success_ci"][0] for r in rows]) * 100, 0.0)
            hi = np.maximum(np.array([r["success_ci"][1] for r in rows]) * 100 - y, 0.0)
            ax.errorbar(x, y, yerr=[lo, hi], marker="o", capsize=3, label=label if k == 0 else None)
        ax.set_xlabel(f"{'slope' if field == 'slope_deg' else 'cross slope'} [deg]")
        ax.set_title(title)
        ax.set_ylim(-5, 105)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("success [%] (95 % Wilson interval)")
    fig.legend(loc="lower center", ncol=max(1, len(labels)), frameon=False)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def success_matrix(summary: Sequence[dict[str, Any]], labels: Sequence[str], cells) -> str:
    head = ["policy"] + [f"{s:g}°" if c == 0 else f"cross {c:g}°" for s, c in cells]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    by = {(r["policy"], r["slope_deg"], r["cross_slope_deg"]): r for r in summary}
    for label in labels:
        row = [f"`{label}`"]
        for s, c in cells:
            r = by.get((label, s, c))
            row.append("-" if r is None else f"{r['success_rate'] * 100:.0f} % ({r['successes']}/{r['n']})")
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def _speed(rs: Sequence[dict[str, Any]]) -> float | None:
    """Mean speed of the episodes that did not fall (a fall's forward lunge is not walking)."""
    v = [r["mean_speed_mps"] for r in rs if not r["fell"]]
    return float(np.mean(v)) if v else None


def _thermal(rs: Sequence[dict[str, Any]]) -> tuple[float | None, float | None]:
    """The hottest winding of any episode [deg C], and the mean over the episodes of each one's largest
    RMS torque over the continuous rating (records without them: None)."""
    hot = [r["winding_temp_max_c"] for r in rs if r.get("winding_temp_max_c") is not None]
    rms = [r["rms_torque_over_continuous"] for r in rs if r.get("rms_torque_over_continuous") is not None]
    return (max(hot) if hot else None), (float(np.mean(rms)) if rms else None)


BANDS = ("gentle", "steep", "hard", "randomised")
GENTLE_DEG = 5.0
REFERENCE = "cop"


def band_episodes(
    records: Sequence[dict[str, Any]],
    hard_section: dict[str, Any] | None,
    robust_section: dict[str, Any] | None,
) -> dict[str, list[tuple[tuple, dict[str, Any]]]]:
    """Per band, the (pairing key, record) of every episode: the key names the episode's conditions
    (cell or row, slope, seed), the same for every policy."""
    out: dict[str, list[tuple[tuple, dict[str, Any]]]] = {b: [] for b in BANDS}
    for r in records:
        gentle = r["cross_slope_deg"] == 0 and abs(r["slope_deg"]) <= GENTLE_DEG
        out["gentle" if gentle else "steep"].append(((r["slope_deg"], r["cross_slope_deg"], r["seed"]), r))
    for r in (hard_section or {}).get("episodes", []):
        out["hard"].append(((r["cell"], r["seed"]), r))
    for r in (robust_section or {}).get("episodes", []):
        if r["variant"] != "none":
            out["randomised"].append(((r["variant"], r["slope_deg"], r["seed"]), r))
    return out


def bands(
    records: Sequence[dict[str, Any]],
    labels: Sequence[str],
    hard_section: dict[str, Any] | None = None,
    robust_section: dict[str, Any] | None = None,
) -> list[dict[str, Any]]:
    """Per band and policy: success with its Wilson interval; against ``cop`` (if it ran): the exact
    McNemar test on paired success and the paired speed ratio with its bootstrap interval."""

    rows = []
    for band, eps in band_episodes(records, hard_section, robust_section).items():
        by = {label: {k: r for k, r in eps if r["policy"] == label} for label in labels}
        for label in labels:
            mine = by[label]
            if not mine:
                continue
            k = sum(r["success"] for r in mine.values())
            row: dict[str, Any] = {
                "band": band,
                "policy": label,
                "episodes": len(mine),
                "successes": k,
                "success_rate": k / len(mine),
                "success_ci": list(wilson_ci(k, len(mine))),
                "vs": None,
            }
            ref = by.get(REFERENCE) or {}
            keys = sorted(set(mine) & set(ref), key=str)
            if label != REFERENCE and keys:
                test = paired_success_test(
                    [mine[x]["success"] for x in keys], [ref[x]["success"] for x in keys]
                )
                walked = [x for x in keys if not (mine[x]["fell"] or ref[x]["fell"])]
                speed = paired_speed_ratio(
                    [mine[x]["mean_speed_mps"] for x in walked], [ref[x]["mean_speed_mps"] for x in walked]
                )
                row["vs"] = {"reference": REFERENCE, "success": test, "speed_ratio": speed}
            rows.append(row)
    return rows


def bands_table(rows: Sequence[dict[str, Any]]) -> str:
    """Markdown: one row per band and policy, the paired comparison with cop beside it."""
    lines = [
        "| band | policy | success [95 % CI] | vs cop: only this / only cop | exact McNemar p "
        "| outcomes that would take p across 0.05 | speed ratio to cop [95 % CI] (pairs) |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lo, hi = r["success_ci"]
        cells = [
            r["band"],
            f"`{r['policy']}`",
            f"{r['successes']}/{r['episodes']} = {100 * r['success_rate']:.0f} % "
            f"[{100 * lo:.0f}, {100 * hi:.0f}]",
        ]
        v = r["vs"]
        if v is None:
            cells += ["-", "-", "-", "-"]
        else:
            t, sp = v["success"], v["speed_ratio"]
            ratio = "-" if sp["ratio"] is None else f"{sp['ratio']:.2f}"
            if sp["ci"][0] is not None:
                ratio += f" [{sp['ci'][0]:.2f}, {sp['ci'][1]:.2f}]"
            cross = "> 20" if t["outcomes_to_cross"] is None else str(t["outcomes_to_cross"])
            cells += [
                f"{t['a_only']} / {t['b_only']}",
                f"{t['p_value']:.3g}",
                cross,
                f"{ratio} ({sp['pairs']})",
            ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def overall(records: Sequence[dict[str, Any]], labels: Sequence[str]) -> list[dict[str, Any]]:
    """Per policy: success and falls over the whole grid and over -5..5 degrees (cross slope 0);
    mean speeds over the episodes without a fall; the thermal load (:func:`_thermal`)."""
    rows = []
    for label in labels:
        rs = [r for r in records if r["policy"] == label]
        mid = [r for r in rs if r["cross_slope_deg"] == 0 and abs(r["slope_deg"]) <= 5]
        flat = [r for r in rs if r["cross_slope_deg"] == 0 and r["slope_deg"] == 0]
        k, km = sum(r["success"] for r in rs), sum(r["success"] for r in mid)
        hottest, rms = _thermal(rs)
        rows.append(
            {
                "policy": label,
                "episodes": len(rs),
                "success_rate": k / len(rs) if rs else None,
                "success_ci": list(wilson_interval(k, len(rs))) if rs else [None, None],
                "falls": sum(r["fell"] for r in rs),
                "episodes_within_5deg": len(mid),
                "success_rate_within_5deg": km / len(mid) if mid else None,
                "success_ci_within_5deg": list(wilson_interval(km, len(mid))) if mid else [None, None],
                "mean_speed_within_5deg_mps": _speed(mid),
                "mean_speed_flat_mps": _speed(flat),
                "winding_temp_max_c": hottest,
                "rms_torque_over_continuous_mean": rms,
            }
        )
    return rows


def _overall_table(rows: Sequence[dict[str, Any]]) -> str:
    def pct(x):
        return "-" if x is None else f"{x * 100:.0f} %"

    def ci(c):
        return (
            ""
            if c[0] is None or (isinstance(c[0], float) and math.isnan(c[0]))
            else f" [{c[0] * 100:.0f}, {c[1] * 100:.0f}]"
        )

    def cms(x):
        return "-" if x is None else f"{x * 100:.2f}"

    def num(x, digits):
        return "-" if x is None else f"{x:.{digits}f}"

    def hard(r):
        n = r.get("hard_episodes")
        if not n:
            return "-"
        return f"{r['hard_successes']}/{n} = {pct(r['hard_successes'] / n)}{ci(r['hard_success_ci'])}"

    lines = [
        "| policy | episodes | success (grid) | falls | success on -5..5° | speed on -5..5° [cm/s]* "
        "| speed flat [cm/s]* | hard cells | hottest winding [°C]** | RMS torque / continuous** |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| `{r['policy']}` | {r['episodes']} | {pct(r['success_rate'])}{ci(r['success_ci'])} "
            f"| {r['falls']} | "
            f"{pct(r['success_rate_within_5deg'])}{ci(r['success_ci_within_5deg'])} | "
            f"{cms(r['mean_speed_within_5deg_mps'])} | {cms(r['mean_speed_flat_mps'])} | {hard(r)} | "
            f"{num(r.get('winding_temp_max_c'), 1)} | {num(r.get('rms_torque_over_continuous_mean'), 2)} |"
        )
    lines.append("\n\\* mean over the episodes without a fall.")
    lines.append(
        "\\** the hottest motor winding of any episode (RE25 two-node model, from 25 °C; max. 125 °C), "
        "and the mean over the episodes of the largest drive's RMS torque over its continuous rating."
    )
    return "\n".join(lines) + "\n"


def seed_scores(
    by_model: dict[str, Sequence[dict[str, Any]]],
    cop: Sequence[dict[str, Any]],
    cells: Sequence[tuple[float, float]],
) -> tuple[np.ndarray, np.ndarray]:
    """(success, speed ratio) matrices ``(n_models, n_cells)``: per cell, the success rate and the mean
    speed over the cell's episodes divided by the analytic gait's (``cop``) on the same episodes."""

    def per_cell(rs, key: str) -> list[float]:
        return [
            float(np.mean([r[key] for r in rs if (r["slope_deg"], r["cross_slope_deg"]) == c])) for c in cells
        ]

    success = np.array([per_cell(rs, "success") for rs in by_model.values()])
    speed = np.array([per_cell(rs, "mean_speed_mps") for rs in by_model.values()])
    return success, speed / np.maximum(np.array(per_cell(cop, "mean_speed_mps")), 1e-6)


def seed_section(
    label: str,
    folders: Sequence[str],
    records: Sequence[dict[str, Any]],
    cells: Sequence[tuple[float, float]],
    seed: int,
) -> dict[str, Any]:
    """A learned policy across its training seeds: per seed and aggregated with rliable (IQM and mean,
    stratified bootstrap 95 % intervals) over the grid cells. ``records`` hold every seed model's
    episodes (``policy`` = its folder) and ``cop``'s."""
    cop = [r for r in records if r["policy"] == "cop"]
    by_model = {f: [r for r in records if r["policy"] == f] for f in folders}
    success, ratio = seed_scores(by_model, cop, cells)
    rows = []
    for k, (folder, rs) in enumerate(by_model.items()):
        meta_path = Path(folder) / "meta.json"
        meta = json.loads(meta_path.read_text()) if meta_path.is_file() else {}
        flat = [r["mean_speed_mps"] for r in rs if r["slope_deg"] == 0.0 and r["cross_slope_deg"] == 0.0]
        rows.append(
            {
                "model": folder,
                "train_seed": meta.get("seed"),
                "steps": total_steps(folder),  # with the steps of the models it was fine-tuned from
                "wall_s": meta.get("wall_s"),
                "episodes": len(rs),
                "success_rate": float(np.mean([r["success"] for r in rs])),
                "falls": sum(r["fell"] for r in rs),
                "mean_speed_flat_mps": float(np.mean(flat)) if flat else None,
                "speed_ratio_min": float(ratio[k].min()),
                "speed_ratio_mean": float(ratio[k].mean()),
                "speed_ratio_geomean": float(np.exp(np.mean(np.log(np.maximum(ratio[k], 1e-9))))),
            }
        )
    agg = across_seeds({"success": success, "speed_ratio": ratio}, seed=seed)
    return {
        "policy": label,
        "cells": [list(c) for c in cells],
        "seeds": rows,
        "success_by_cell": success.tolist(),
        "speed_ratio_by_cell": ratio.tolist(),
        "rliable": agg,
        "cop_falls": sum(r["fell"] for r in cop),
    }


def seed_markdown(section: dict[str, Any]) -> str:
    def pct(x):
        return f"{100 * x:.0f} %"

    lines = [
        f"`{section['policy']}` trained on {len(section['seeds'])} seeds of one config, each on the grid "
        "above (the first row is the shipped model). Speed ratio: the mean speed in a cell over the analytic "
        f"gait's in the same cell (cop fell {section['cop_falls']} times on the grid).\n",
        "| model | train seed | steps | success | falls | flat speed [cm/s] "
        "| speed ratio, min / mean / geometric mean over cells |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in section["seeds"]:
        flat = "-" if r["mean_speed_flat_mps"] is None else f"{100 * r['mean_speed_flat_mps']:.2f}"
        lines.append(
            f"| `{r['model']}` | {r['train_seed']} | {r['steps']} | {pct(r['success_rate'])} "
            f"| {r['falls']} | {flat} | {r['speed_ratio_min']:.2f} / {r['speed_ratio_mean']:.2f} / "
            f"{r['speed_ratio_geomean']:.2f} |"
        )
    lines += [
        "",
        "Across seeds (rliable: interquartile mean and mean over every seed x cell score, stratified "
        "bootstrap 95 % intervals; Agarwal et al., 2021):",
        "",
        "| score | IQM [95 % CI] | mean [95 % CI] |",
        "|---|---|---|",
    ]
    for name, a in section["rliable"].items():
        lines.append(
            f"| {name} | {a['iqm']:.3f} [{a['iqm_ci'][0]:.3f}, {a['iqm_ci'][1]:.3f}] | "
            f"{a['mean']:.3f} [{a['mean_ci'][0]:.3f}, {a['mean_ci'][1]:.3f}] |"
        )
    return "\n".join(lines) + "\n"


def benchmark(
    quick: bool = False,
    out: str | Path | None = None,
    policies: str | None = None,
    residual: str = "models/residual",
    scratch: str = "models/scratch",
    slopes: Sequence[float] | None = None,
    cross_slopes: Sequence[float] | None = None,
    seeds: int | None = None,
    seconds: float | None = None,
    seed: int = 0,
    success_distance: float | None = None,
    workers: int = 2,
    argv: opt.Argv = None,
    full: bool = False,
    push: bool = True,
    robustness: bool = True,
    push_options: opt.Hidden[dict[str, Any] | None] = None,
    robustness_options: opt.Hidden[dict[str, Any] | None] = None,
    backend: opt.Backend = "auto",
    hard: bool = True,
    hard_options: opt.Hidden[dict[str, Any] | None] = None,
    address: str | None = None,
) -> dict[str, Any]:
    """Run the benchmark; writes benchmark.json, benchmark.md and success_vs_slope.png into ``out``.

    The quick sizes are the default (``quick=True`` says so explicitly); ``full=True`` runs the full
    grid and sections. ``push_options`` / ``robustness_options`` / ``hard_options`` override the
    sections' sizes (see :func:`biped_slope_env.eval.push.run_protocol`,
    :func:`biped_slope_env.eval.robustness.run_table` and :func:`biped_slope_env.eval.hard.run_section`).
    Prints the tables and the files written.

    Args:
        quick: the small grid and sections (the default)
        out: folder for JSON, markdown and PNG (default: a fresh runs/benchmark/<time>)
        policies: comma-separated policy names (the kinds built by name, the shipped models of
            `policies.registry.SHIPPED`) or model folders (default: cop, cop_fast and every shipped model;
            a model that is not there is left out)
        residual: folder of the shipped residual model
        scratch: folder of the shipped from-scratch model
        slopes: override the slope sweep [deg]
        cross_slopes: override the cross-slope sweep [deg]
        seeds: seeds per cell (default 7, full 5)
        seconds: episode length [s] (default 20, full 60)
        seed: first seed
        success_distance: distance [m] a successful episode covers (default 0.6 m per 60 s, scaled with
            the episode length)
        workers: parallel workers (default 2; episodes are independent)
        argv: the command line, for the record (default: this process's)
        full: the full grid and sections (many times longer)
        push: run the push-recovery section (False: leave it out)
        robustness: run the randomisation section (False: leave it out)
        push_options: sizes of the push-recovery section
        robustness_options: sizes of the randomisation section
        backend: where the episodes run: auto = local processes, or Ray when an address is given
        hard: run the hard cells past the gait's envelope (False: leave them out)
        hard_options: sizes of the hard cells
        address: Ray cluster address (default: RAY_ADDRESS; none: this machine)

    Returns:
        The JSON written.

    Raises:
        UsageError: a bad option (the message names what is allowed).
    """
    if quick and full:
        raise UsageError("quick and full exclude each other (quick is the default)")
    grid = asdict(FULL if full else QUICK)
    if slopes is not None:
        grid["slopes"] = check_angles("slopes", slopes)
    if cross_slopes is not None:
        grid["cross_slopes"] = check_angles("cross_slopes", cross_slopes) if cross_slopes else []
    if seeds is not None:
        grid["seeds"] = seeds
    if seconds is not None:
        grid["seconds"] = float(seconds)
    check_run_args(grid["seeds"], grid["seconds"], seed, workers, episodes_name="seeds")
    kind = check_backend(backend, workers, address)
    if success_distance is None:
        success_distance = default_success_distance(grid["seconds"])
    push_opts = {**asdict(pr.FULL if full else pr.QUICK), "seed": seed, **(push_options or {})}
    robust_opts = {**asdict(rb.FULL if full else rb.QUICK), "seed": seed, **(robustness_options or {})}
    hard_opts = {**asdict(hd.FULL if full else hd.QUICK), "seed": seed, **(hard_options or {})}
    if push:
        push_opts = pr.check_options(push_opts)  # fail before the grid runs, not after
    use, skipped = available_policies("benchmark", policies, residual, scratch)
    cells = grid_cells(grid["slopes"], grid["cross_slopes"])
    labels = [label for label, _ in use]
    spec_of = dict(use)
    tasks = [Task(spec, s, c, seed + i) for _, spec in use for s, c in cells for i in range(grid["seeds"])]
    where = Execution(workers, backend, address)
    run = where.kwargs()
    walls: dict[str, float] = {}
    t0 = time.monotonic()
    records = run_tasks(tasks, grid["seconds"], success_distance, desc="benchmark", **run)
    walls["grid"] = round(time.monotonic() - t0, 1)
    seed_sections = []
    for label, spec in use:
        others = [f for f in SEED_MODELS.get(label, ())[1:] if (Path(f) / "meta.json").is_file()]
        if not others or "cop" not in spec_of:
            continue
        t0 = time.monotonic()
        extra = run_tasks(
            [Task(f, s, c, seed + i) for f in others for s, c in cells for i in range(grid["seeds"])],
            grid["seconds"],
            success_distance,
            desc=f"benchmark {label} seeds",
            **run,
        )
        walls[f"seeds_{label}"] = round(time.monotonic() - t0, 1)
        # the records are still labelled by spec: the shipped model's folder, the others', "cop"
        seed_sections.append(seed_section(label, [spec, *others], records + extra, cells, seed))
    label_of = {spec: label for label, spec in use}
    for r in records:
        r["policy"] = label_of[r["policy"]]
    summary = summarize(records)
    totals = overall(records, labels)
    push_section = robust_section = hard_section = None
    if push:
        t0 = time.monotonic()
        push_section = pr.run_protocol(use, push_opts, where)
        walls["push_recovery"] = round(time.monotonic() - t0, 1)
    if robustness:
        t0 = time.monotonic()
        robust_section = rb.run_table(use, robust_opts, where)
        walls["robustness"] = round(time.monotonic() - t0, 1)
    if hard:
        t0 = time.monotonic()
        hard_section = hd.run_section(use, hard_opts, where)
        walls["hard"] = round(time.monotonic() - t0, 1)
    band_rows = bands(records, labels, hard_section, robust_section)
    if hard_section is not None:
        for row in totals:
            rs = [r for r in hard_section["episodes"] if r["policy"] == row["policy"]]
            k = sum(r["success"] for r in rs)
            row["hard_episodes"], row["hard_successes"] = len(rs), k
            row["hard_success_ci"] = list(wilson_interval(k, len(rs))) if rs else [None, None]

    models = {}
    for label, spec in use:
        meta_path = Path(spec) / "meta.json"
        if meta_path.is_file():
            meta = json.loads(meta_path.read_text())
            models[label] = {
                k: meta.get(k) for k in ("env_id", "env_kwargs", "steps", "wall_s", "config", "seed")
            }
    command = command_line(argv)
    result = {
        "meta": {
            "command": command,
            "full": full,
            "grid": {**grid, "cells": cells},
            "seed": seed,
            "success_distance_m": success_distance,
            "policies": spec_of,
            "models": models,
            "skipped": skipped,
            "backend": kind,
            "workers": workers,
            "wall_s": walls,
            "versions": versions(),
            "cpu": cpu(),
            "definitions": DEFINITIONS,
        },
        "overall": totals,
        "summary": summary,
        "episodes": records,
        "push_recovery": push_section,
        "robustness": robust_section,
        "hard": hard_section,
        "bands": band_rows,
        "seeds": seed_sections,
    }
    out = output_folder(out, "benchmark")
    write_files(result, None, out / "benchmark.json")
    plot_success(summary, labels, out / "success_vs_slope.png")
    skipped_md = "".join(f"- `{k}` left out: {v}\n" for k, v in skipped.items())
    sections = ""
    if push_section is not None:
        sections += f"\n## Push recovery\n\n{pr.markdown(push_section, heading='##')}"
    if robust_section is not None:
        sections += f"\n## Robustness to randomisation\n\n{rb.markdown(robust_section)}"
    if hard_section is not None:
        sections += f"\n## Hard cells\n\n{hd.markdown(hard_section)}"
    for sec in seed_sections:
        sections += f"\n## `{sec['policy']}` across training seeds\n\n{seed_markdown(sec)}"
    md = (
        f"# Benchmark{'' if full else ' (quick)'}\n\n"
        f"Command: `{command}`\n\n"
        f"{grid['seeds']} seeds ({seed}..{seed + grid['seeds'] - 1}) per cell, "
        f"{grid['seconds']:g} s episodes; "
        f"success = no fall and >= {success_distance:g} m along the slope. Intervals are 95 %: Wilson for "
        "rates, Student t for means (± is the half-width). Definitions of every figure: "
        "`benchmark.json` → `meta.definitions`.\n\n"
        f"{skipped_md}\n"
        "![success vs slope](success_vs_slope.png)\n\n"
        "## Success\n\n"
        f"{success_matrix(summary, labels, cells)}\n"
        "## Per policy\n\n"
        f"{_overall_table(totals)}\n"
        "## Bands, and each policy against cop on the same episodes\n\n"
        f"{bands_table(band_rows)}\n"
        "## Every cell\n\n"
        f"{markdown_table(summary, with_policy=True)}"
        f"{sections}"
    )
    write_files(md=md, md_path=out / "benchmark.md")
    print(success_matrix(summary, labels, cells))
    print(_overall_table(totals))
    print(bands_table(band_rows))
    if push_section is not None:
        print(pr.markdown(push_section, heading="##"))
    if robust_section is not None:
        print(rb.markdown(robust_section))
    for sec in seed_sections:
        print(seed_markdown(sec))
    print(f"wall time [s]: {walls}")
    print(f"wrote {out / 'benchmark.json'}, {out / 'benchmark.md'}, {out / 'success_vs_slope.png'}")
    return result
