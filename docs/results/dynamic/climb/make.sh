#!/usr/bin/env bash
# models/dynamic fine-tuned 1 M steps more to a command of 0-0.3 m/s with the tracked speed capped on climbs at
# 1.5 W of lifting power (configs/ppo_loco_climb.yaml), exported to s1/model/, on the first part of the protocol
# every dynamic candidate runs (the grid at its top command, 0.3 m/s; randomised and the motor-strength term at
# 0.15 m/s; tracking at 3 cm/s): the rest was not run, the grid having ruled the model out. From the
# checkout's root; the training (1,326 s on 2 cores beside seed 0's) first:
#   biped-slope train --config configs/ppo_loco_climb.yaml --run-name loco_climb_s1 \
#     --export docs/results/dynamic/climb/s1/model
set -euo pipefail
D=docs/results/dynamic/climb/s1
M=$D/model
ev() { name=$1; shift; biped-slope evaluate --seconds 20 --workers 2 --json "$D/$name.json" --md "$D/$name.md" "$@"; }
ev grid --policy "$M" --slopes -15 -10 -5 0 5 10 15 --episodes 7
ev grid_cross --policy "$M" --slopes 0 --cross-slopes -10 10 --episodes 7
ev rand_0.15 --policy "$M" --slopes -5 -2.5 0 2.5 5 --episodes 8 --command-speed 0.15 --randomization default
ev term_motor_strength --policy "$M" --slopes 0 2.5 --episodes 4 --command-speed 0.15 --randomization motor_strength
python docs/results/dynamic/motor_strength.py "$M" "$D/motor_strength.json"
ev track_0.03 --policy "$M" --slopes -10 0 10 --episodes 1 --command-speed 0.03
python docs/results/dynamic/ratios.py docs/results/dynamic/climb s1
