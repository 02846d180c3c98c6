#!/usr/bin/env bash
# models/dynamic_cross/seed1 fine-tuned 1 M steps more to a command of 0-0.3 m/s with the tracked speed capped on climbs at
# 1.5 W of lifting power (configs/ppo_loco_climb.yaml), exported to s1/model/, on the protocol every dynamic
# candidate runs, cut short: tracking at 3 cm/s only and no hard cells (the grid had ruled the model out).
# From the checkout's root; the training (1,326 s on 2 cores beside seed 0's) first:
#   biped-slope train --config configs/ppo_loco_climb.yaml --run-name loco_climb_s1 \
#     --export docs/results/dynamic/climb/s1/model
set -euo pipefail
TRACK=0.03 HARD=0 bash docs/results/dynamic/protocol.sh docs/results/dynamic/climb/s1
python docs/results/dynamic/ratios.py docs/results/dynamic/climb s1
