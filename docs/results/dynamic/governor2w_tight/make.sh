#!/usr/bin/env bash
# models/dynamic fine-tuned 1 M steps more by configs/ppo_loco_governor2w_tight.yaml (governor2w with the
# tracking width at 20 % of the command) with PPO seeds 1 and 2, exported to s1/model/ and s2/model/. From
# the checkout's root; the trainings first (side by side):
#   biped-slope train --config configs/ppo_loco_governor2w_tight.yaml seed=1 progress_bar=false \
#     --run-name loco_governor2w_tight_s1 --export docs/results/dynamic/governor2w_tight/s1/model
#   biped-slope train --config configs/ppo_loco_governor2w_tight.yaml seed=2 progress_bar=false \
#     --run-name loco_governor2w_tight_s2 --export docs/results/dynamic/governor2w_tight/s2/model
# then their evaluation (../finetune.sh: the grid, the hard cells, every randomisation term on, at 0.25 m/s).
set -euo pipefail
bash docs/results/dynamic/finetune.sh docs/results/dynamic/governor2w_tight s1 s2
