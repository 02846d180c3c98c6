#!/usr/bin/env bash
# models/dynamic fine-tuned 1 M steps more by configs/ppo_loco_track25.yaml (the tracking width's floor
# 0.01 m/s, was 0.02) with PPO seed 1, exported to s1/model/. From the checkout's root; the training first:
#   biped-slope train --config configs/ppo_loco_track25.yaml seed=1 progress_bar=false \
#     --run-name loco_track25_s1 --export docs/results/dynamic/track25/s1/model
# then the benchmark's grid at the top command (0.25 m/s), tracking at 1x, 4x and 8x cop's flat speed,
# and every randomisation term on at 0.25 m/s, as models/dynamic's (../governor25/s1/).
set -euo pipefail
D=docs/results/dynamic/track25
ev() { d=$1; name=$2; shift 2; biped-slope evaluate --seconds 20 --workers 2 --json "$d/$name.json" --md "$d/$name.md" "$@"; }
bash docs/results/dynamic/grids.sh $D s1
for v in 0.03 0.12 0.25; do ev $D/s1 "track_$v" --policy $D/s1/model --slopes -10 0 10 --episodes 1 --command-speed "$v"; done
ev $D/s1 rand_0.25 --policy $D/s1/model --slopes -5 -2.5 0 2.5 5 --episodes 8 --command-speed 0.25 --randomization default
