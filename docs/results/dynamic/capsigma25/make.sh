#!/usr/bin/env bash
# models/dynamic_cross/seed1 fine-tuned 1 M steps more by configs/ppo_loco_capsigma25.yaml (configs/ppo_loco_cap25.yaml
# with the tracking width of the capped command on a climb) with PPO seeds 1, 2 and 3, exported to sK/model/,
# on the benchmark's grid at the top command (0.25 m/s). From the checkout's root; the training first (the
# three side by side on 2 cores):
#   biped-slope train --config configs/ppo_loco_capsigma25.yaml seed=K --run-name loco_capsigma25_sK \
#     --export docs/results/dynamic/capsigma25/sK/model        (K = 1, 2, 3)
set -euo pipefail
D=docs/results/dynamic/capsigma25
ev() { d=$1; name=$2; shift 2; biped-slope evaluate --seconds 20 --workers 2 --json "$d/$name.json" --md "$d/$name.md" "$@"; }
for k in s1 s2 s3; do
  ev $D/$k grid --policy $D/$k/model --slopes -15 -10 -5 0 5 10 15 --episodes 7
  ev $D/$k grid_cross --policy $D/$k/model --slopes 0 --cross-slopes -10 10 --episodes 7
done
python docs/results/dynamic/ratios.py $D s1 s2 s3
