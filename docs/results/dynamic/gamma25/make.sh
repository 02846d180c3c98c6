#!/usr/bin/env bash
# configs/ppo_loco_governor25_gamma.yaml (governor25, the fine-tune that made models/dynamic, with the discount
# at 0.995 instead of 0.99) with PPO seeds 1, 2 and 3 from the same start, beside governor25's own three seeds
# (their rest in ../../training_physics/governor25_s2, _s3). From the checkout's root; the training first (the
# three side by side on 2 cores):
#   biped-slope train --config configs/ppo_loco_governor25_gamma.yaml seed=K --run-name loco_gamma25_sK \
#     --export docs/results/dynamic/gamma25/sK/model        (K = 1, 2, 3)
set -euo pipefail
bash docs/results/dynamic/beside_governor25.sh docs/results/dynamic/gamma25 gamma25
