#!/usr/bin/env bash
# models/dynamic fine-tuned 1 M steps more by configs/ppo_loco_governor28.yaml (configs/ppo_loco_governor25.yaml
# with the command to 0-0.28 m/s) with PPO seeds 1 and 2, exported to sK/model/, on the benchmark's grid at
# the top command (0.28 m/s). From the checkout's root; the training first (the two side by side on 2 cores):
#   biped-slope train --config configs/ppo_loco_governor28.yaml seed=K --run-name loco_governor28_sK \
#     --export docs/results/dynamic/governor28/sK/model        (K = 1, 2)
set -euo pipefail
D=docs/results/dynamic/governor28
ev() { d=$1; name=$2; shift 2; biped-slope evaluate --seconds 20 --workers 2 --json "$d/$name.json" --md "$d/$name.md" "$@"; }
bash docs/results/dynamic/grids.sh $D s1 s2
# s1 with every randomisation term on and with the motor strength alone, at 0.2 and at its top command
for v in 0.2 0.28; do
  ev $D/s1 "rand_$v" --policy $D/s1/model --slopes -5 -2.5 0 2.5 5 --episodes 8 --command-speed $v --randomization default
  ev $D/s1 "term_motor_strength_$v" --policy $D/s1/model --slopes 0 2.5 --episodes 4 --command-speed $v --randomization motor_strength
done
# models/dynamic itself at 0.28 m/s, beyond its training range (0-0.25), 2 seeds per grid cell
ev $D/dynamic_0.28 grid --policy models/dynamic --slopes -15 -10 -5 0 5 10 15 --episodes 2 --command-speed 0.28
ev $D/dynamic_0.28 grid_cross --policy models/dynamic --slopes 0 --cross-slopes -10 10 --episodes 2 --command-speed 0.28
python docs/results/dynamic/ratios.py $D s1 s2 dynamic_0.28
