#!/usr/bin/env bash
# models/dynamic fine-tuned 1.5 M steps more by configs/ppo_loco_limit25.yaml (the cost on the drives at
# their current limit, current_limit_weight 0.3) with PPO seed 1, exported to s1/model/. From
# the checkout's root; the training first:
#   biped-slope train --config configs/ppo_loco_limit25.yaml seed=1 progress_bar=false \
#     --run-name loco_limit25_s1 --export docs/results/dynamic/limit25/s1/model
# then its evaluation (../finetune.sh: the grid, the hard cells, every randomisation term on, at 0.25 m/s).
set -euo pipefail
bash docs/results/dynamic/finetune.sh docs/results/dynamic/limit25 s1
