#!/usr/bin/env bash
# configs/ppo_loco_governor25_kl.yaml (governor25, the fine-tune that made models/dynamic, with PPO's target_kl
# at 0.02) with PPO seeds 1, 2 and 3 from the same start, beside governor25's own three seeds
# (their rest in ../../training_physics/governor25_s2, _s3). From the checkout's root; the training first (the
# three side by side on 2 cores):
#   biped-slope train --config configs/ppo_loco_governor25_kl.yaml seed=K --run-name loco_kl25_sK \
#     --export docs/results/dynamic/kl25/sK/model        (K = 1, 2, 3)
set -euo pipefail
bash docs/results/dynamic/beside_governor25.sh docs/results/dynamic/kl25 kl25
