#!/usr/bin/env bash
# models/dynamic fine-tuned 2 M steps more by configs/ppo_loco_hard25.yaml (clock25 with one mass factor for
# every body, 0.85-1.85x, fore-aft pushes to 1.8 N s, friction down to 0.22, clock_modulation 0.7) with PPO
# seed 1, exported to s1/model/. From the checkout's root; the training first:
#   biped-slope train --config configs/ppo_loco_hard25.yaml seed=1 progress_bar=false \
#     --run-name loco_hard25_s1 --export docs/results/dynamic/hard25/s1/model
# then its evaluation (../finetune.sh: the grid, the hard cells, every randomisation term on, at 0.25 m/s)
# and the heavier robots (mass_probe.py).
set -euo pipefail
bash docs/results/dynamic/finetune.sh docs/results/dynamic/hard25 s1
python docs/results/dynamic/hard25/mass_probe.py
