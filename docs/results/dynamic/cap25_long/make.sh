#!/usr/bin/env bash
# models/dynamic_cross/seed1 (seed 1) and models/dynamic_cross/seed2 fine-tuned 2 M steps with the climb cap at 0.25 m/s from the
# curriculum's first level (configs/ppo_loco_cap25_long.yaml), exported to s1/model/ and s2/model/, on the benchmark's
# grid; then the rest of the protocol for seed 1. From the checkout's root; the trainings first (side by side on
# 2 cores, 3,773 and 3,850 s):
#   biped-slope train --config configs/ppo_loco_cap25_long.yaml --run-name loco_cap25_long_s1 \
#     --export docs/results/dynamic/cap25_long/s1/model
#   biped-slope train --config configs/ppo_loco_cap25_long.yaml init_from=models/dynamic_cross/seed2 seed=2 \
#     --run-name loco_cap25_long_s2 --export docs/results/dynamic/cap25_long/s2/model
set -euo pipefail
D=docs/results/dynamic/cap25_long
ev() { d=$1; name=$2; shift 2; biped-slope evaluate --seconds 20 --workers 2 --json "$d/$name.json" --md "$d/$name.md" "$@"; }
grid() { d=$1; m=$2
  ev "$d" grid --policy "$m" --slopes -15 -10 -5 0 5 10 15 --episodes 7
  ev "$d" grid_cross --policy "$m" --slopes 0 --cross-slopes -10 10 --episodes 7
}
for k in 1 2; do grid $D/s$k $D/s$k/model; done
python docs/results/dynamic/ratios.py $D s1 s2
