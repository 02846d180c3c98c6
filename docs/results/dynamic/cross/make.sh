#!/usr/bin/env bash
# configs/ppo_loco.yaml's three seeds (3 M steps each, models/dynamic_base/seed0-2) fine-tuned for 1 M steps
# on the grid's full slope and cross-slope ranges (configs/ppo_loco_cross.yaml): seed 1 is models/dynamic_cross/seed1 (then models/dynamic),
# seeds 0 and 2 models/dynamic_cross/seed0 and seed2; sK/ holds seed K's tables on the protocol every
# dynamic candidate runs, base/ those of the shipped model's base (models/dynamic_base/seed1). From the
# checkout's root; the training (about 15 minutes per seed on 2 cores, 25-30 with two side by side) first:
#   biped-slope train --config configs/ppo_loco_cross.yaml init_from=models/dynamic_base/seed1 seed=1 \
#     --run-name loco_cross_s1 --export models/dynamic_cross/seed1
#   (seeds 0 and 2: init_from=models/dynamic_base/seed<k> seed=<k>, --export models/dynamic_cross/seed<k>)
set -euo pipefail
P=docs/results/dynamic/protocol.sh
D=docs/results/dynamic/cross
bash $P $D/s1 models/dynamic_cross/seed1
bash $P $D/s0 models/dynamic_cross/seed0
bash $P $D/s2 models/dynamic_cross/seed2
bash $P $D/base models/dynamic_base/seed1
python docs/results/dynamic/ratios.py $D s1 base s0 s2
