#!/usr/bin/env bash
# models/dynamic fine-tuned 1.5 M steps more by configs/ppo_loco_clock25.yaml (wide25 with the clock rate
# set by the policy, clock_modulation 0.5) with PPO seed 1, exported to s1/model/. From
# the checkout's root; the training first:
#   biped-slope train --config configs/ppo_loco_clock25.yaml seed=1 progress_bar=false \
#     --run-name loco_clock25_s1 --export docs/results/dynamic/clock25/s1/model
# and the same run continued to 3 M steps, exported to s1_3m/model/:
#   biped-slope train --resume loco_clock25_s1 n_timesteps=3000000 progress_bar=false \
#     --export docs/results/dynamic/clock25/s1_3m/model
# then their evaluation (../finetune.sh: the grid, the hard cells, every randomisation term on, at 0.25 m/s).
set -euo pipefail
bash docs/results/dynamic/finetune.sh docs/results/dynamic/clock25 s1 s1_3m
