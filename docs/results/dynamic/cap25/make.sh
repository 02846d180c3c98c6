#!/usr/bin/env bash
# models/dynamic_cross/seed1 fine-tuned 1 M steps more to a command of 0-0.25 m/s with the tracked speed capped on climbs at
# 1.5 W of lifting power (configs/ppo_loco_cap25.yaml; configs/ppo_loco_cross25.yaml with the cap alone),
# exported to s1/model/, on the protocol every dynamic candidate runs (tracking at 1x, 4x and 8x cop's flat
# speed); seeds 0 and 2 (from models/dynamic_cross/seed<k>) on the benchmark's grid. From the checkout's root;
# the training (1,266 s for seed 1 on 2 cores beside another training) first:
#   biped-slope train --config configs/ppo_loco_cap25.yaml --run-name loco_cap25_s1 \
#     --export docs/results/dynamic/cap25/s1/model
#   (seeds 0, 2: init_from=models/dynamic_cross/seed<k> seed=<k> --run-name loco_cap25_s<k>
#    --export docs/results/dynamic/cap25/s<k>/model;
#    models/dynamic_cross/seed1 with PPO seeds 2, 3: seed=<k> --run-name loco_cap25_base1_s<k>
#    --export docs/results/dynamic/cap25/base1_s<k>/model, 1,206 s each side by side)
set -euo pipefail
D=docs/results/dynamic/cap25
TRACK="0.03 0.12 0.25" bash docs/results/dynamic/protocol.sh $D/s1
ev() { d=$1; name=$2; shift 2; biped-slope evaluate --seconds 20 --workers 2 --json "$d/$name.json" --md "$d/$name.md" "$@"; }
for k in s0 s2 base1_s2 base1_s3; do
  ev $D/$k grid --policy $D/$k/model --slopes -15 -10 -5 0 5 10 15 --episodes 7
  ev $D/$k grid_cross --policy $D/$k/model --slopes 0 --cross-slopes -10 10 --episodes 7
done
python docs/results/dynamic/ratios.py $D s1 s0 s2 base1_s2 base1_s3
