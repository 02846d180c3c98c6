#!/usr/bin/env bash
# The current-limit cost at 0.3 with the curriculum to the grid's extremes (configs/ppo_loco_limit_wide.yaml,
# seed 0, 3.0 M steps), exported to model/, on the protocol every dynamic candidate runs. From the
# checkout's root; the training (about an hour on 2 cores) and the export first:
#   biped-slope train --config configs/ppo_loco_limit_wide.yaml --run-name loco_limit_wide_s0 \
#     --export docs/results/dynamic/limit_wide/model
set -euo pipefail
bash docs/results/dynamic/protocol.sh docs/results/dynamic/limit_wide
