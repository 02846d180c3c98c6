#!/usr/bin/env bash
# configs/ppo_loco_ramps25.yaml re-trained on the env whose standing pose follows the floor on ramps (fixed_sK/,
# PPO seeds 1, 2, 3, 1 M steps from models/dynamic, three side by side on 2 cores), on the candidates' protocol,
# plain descents of -20 and -25 deg and random ramps of +-15 and +-25 deg at the top command, as make.sh's runs.
# From the checkout's root; the training first:
#   biped-slope train --config configs/ppo_loco_ramps25.yaml seed=K progress_bar=false \
#     --run-name loco_ramps25_fixed_sK --export docs/results/dynamic/ramps25/fixed_sK/model   (K = 1, 2, 3)
set -euo pipefail
D=docs/results/dynamic/ramps25
RUNS="fixed_s1 fixed_s2 fixed_s3"
ev() { d=$1; name=$2; shift 2; biped-slope evaluate --seconds 20 --workers 2 --json "$d/$name.json" --md "$d/$name.md" "$@"; }
for k in $RUNS; do
  bash docs/results/dynamic/protocol25.sh $D/$k
  ev $D/$k descents --policy $D/$k/model --slopes -20 -25 --episodes 8 --command-speed 0.25
  for r in 15 25; do ev $D/$k "ramps_$r" --policy $D/$k/model --ramps -$r $r --episodes 20 --command-speed 0.25; done
done
rows=("governor25 s1 (\`models/dynamic\`)=docs/results/dynamic/governor25/s1")
for k in $RUNS; do rows+=("ramps25 $k=$D/$k"); done
{
  echo "Made by \`bash docs/results/dynamic/ramps25/fixed.sh\` (\`python docs/results/dynamic/seed_table.py\`)."
  echo
  python docs/results/dynamic/seed_table.py "${rows[@]}"
} > $D/table_fixed.md
