#!/usr/bin/env bash
# The cheaper training physics (2 ms x 5 instead of 1 ms x 10): its validation, and configs/ppo_loco_governor25.yaml
# (the fine-tune that made models/dynamic, docs/results/dynamic/governor25/s1/) run on it with PPO seeds 1, 2 and 3,
# evaluated on the default physics (eval.runner sets a model's timestep and frame_skip back to the defaults),
# beside governor25's own seeds 1, 2 and 3. From the checkout's root; the validation and the training first:
#   python docs/results/training_physics/validate.py
#   python docs/results/training_physics/train_speed.py
#   biped-slope train --config configs/ppo_loco_governor25_2ms.yaml seed=K --run-name loco_governor25_2ms_sK \
#     --export docs/results/training_physics/sK/model        (K = 1, 2, 3; one after the other)
set -euo pipefail
D=docs/results/training_physics
G=docs/results/dynamic/governor25
ev() { d=$1; name=$2; shift 2; biped-slope evaluate --seconds 20 --workers 2 --json "$d/$name.json" --md "$d/$name.md" "$@"; }
rest() {  # randomised at the top command, tracking at 1x/4x/8x cop's flat speed, the hard cells
  d=$1; m=$2
  ev $d rand_0.25 --policy $m --slopes -5 -2.5 0 2.5 5 --episodes 8 --command-speed 0.25 --randomization default
  for v in 0.03 0.12 0.25; do ev $d "track_$v" --policy $m --slopes -10 0 10 --episodes 1 --command-speed "$v"; done
  biped-slope hard --policies $m --out $d/hard
}
for s in s1 s2 s3; do
  ev $D/$s grid --policy $D/$s/model --slopes -15 -10 -5 0 5 10 15 --episodes 7
  ev $D/$s grid_cross --policy $D/$s/model --slopes 0 --cross-slopes -10 10 --episodes 7
  rest $D/$s $D/$s/model
done
# governor25's seeds 2 and 3 (default physics; their grids are $G/s2/, $G/s3/) on the rest, beside s1's
rest $D/governor25_s2 $G/s2/model
rest $D/governor25_s3 $G/s3/model
python $D/table.py > $D/table.md
