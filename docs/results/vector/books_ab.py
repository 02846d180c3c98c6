"""Training's threaded vec env with its books over the rows (bare envs; the time limit, the curriculum
and the episode statistics kept by the vector env: `training.ppo.make_vec_env`) against the same envs
under `build_env`'s per-env wrappers on the same threads (the engine then hands each step over through
`take_step`), for `configs/ppo_residual.yaml` (the slope schedule) and `configs/ppo_loco.yaml` (the
per-env curriculum): us per env step at zero actions, ROUNDS rounds of both in turn, the fastest and the
median round of each.

    python docs/results/vector/books_ab.py        # writes books_ab.json and books_ab.md here
"""

from __future__ import annotations

import functools
import json
import statistics
import time
from pathlib import Path

import numpy as np

from biped_slope_env.provenance import cpu, versions
from biped_slope_env.training.config import TrainConfig
from biped_slope_env.training.ppo import build_env, make_vec_env, per_env_curriculum
from biped_slope_env.vector.engine import ThreadedVecEnv

HERE = Path(__file__).resolve().parent
CONFIGS = ("configs/ppo_residual.yaml", "configs/ppo_loco.yaml")
ROUNDS, STEPS, WARM = 6, 200, 20


def main() -> None:
    out = {}
    for config in CONFIGS:
        cfg = TrainConfig.load(config)
        glob = cfg.curriculum.enabled and cfg.curriculum.mode == "global"
        ranges = ((-5.0, 5.0), (0.0, 0.0)) if glob else None
        fn = functools.partial(
            build_env, cfg.env_id, cfg.env_kwargs, cfg.max_episode_steps, ranges, per_env_curriculum(cfg)
        )
        venvs = {
            "books": make_vec_env(cfg, ranges),
            "wrappers": ThreadedVecEnv([fn] * cfg.n_envs, n_threads=2),
        }
        for v in venvs.values():
            v.seed(0)
            v.reset()
        action = np.zeros((cfg.n_envs, *venvs["books"].action_space.shape), np.float32)
        us = {k: [] for k in venvs}
        for _ in range(ROUNDS):
            for k, v in venvs.items():
                for _ in range(WARM):
                    v.step(action)
                t0 = time.perf_counter()
                for _ in range(STEPS):
                    v.step(action)
                us[k].append(1e6 * (time.perf_counter() - t0) / (STEPS * cfg.n_envs))
        for v in venvs.values():
            v.close()
        out[config] = {
            k: {"best_us": min(x), "median_us": statistics.median(x), "rounds_us": x} for k, x in us.items()
        }
    meta = {"command": "python docs/results/vector/books_ab.py", "cpu": cpu(), "versions": versions()}
    (HERE / "books_ab.json").write_text(json.dumps({"meta": meta, "configs": out}, indent=1) + "\n")
    lines = [
        "Made by `python docs/results/vector/books_ab.py` (its docstring: what is measured).",
        f"{meta['cpu']}.",
        "",
        "| config | the books | us per env step, fastest round | median round |",
        "|---|---|---|---|",
    ]
    for config, r in out.items():
        for k, label in (("books", "the vector env's, over the rows"), ("wrappers", "per-env wrappers")):
            lines.append(f"| `{config}` | {label} | {r[k]['best_us']:.1f} | {r[k]['median_us']:.1f} |")
    (HERE / "books_ab.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
