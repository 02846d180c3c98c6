#!/usr/bin/env bash
# models/dynamic_cross/seed1 fine-tuned 1 M steps more with the command to 0-0.25 m/s (configs/ppo_loco_cross25.yaml),
# exported to model/, on the benchmark's grid at its top command (0.25 m/s) and randomised at 0.15 m/s.
# From the checkout's root; the training (about 27 minutes on 2 cores beside other jobs) first:
#   biped-slope train --config configs/ppo_loco_cross25.yaml --run-name loco_cross25_s1 \
#     --export docs/results/dynamic/cross25/model
set -euo pipefail
D=docs/results/dynamic/cross25
M=$D/model
ev() { name=$1; shift; biped-slope evaluate --seconds 20 --workers 2 --json "$D/$name.json" --md "$D/$name.md" "$@"; }
ev grid --policy "$M" --slopes -15 -10 -5 0 5 10 15 --episodes 7
ev grid_cross --policy "$M" --slopes 0 --cross-slopes -10 10 --episodes 7
ev rand_0.15 --policy "$M" --slopes -5 -2.5 0 2.5 5 --episodes 8 --command-speed 0.15 --randomization default
