#!/usr/bin/env bash
# models/dynamic fine-tuned 1.5 M steps more by configs/ppo_loco_wide25.yaml (bodies up to 1.8x their mass,
# fore-aft pushes up to 1.2 N s, half the episodes randomised) with PPO seed 1, exported to s1/model/. From
# the checkout's root; the training first:
#   biped-slope train --config configs/ppo_loco_wide25.yaml seed=1 progress_bar=false \
#     --run-name loco_wide25_s1 --export docs/results/dynamic/wide25/s1/model
# then its evaluation (../finetune.sh: the grid, the hard cells, every randomisation term on, at 0.25 m/s).
set -euo pipefail
bash docs/results/dynamic/finetune.sh docs/results/dynamic/wide25 s1
