#!/usr/bin/env bash
# models/dynamic fine-tuned 1 M steps more by configs/ppo_loco_push25.yaml (the randomised push's impulse
# up to 1.6 N s) with PPO seed 1, exported to s1/model/. From the checkout's root; the training first:
#   biped-slope train --config configs/ppo_loco_push25.yaml seed=1 progress_bar=false \
#     --run-name loco_push25_s1 --export docs/results/dynamic/push25/s1/model
# then its evaluation (../finetune.sh: the grid, the hard cells, every randomisation term on, at 0.25 m/s).
set -euo pipefail
bash docs/results/dynamic/finetune.sh docs/results/dynamic/push25 s1
