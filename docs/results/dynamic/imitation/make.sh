#!/usr/bin/env bash
# configs/ppo_loco.yaml with the reference gait's imitation term (configs/ppo_loco_imitation.yaml, seed 0,
# 3.0 M steps), exported to model/, on the protocol every dynamic candidate runs. From the checkout's root;
# the training (about 45 minutes on 2 cores) and the export first:
#   biped-slope train --config configs/ppo_loco_imitation.yaml --run-name loco_imitation_s0 \
#     --export docs/results/dynamic/imitation/model
set -euo pipefail
bash docs/results/dynamic/protocol.sh docs/results/dynamic/imitation
