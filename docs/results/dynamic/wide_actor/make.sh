#!/usr/bin/env bash
# The locomotion task from scratch in one stage on models/dynamic's final task, 4 M steps on the 2 ms x 5
# training physics, with the 64 x 64 actor (configs/ppo_loco_v2_scratch.yaml) and with a 256 x 256 one
# (configs/ppo_loco_v2_wide.yaml), seed 0 each, on the candidates' protocol at the top command (every figure on
# the default physics). From the checkout's root; the training first (the two side by side on 2 cores):
#   biped-slope train --config configs/ppo_loco_v2_scratch.yaml --run-name loco_v2_scratch_s0 \
#     --export docs/results/dynamic/wide_actor/scratch_s0/model
#   biped-slope train --config configs/ppo_loco_v2_wide.yaml --run-name loco_v2_wide_s0 \
#     --export docs/results/dynamic/wide_actor/wide_s0/model
set -euo pipefail
D=docs/results/dynamic/wide_actor
for k in ${RUNS:-scratch_s0 wide_s0}; do bash docs/results/dynamic/protocol25.sh $D/$k; done
{
  echo "Made by \`bash docs/results/dynamic/wide_actor/make.sh\` (\`python docs/results/dynamic/seed_table.py\`)."
  echo
  python docs/results/dynamic/seed_table.py "governor25 s1 (\`models/dynamic\`, 3 stages, 5 M steps)=docs/results/dynamic/governor25/s1" \
    "scratch 64 x 64, seed 0=$D/scratch_s0,,2 ms x 5" "wide 256 x 256, seed 0=$D/wide_s0,,2 ms x 5"
} > $D/table.md
