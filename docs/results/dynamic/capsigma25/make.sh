#!/usr/bin/env bash
# models/dynamic_cross/seed1 fine-tuned 1 M steps more by configs/ppo_loco_capsigma25.yaml (configs/ppo_loco_cap25.yaml
# with the tracking width of the capped command on a climb) with PPO seeds 1, 2 and 3, exported to sK/model/,
# on the benchmark's grid at the top command (0.25 m/s). From the checkout's root; the training first (the
# three side by side on 2 cores):
#   biped-slope train --config configs/ppo_loco_capsigma25.yaml seed=K --run-name loco_capsigma25_sK \
#     --export docs/results/dynamic/capsigma25/sK/model        (K = 1, 2, 3)
set -euo pipefail
D=docs/results/dynamic/capsigma25
bash docs/results/dynamic/grids.sh $D s1 s2 s3
