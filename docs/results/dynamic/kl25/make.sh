#!/usr/bin/env bash
# configs/ppo_loco_governor25_kl.yaml (governor25, the fine-tune that made models/dynamic, with PPO's target_kl
# at 0.02) with PPO seeds 1, 2 and 3 from the same start, beside governor25's own three seeds
# (their rest in ../../training_physics/governor25_s2, _s3). From the checkout's root; the training first (the
# three side by side on 2 cores):
#   biped-slope train --config configs/ppo_loco_governor25_kl.yaml seed=K --run-name loco_kl25_sK \
#     --export docs/results/dynamic/kl25/sK/model        (K = 1, 2, 3)
set -euo pipefail
D=docs/results/dynamic/kl25
G=docs/results/dynamic/governor25
T=docs/results/training_physics
for s in ${SEEDS:-s1 s2 s3}; do bash docs/results/dynamic/protocol25.sh $D/$s; done
{
  echo "Made by \`bash docs/results/dynamic/kl25/make.sh\` (\`python docs/results/dynamic/seed_table.py\`)."
  echo
  python docs/results/dynamic/seed_table.py "governor25 s1 (\`models/dynamic\`)=$G/s1" \
    "governor25 s2=$G/s2,$T/governor25_s2" "governor25 s3=$G/s3,$T/governor25_s3" \
    "kl25 s1=$D/s1" "kl25 s2=$D/s2" "kl25 s3=$D/s3"
} > $D/table.md
