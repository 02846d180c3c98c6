#!/usr/bin/env bash
# models/dynamic_cross/seed1 fine-tuned 1 M steps more by configs/ppo_loco_governor25.yaml (configs/ppo_loco_cap25.yaml
# with the command governed on a climb at the cap's power) with PPO seeds 1, 2 and 3, exported to sK/model/,
# on the benchmark's grid at the top command (0.25 m/s). From the checkout's root; the training first (the
# three side by side on 2 cores):
#   biped-slope train --config configs/ppo_loco_governor25.yaml seed=K --run-name loco_governor25_sK \
#     --export docs/results/dynamic/governor25/sK/model        (K = 1, 2, 3)
set -euo pipefail
D=docs/results/dynamic/governor25
ev() { d=$1; name=$2; shift 2; biped-slope evaluate --seconds 20 --workers 2 --json "$d/$name.json" --md "$d/$name.md" "$@"; }
# the other two training seeds' pipelines (models/dynamic_seeds/seed0, seed2), trained side by side:
#   biped-slope train --config configs/ppo_loco_governor25.yaml init_from=models/dynamic_cross/seedK seed=K \
#     --run-name loco_governor25_baseK --export docs/results/dynamic/governor25/baseK/model   (K = 0, 2)
bash docs/results/dynamic/grids.sh $D s1 s2 s3 base0 base2
# s1 (models/dynamic) on the rest of the candidates' protocol, tracking at 1x, 4x and 8x cop's flat speed,
# and 10-minute walks at the top command
TRACK="0.03 0.12 0.25" bash docs/results/dynamic/protocol.sh $D/s1
biped-slope evaluate --policy $D/s1/model --slopes 0 10 --episodes 1 --seconds 600 --workers 2 --json $D/s1/heat25.json --md $D/s1/heat25.md
# s1 randomised at 0.2 and 0.25 m/s too (the protocol's are at 0.15): every term on, and the motor strength alone
for v in 0.2 0.25; do
  ev $D/s1 "rand_$v" --policy $D/s1/model --slopes -5 -2.5 0 2.5 5 --episodes 8 --command-speed $v --randomization default
  ev $D/s1 "term_motor_strength_$v" --policy $D/s1/model --slopes 0 2.5 --episodes 4 --command-speed $v --randomization motor_strength
done
# the model it starts from (models/dynamic_cross/seed1) at its top command, 0.2 m/s, on the same two
ev $D/cross_s1 rand_0.2 --policy models/dynamic_cross/seed1 --slopes -5 -2.5 0 2.5 5 --episodes 8 --command-speed 0.2 --randomization default
ev $D/cross_s1 term_motor_strength_0.2 --policy models/dynamic_cross/seed1 --slopes 0 2.5 --episodes 4 --command-speed 0.2 --randomization motor_strength
