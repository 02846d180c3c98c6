"""Training throughput on the cheaper physics against the default, in one process and in turn (this
machine's speed drifts): env steps/s of `model.learn` for configs/ppo_loco_governor25.yaml and
configs/ppo_loco_governor25_2ms.yaml (bench-speed's measure_ppo: the configs' own envs, vec env and PPO),
ROUNDS rounds of ROLLOUTS rollouts each, the fastest round of each, and their ratio.

    python docs/results/training_physics/train_speed.py   (from the checkout's root; about 3 minutes)
"""

import json
import sys
from pathlib import Path

import torch

from biped_slope_env.experiments.bench_speed.measure import measure_ppo
from biped_slope_env.provenance import command_line, versions

HERE = Path(__file__).resolve().parent
CONFIGS = {
    "1 ms x 10": "configs/ppo_loco_governor25.yaml",
    "2 ms x 5": "configs/ppo_loco_governor25_2ms.yaml",
}
ROUNDS, ROLLOUTS = 3, 2

torch.set_num_threads(1)
runs = {name: [] for name in CONFIGS}
for _ in range(ROUNDS):
    for name, config in CONFIGS.items():
        r = measure_ppo(config, ["init_from=null"], ROLLOUTS)
        runs[name].append(
            {k: r[k] for k in ("env_steps_per_s", "collect_env_steps_per_s", "update_s_per_rollout")}
        )
        print(name, round(r["env_steps_per_s"]), "env steps/s", flush=True)
best = {name: max(x["env_steps_per_s"] for x in rs) for name, rs in runs.items()}
out = {
    "command": command_line(sys.argv),
    "versions": versions(),
    "rounds": runs,
    "best": best,
    "ratio_2ms_over_default": best["2 ms x 5"] / best["1 ms x 10"],
}
(HERE / "train_speed.json").write_text(json.dumps(out, indent=1))
print(f"2 ms x 5 over 1 ms x 10: {out['ratio_2ms_over_default']:.2f}x")
