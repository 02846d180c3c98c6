#!/usr/bin/env bash
# models/dynamic fine-tuned 1 M steps more by configs/ppo_loco_steep25.yaml (the curriculum's slopes to +-25 deg),
# PPO seed 1, on the candidates' protocol, and both models on plain descents of -20 and -25 deg at the top
# command and at 0.1 and 0 m/s. From the checkout's root; the training first:
#   biped-slope train --config configs/ppo_loco_steep25.yaml --run-name loco_steep25_s1 \
#     --export docs/results/dynamic/steep25/s1/model
set -euo pipefail
D=docs/results/dynamic/steep25
ev() { d=$1; name=$2; shift 2; biped-slope evaluate --seconds 20 --workers 2 --json "$d/$name.json" --md "$d/$name.md" "$@"; }
m=$D/s1/model
bash docs/results/dynamic/protocol25.sh $D/s1
for k in dynamic s1; do
  p=$([ $k = s1 ] && echo $m || echo models/dynamic)
  for v in 0.25 0.1 0; do ev $D/$k "descents_$v" --policy $p --slopes -20 -25 --episodes 4 --command-speed $v; done
done
{
  echo "Made by \`bash docs/results/dynamic/steep25/make.sh\` (\`python docs/results/dynamic/seed_table.py\`)."
  echo
  python docs/results/dynamic/seed_table.py "governor25 s1 (\`models/dynamic\`)=docs/results/dynamic/governor25/s1" \
    "steep25 s1=$D/s1"
} > $D/table.md
