#!/usr/bin/env bash
# configs/ppo_loco_governor25_kl_polish.yaml (models/dynamic fine-tuned 1 M steps more on its own task with
# PPO's target_kl at 0.02) with PPO seeds 1, 2 and 3, beside models/dynamic. From the checkout's root; the
# training first (the three side by side on 2 cores):
#   biped-slope train --config configs/ppo_loco_governor25_kl_polish.yaml seed=K --run-name loco_kl25_polish_sK \
#     --export docs/results/dynamic/kl25_polish/sK/model        (K = 1, 2, 3)
set -euo pipefail
D=docs/results/dynamic/kl25_polish
G=docs/results/dynamic/governor25
for s in ${SEEDS:-s1 s2 s3}; do bash docs/results/dynamic/protocol25.sh $D/$s; done
{
  echo "Made by \`bash docs/results/dynamic/kl25_polish/make.sh\` (\`python docs/results/dynamic/seed_table.py\`)."
  echo
  python docs/results/dynamic/seed_table.py "governor25 s1 (\`models/dynamic\`)=$G/s1" \
    "kl25_polish s1=$D/s1" "kl25_polish s2=$D/s2" "kl25_polish s3=$D/s3"
} > $D/table.md
