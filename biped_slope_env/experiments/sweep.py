"""``biped-slope sweep``: a grid or random search over seeds and hyperparameters of a training config.

    biped-slope sweep --config configs/sweep_residual.yaml [--address ADDR] [--workers N]

Each trial is ``biped-slope train`` on the base config with the trial's overrides (the same code path:
:func:`biped_slope_env.training.run.train_ppo`), in its own run folder under the sweep's ``out`` folder
(checkpoints, TensorBoard logs, the resolved config), then an evaluation of the trained policy on the
sweep's slope grid (:func:`biped_slope_env.experiments.evaluate.run_tasks`, in the trial's process).
Trials run as Ray tasks (:func:`biped_slope_env.distributed.parallel_map`): on an embedded local Ray,
``workers`` trials at a time, or on a cluster with ``--address`` / ``RAY_ADDRESS``, where every node needs
the package and ``out`` on a shared filesystem; with ``workers: 1`` and no address they run one after the
other in this process, without Ray.

Resumable: a trial with a ``result.json`` (of the same overrides and evaluation) is done and skipped;
one of the same overrides but another ``eval`` section has its trained model evaluated again; one with a
checkpoint but no result is resumed from its last checkpoint (``train --resume``); one without a
checkpoint starts again. The gathered table (final success rate by slope band, speed on flat ground,
training wall time per trial, and the spread across trials) is written as ``sweep.json`` and
``sweep.md`` in ``out``.

Sweep config (YAML; relative paths are taken from the folder the command runs in):

    base_config: configs/ppo_residual.yaml     # a train config
    out: runs/sweep_residual                   # the sweep folder
    search: grid                               # grid (every combination) or random
    n_samples: 4                               # random search: number of trials
    sample_seed: 0                             # random search: seed of the draw
    parameters: {seed: [0, 1, 2, 3]}           # dotted config keys -> list of values
    overrides: [n_timesteps=200000]            # key=value applied to every trial
    workers: 1                                 # trials at once on a local Ray (--workers overrides)
    cpus_per_trial: 1                          # Ray CPUs a trial asks for (on a cluster: its n_envs)
    eval: {slopes: [...], cross_slopes: [0], episodes: 2, seconds: 20, seed: 1000,
           bands: {gentle: [0, 5], moderate: [5, 10], steep: [10, 15]}}

A band ``[lo, hi]`` holds the episodes with ``lo <= |slope| <= hi``.
"""

from __future__ import annotations

import itertools
import json
import math
import shutil
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from biped_slope_env.envs.biped_slope_v0 import MAX_SLOPE_DEG
from biped_slope_env.errors import UsageError
from biped_slope_env.eval import options as opt
from biped_slope_env.eval.distributed import parallel_map, ray_address, wants_ray
from biped_slope_env.eval.metrics import default_success_distance
from biped_slope_env.eval.runner import Task, run_tasks
from biped_slope_env.eval.stats import summarize
from biped_slope_env.provenance import command_line
from biped_slope_env.training.checkpoint import atomic_write_bytes, atomic_write_json, latest_checkpoint
from biped_slope_env.training.config import ConfigError, load_config
from biped_slope_env.training.run import train_ppo
from biped_slope_env.validation import check_int

SWEEP_KEYS = {
    "base_config",
    "out",
    "search",
    "n_samples",
    "sample_seed",
    "parameters",
    "overrides",
    "workers",
    "cpus_per_trial",
    "eval",
}
EVAL_KEYS = {"slopes", "cross_slopes", "episodes", "seconds", "seed", "bands", "success_distance"}
EVAL_DEFAULTS: dict[str, Any] = {
    "slopes": [-15.0, -10.0, -5.0, 0.0, 5.0, 10.0, 15.0],
    "cross_slopes": [0.0],
    "episodes": 2,
    "seconds": 20.0,
    "seed": 1000,
    "bands": {"gentle": [0.0, 5.0], "moderate": [5.0, 10.0], "steep": [10.0, 15.0]},
    "success_distance": None,
}


@dataclass
class SweepEval:
    """The sweep's ``eval`` section: the grid each trained trial is evaluated on, and its bands."""

    slopes: list[float]
    cross_slopes: list[float]
    episodes: int
    seconds: float
    seed: int
    bands: dict[str, list[float]]
    success_distance: float | None


@dataclass
class SweepConfig:
    """A sweep config (module docstring), checked: every path absolute, every value of its type."""

    base_config: str
    out: str
    search: str
    n_samples: int
    sample_seed: int
    parameters: dict[str, list[Any]]
    overrides: list[str]
    workers: int
    cpus_per_trial: float
    eval: SweepEval


def _positive_int(key: str, v: Any, low: int = 1) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or v < low:
        raise ConfigError(f"sweep key '{key}' must be an integer >= {low}, got {v!r}")
    return v


def _number(key: str, v: Any, positive: bool = False) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v) or (positive and v <= 0):
        raise ConfigError(f"sweep key '{key}' must be a finite number{' > 0' if positive else ''}, got {v!r}")
    return float(v)


def _check_eval(ev: dict[str, Any]) -> dict[str, Any]:

    ev = {**EVAL_DEFAULTS, **ev}
    for key in ("slopes", "cross_slopes"):
        vals = ev[key]
        if not isinstance(vals, list) or not vals:
            raise ConfigError(f"sweep key 'eval.{key}' must be a non-empty list of angles, got {vals!r}")
        ev[key] = [_number(f"eval.{key}", v) for v in vals]
        if any(abs(v) > MAX_SLOPE_DEG for v in ev[key]):
            raise ConfigError(f"sweep key 'eval.{key}' must lie within +-{MAX_SLOPE_DEG} deg, got {vals!r}")
    ev["episodes"] = _positive_int("eval.episodes", ev["episodes"])
    ev["seed"] = _positive_int("eval.seed", ev["seed"], low=0)
    ev["seconds"] = _number("eval.seconds", ev["seconds"], positive=True)
    if ev["success_distance"] is not None:
        ev["success_distance"] = _number("eval.success_distance", ev["success_distance"])
    bands = ev["bands"]
    if not isinstance(bands, dict) or not bands:
        raise ConfigError(f"sweep key 'eval.bands' must map names to [low, high] in deg, got {bands!r}")
    for name, b in bands.items():
        if not (isinstance(b, list) and len(b) == 2):
            raise ConfigError(f"sweep key 'eval.bands.{name}' must be [low, high] in deg, got {b!r}")
        lo, hi = (_number(f"eval.bands.{name}", x) for x in b)
        if not 0 <= lo <= hi:
            raise ConfigError(f"sweep key 'eval.bands.{name}' needs 0 <= low <= high (of |slope|), got {b!r}")
        bands[name] = [lo, hi]
    return ev


def load_sweep(path: str | Path) -> SweepConfig:
    """Read and validate a sweep config; every error names the key. Paths come back absolute."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"sweep config {str(path)!r} does not exist")
    raw = yaml.safe_load(path.read_text()) or {}
    if not isinstance(raw, dict):
        raise ConfigError(f"sweep config {str(path)!r} must be a mapping of keys, got {type(raw).__name__}")
    unknown = sorted(set(raw) - SWEEP_KEYS)
    if unknown:
        raise ConfigError(f"unknown sweep config keys {unknown}; allowed: {sorted(SWEEP_KEYS)}")
    base = raw.get("base_config")
    if not isinstance(base, str) or not Path(base).is_file():
        raise ConfigError(f"sweep key 'base_config' must name an existing train config, got {base!r}")
    out = raw.get("out", f"runs/{path.stem}")
    if not isinstance(out, str) or not out:
        raise ConfigError(f"sweep key 'out' must be a folder path, got {out!r}")
    search = raw.get("search", "grid")
    if search not in ("grid", "random"):
        raise ConfigError(f"sweep key 'search' must be 'grid' or 'random', got {search!r}")
    params = raw.get("parameters", {})
    if not isinstance(params, dict) or not params:
        raise ConfigError("sweep key 'parameters' must map config keys to non-empty lists of values")
    for k, v in params.items():
        if not isinstance(v, list) or not v:
            raise ConfigError(f"sweep key 'parameters.{k}' must be a non-empty list, got {v!r}")
    ov = raw.get("overrides", []) or []
    if not isinstance(ov, list) or not all(isinstance(o, str) and "=" in o for o in ov):
        raise ConfigError(f"sweep key 'overrides' must be a list of 'key=value' strings, got {ov!r}")
    ev = raw.get("eval", {}) or {}
    if not isinstance(ev, dict):
        raise ConfigError(f"sweep key 'eval' must be a mapping, got {ev!r}")
    unknown = sorted(set(ev) - EVAL_KEYS)
    if unknown:
        raise ConfigError(
            f"unknown sweep config keys {['eval.' + k for k in unknown]}; allowed: {sorted(EVAL_KEYS)}"
        )
    cfg = SweepConfig(
        base_config=str(Path(base).resolve()),
        out=str(Path(out).resolve()),
        search=search,
        n_samples=_positive_int("n_samples", raw.get("n_samples", 4)),
        sample_seed=_positive_int("sample_seed", raw.get("sample_seed", 0), low=0),
        parameters=params,
        overrides=ov,
        workers=_positive_int("workers", raw.get("workers", 1)),
        cpus_per_trial=_number("cpus_per_trial", raw.get("cpus_per_trial", 1), positive=True),
        eval=SweepEval(**_check_eval(dict(ev))),
    )
    # Validate every trial's overrides against the train config now, so a typo fails before any training.
    for trial in trials(cfg):
        load_config(cfg.base_config, cfg.overrides + trial["overrides"])
    return cfg


def _fmt_value(v: Any) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def trials(cfg: SweepConfig) -> list[dict[str, Any]]:
    """The trials of a sweep: name, parameters and overrides, in a fixed order."""
    keys = list(cfg.parameters)
    values = [cfg.parameters[k] for k in keys]
    if cfg.search == "grid":
        combos = list(itertools.product(*values))
    else:
        rng = np.random.default_rng(cfg.sample_seed)
        combos = [tuple(v[int(rng.integers(len(v)))] for v in values) for _ in range(cfg.n_samples)]
    out = []
    for i, combo in enumerate(combos):
        params = dict(zip(keys, combo, strict=True))
        name = f"trial{i:03d}_" + "_".join(f"{k.split('.')[-1]}{_fmt_value(v)}" for k, v in params.items())
        out.append({"name": name, "params": params, "overrides": [f"{k}={v}" for k, v in params.items()]})
    return out


def _success_by_band(records: list[dict[str, Any]], bands: dict[str, list[float]]) -> dict[str, Any]:
    out = {}
    for band, (lo, hi) in bands.items():
        sel = [r for r in records if lo <= abs(r["slope_deg"]) <= hi]
        out[band] = float(np.mean([r["success"] for r in sel])) if sel else None
    return out


def _as_stored(value: Any) -> Any:
    """``value`` as result.json stores it (tuples become lists), for comparisons with a stored one."""
    return json.loads(json.dumps(value))


def run_trial(sweep: SweepConfig, trial: dict[str, Any]) -> dict[str, Any]:
    """Train (or resume) and evaluate one trial; returns and stores its result (``result.json``)."""

    out = Path(sweep.out)
    run_dir = out / trial["name"]
    result_path = run_dir / "result.json"
    overrides = sweep.overrides + trial["overrides"]
    ev = sweep.eval
    ev_json = _as_stored(asdict(ev))
    if result_path.is_file():
        done = json.loads(result_path.read_text())
        if done.get("overrides") != overrides:
            raise ConfigError(
                f"trial {trial['name']} in {str(out)!r} was run with the overrides {done.get('overrides')}, "
                f"the sweep config now gives {overrides}; use another 'out' or remove that trial's folder"
            )
        if done.get("eval") == ev_json:
            return done
        # The same training, another evaluation: the trained model is evaluated again, not retrained.
    t0 = time.monotonic()
    if not (run_dir / "model.zip").is_file():
        if run_dir.exists() and latest_checkpoint(run_dir) is not None:
            command = command_line(["biped-slope", "train", "--resume", str(run_dir)])
            train_ppo(resume=run_dir, runs_dir=out, command=command)
        else:
            if run_dir.exists():
                shutil.rmtree(run_dir)  # started but never checkpointed: nothing to keep
            command = command_line(["biped-slope", "train", "--config", sweep.base_config, *overrides])
            train_ppo(sweep.base_config, overrides, runs_dir=out, run_name=trial["name"], command=command)
    seconds = float(ev.seconds)
    dist = ev.success_distance if ev.success_distance is not None else default_success_distance(seconds)
    tasks = [
        Task(str(run_dir), float(s), float(c), int(ev.seed) + k)
        for s in ev.slopes
        for c in ev.cross_slopes
        for k in range(ev.episodes)
    ]
    t_eval = time.monotonic()
    records = run_tasks(tasks, seconds, dist, workers=1, desc=trial["name"])
    meta = json.loads((run_dir / "meta.json").read_text())
    walked = [r["mean_speed_mps"] for r in records if abs(r["slope_deg"]) < 1e-9 and not r["fell"]]
    result = {
        "trial": trial["name"],
        "params": trial["params"],
        "overrides": overrides,
        "eval": ev_json,
        "success_by_band": _success_by_band(records, ev.bands),
        "success_overall": float(np.mean([r["success"] for r in records])),
        "flat_speed_mps": float(np.mean(walked)) if walked else None,
        "train_wall_s": meta.get("wall_s"),
        "train_steps": meta.get("steps"),
        "eval_wall_s": round(time.monotonic() - t_eval, 1),
        "sweep_wall_s": round(time.monotonic() - t0, 1),
        "summary": summarize(records),
        "episodes": records,
    }
    atomic_write_json(result_path, result)
    return result


def _relative(path: str) -> str:
    """``path`` relative to the working folder when it lies inside it (what the table shows)."""
    try:
        return str(Path(path).relative_to(Path.cwd()))
    except ValueError:
        return path


def _spread(values: list[float | None]) -> str:
    v = [x for x in values if x is not None]
    if not v:
        return "-"
    sd = float(np.std(v, ddof=1)) if len(v) > 1 else 0.0
    lo, hi = 100 * min(v), 100 * max(v)
    return f"{100 * np.mean(v):.0f} ± {100 * sd:.0f} % (min {lo:.0f}, max {hi:.0f}, n {len(v)})"


def table(sweep: SweepConfig, results: list[dict[str, Any]]) -> str:
    """Markdown: one row per trial (its parameters, success by band, speed, wall time), then the spread."""
    bands = list(sweep.eval.bands)
    head = ["trial", *sweep.parameters, *(f"success {b}" for b in bands), "flat speed [cm/s]*"]
    head += ["train steps", "train wall [s]"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in results:
        sb = r["success_by_band"]
        row = [r["trial"], *(_fmt_value(r["params"][k]) for k in sweep.parameters)]
        row += ["-" if sb[b] is None else f"{100 * sb[b]:.0f} %" for b in bands]
        row += ["-" if r["flat_speed_mps"] is None else f"{100 * r['flat_speed_mps']:.2f}"]
        row += [str(r["train_steps"]), str(r["train_wall_s"])]
        lines.append("| " + " | ".join(row) + " |")
    ev = sweep.eval
    lines += [
        "",
        f"Evaluation: slopes {ev.slopes} deg x cross slopes {ev.cross_slopes} deg, {ev.episodes} "
        f"episodes of {ev.seconds:g} s each (seeds from {ev.seed}); \\* mean over the episodes on "
        "flat ground without a fall.",
        "",
        "Spread across trials (mean ± sd):",
        "",
    ]
    for b in bands:
        lo, hi = ev.bands[b]
        lines.append(
            f"- {b} (|slope| {lo:g}-{hi:g} deg): {_spread([r['success_by_band'][b] for r in results])}"
        )
    return "\n".join(lines) + "\n"


def sweep(
    config: str, address: str | None = None, workers: int | None = None, argv: opt.Argv = None
) -> list[dict[str, Any]]:
    """Run (or resume) a sweep; returns the trial results in trial order.

    Args:
        config: sweep config, e.g. configs/sweep_residual.yaml.
        address: Ray cluster address (default: RAY_ADDRESS; none: a local Ray).
        workers: trials at once on a local Ray (default: the config's).
        argv: the command line to record (default: ``sys.argv``).
    """

    cfg = load_sweep(config)
    if workers is not None:
        cfg.workers = check_int("workers", workers, 1)
    out = Path(cfg.out)
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(out / "sweep.yaml", Path(config).read_bytes())
    ts = trials(cfg)
    ev_json = _as_stored(asdict(cfg.eval))

    def finished(t) -> bool:  # has a result of this evaluation (run_trial skips it)
        path = out / t["name"] / "result.json"
        try:
            return path.is_file() and json.loads(path.read_text()).get("eval") == ev_json
        except (OSError, ValueError):
            return False

    done = sum(finished(t) for t in ts)
    if not wants_ray(cfg.workers, address):
        how = "one after the other in this process"
    elif ray_address(address):
        how = f"as Ray tasks on the cluster at {ray_address(address)}"
    else:
        how = f"{cfg.workers} at a time on a local Ray"
    print(f"sweep {out}: {len(ts)} trials ({done} done), {how}", file=sys.stderr, flush=True)
    t0 = time.monotonic()
    try:
        results = parallel_map(
            run_trial,
            [(cfg, t) for t in ts],
            workers=cfg.workers,
            address=address,
            num_cpus_per_task=cfg.cpus_per_trial,
        )
    except ImportError as e:  # Ray asked for but not installed: the message says how to install it
        raise UsageError(str(e)) from None
    md = table(cfg, results)
    command = command_line(argv)
    summary = [{k: v for k, v in r.items() if k not in ("summary", "episodes")} for r in results]
    shown = {**asdict(cfg), "base_config": _relative(cfg.base_config), "out": _relative(cfg.out)}
    atomic_write_json(
        out / "sweep.json",
        {
            "config": str(config),
            "command": command,
            "sweep": shown,
            "wall_s": round(time.monotonic() - t0, 1),
            "results": summary,
        },
    )
    atomic_write_bytes(out / "sweep.md", f"# Sweep `{config}`\n\nCommand: `{command}`\n\n{md}".encode())
    print(md)
    print(f"wrote {out / 'sweep.json'}, {out / 'sweep.md'}; per trial: <trial>/result.json")
    return results
