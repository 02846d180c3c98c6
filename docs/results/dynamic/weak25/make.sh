#!/usr/bin/env bash
# models/dynamic fine-tuned 1 M steps more by configs/ppo_loco_weak25.yaml (the motor strength drawn from
# (0.75, 1.05), in half the episodes) with PPO seed 1, exported to s1/model/. From the checkout's root; the
# training first:
#   biped-slope train --config configs/ppo_loco_weak25.yaml seed=1 progress_bar=false \
#     --run-name loco_weak25_s1 --export docs/results/dynamic/weak25/s1/model
# then the benchmark's grid at the top command (0.25 m/s), every randomisation term on (the default
# ranges) and the motor-strength term alone at 0.25 m/s, as models/dynamic's (../governor25/s1/).
set -euo pipefail
D=docs/results/dynamic/weak25
ev() { d=$1; name=$2; shift 2; biped-slope evaluate --seconds 20 --workers 2 --json "$d/$name.json" --md "$d/$name.md" "$@"; }
bash docs/results/dynamic/grids.sh $D s1
ev $D/s1 rand_0.25 --policy $D/s1/model --slopes -5 -2.5 0 2.5 5 --episodes 8 --command-speed 0.25 --randomization default
ev $D/s1 term_motor_strength_0.25 --policy $D/s1/model --slopes 0 2.5 --episodes 4 --command-speed 0.25 --randomization motor_strength
