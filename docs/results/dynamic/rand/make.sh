#!/usr/bin/env bash
# models/dynamic_cross/seed1 fine-tuned 1 M steps more with twice the randomised share of the episodes (0.6;
# configs/ppo_loco_rand.yaml), exported to s1/model/, on the protocol every dynamic candidate runs. From the
# checkout's root; the training (1,260 s on 2 cores, a second training beside it part of the time) first:
#   biped-slope train --config configs/ppo_loco_rand.yaml --run-name loco_rand_s1 \
#     --export docs/results/dynamic/rand/s1/model
set -euo pipefail
bash docs/results/dynamic/protocol.sh docs/results/dynamic/rand/s1
python docs/results/dynamic/ratios.py docs/results/dynamic/rand s1
