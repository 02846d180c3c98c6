#!/usr/bin/env bash
# The model trained with the current-limit cost (BipedSlopeLoco-v0, configs/ppo_loco_limit.yaml, exported
# to model/) against models/dynamic's figures on the same protocols (../v20.md, ../v20_cross.md,
# ../v15.md, ../v15_rand.md, ../finetune/term_motor_strength.md, ../finetune/motor_strength.json) and its
# hard cells (../hard/). Run from the checkout's root.
set -euo pipefail
D=docs/results/dynamic/limit
M=$D/model
ev() { name=$1; shift; biped-slope evaluate --seconds 20 --workers 2 --json "$D/$name.json" --md "$D/$name.md" "$@"; }
ev v20 --policy "$M" --slopes -15 -10 -5 0 5 10 15 --episodes 2
ev v20_cross --policy "$M" --slopes 0 --cross-slopes -10 -5 5 10 --episodes 2
ev v15 --policy "$M" --slopes -15 -10 -5 0 5 10 15 --episodes 2 --command-speed 0.15
ev rand_0.15 --policy "$M" --slopes -5 -2.5 0 2.5 5 --episodes 8 --command-speed 0.15 --randomization default
ev term_motor_strength --policy "$M" --slopes 0 2.5 --episodes 4 --command-speed 0.15 --randomization motor_strength
python docs/results/dynamic/motor_strength.py "$M" "$D/motor_strength.json"
biped-slope hard --policies "cop,$M" --out "$D/hard"
