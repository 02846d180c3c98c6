#!/usr/bin/env bash
# models/dynamic_cross/seed1 (seed 1) and models/dynamic_cross/seed0 fine-tuned 1 M steps more to a command of 0-0.25 m/s,
# the tracked speed capped on climbs at 1.5 W of lifting power, the heading cost tripled
# (configs/ppo_loco_climb25.yaml), exported to sK/model/, each on the protocol every dynamic candidate runs
# (tracking at 1x, 4x and 8x cop's flat speed). Seed 2 was not trained: the first two ruled the config out.
# From the checkout's root; the training (1,265 and 1,269 s on 2 cores, side by side) first:
#   biped-slope train --config configs/ppo_loco_climb25.yaml --run-name loco_climb25_s1 \
#     --export docs/results/dynamic/climb25/s1/model
#   biped-slope train --config configs/ppo_loco_climb25.yaml init_from=models/dynamic_cross/seed0 seed=0 \
#     --run-name loco_climb25_s0 --export docs/results/dynamic/climb25/s0/model
set -euo pipefail
D=docs/results/dynamic/climb25
for k in 1 0; do TRACK="0.03 0.12 0.25" bash docs/results/dynamic/protocol.sh $D/s$k; done
python docs/results/dynamic/ratios.py $D s1 s0
