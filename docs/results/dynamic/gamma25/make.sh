#!/usr/bin/env bash
# configs/ppo_loco_governor25_gamma.yaml (governor25, the fine-tune that made models/dynamic, with the discount
# at 0.995 instead of 0.99) with PPO seeds 1, 2 and 3 from the same start, beside governor25's own three seeds
# (their rest in ../../training_physics/governor25_s2, _s3). From the checkout's root; the training first (the
# three side by side on 2 cores):
#   biped-slope train --config configs/ppo_loco_governor25_gamma.yaml seed=K --run-name loco_gamma25_sK \
#     --export docs/results/dynamic/gamma25/sK/model        (K = 1, 2, 3)
set -euo pipefail
D=docs/results/dynamic/gamma25
G=docs/results/dynamic/governor25
T=docs/results/training_physics
ev() { d=$1; name=$2; shift 2; biped-slope evaluate --seconds 20 --workers 2 --json "$d/$name.json" --md "$d/$name.md" "$@"; }
for s in ${SEEDS:-s1 s2 s3}; do
  m=$D/$s/model
  ev $D/$s grid --policy $m --slopes -15 -10 -5 0 5 10 15 --episodes 7
  ev $D/$s grid_cross --policy $m --slopes 0 --cross-slopes -10 10 --episodes 7
  ev $D/$s rand_0.25 --policy $m --slopes -5 -2.5 0 2.5 5 --episodes 8 --command-speed 0.25 --randomization default
  for v in 0.03 0.12 0.25; do ev $D/$s "track_$v" --policy $m --slopes -10 0 10 --episodes 1 --command-speed "$v"; done
  biped-slope hard --policies $m --out $D/$s/hard
done
{
  echo "Made by \`bash docs/results/dynamic/gamma25/make.sh\` (\`python docs/results/dynamic/seed_table.py\`)."
  echo
  python docs/results/dynamic/seed_table.py "governor25 s1 (\`models/dynamic\`)=$G/s1" \
    "governor25 s2=$G/s2,$T/governor25_s2" "governor25 s3=$G/s3,$T/governor25_s3" \
    "gamma25 s1=$D/s1" "gamma25 s2=$D/s2" "gamma25 s3=$D/s3"
} > $D/table.md
