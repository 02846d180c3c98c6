#!/usr/bin/env bash
# models/dynamic fine-tuned 1 M steps more on ramps by configs/ppo_loco_ramps25.yaml (steep25 on ramps, the command
# governed on descents at 2.65 W, PPO's target_kl 0.02; sK/) and by configs/ppo_loco_ramps25_gentle.yaml (the same
# with a curriculum from ramps of +-2.5 deg; gentle_sK/), PPO seeds 1, 2 and 3, on the candidates' protocol, plain
# descents of -20 and -25 deg at the top command, and random ramps of gradients in +-15 and +-25 deg; models/dynamic
# beside them on the last two. From the checkout's root; the training first (each config's three side by side on
# 2 cores):
#   biped-slope train --config configs/ppo_loco_ramps25.yaml seed=K --run-name loco_ramps25_sK \
#     --export docs/results/dynamic/ramps25/sK/model        (K = 1, 2, 3)
#   biped-slope train --config configs/ppo_loco_ramps25_gentle.yaml seed=K progress_bar=false \
#     --run-name loco_ramps25_gentle_sK --export docs/results/dynamic/ramps25/gentle_sK/model
set -euo pipefail
D=docs/results/dynamic/ramps25
RUNS="s1 s2 s3 gentle_s1 gentle_s2 gentle_s3"
ev() { d=$1; name=$2; shift 2; biped-slope evaluate --seconds 20 --workers 2 --json "$d/$name.json" --md "$d/$name.md" "$@"; }
for k in $RUNS; do bash docs/results/dynamic/protocol25.sh $D/$k; done
for k in dynamic $RUNS; do
  p=$([ $k = dynamic ] && echo models/dynamic || echo $D/$k/model)
  ev $D/$k descents --policy $p --slopes -20 -25 --episodes 8 --command-speed 0.25
  for r in 15 25; do ev $D/$k "ramps_$r" --policy $p --ramps -$r $r --episodes 20 --command-speed 0.25; done
done
# models/dynamic on gentler random ramps, at the top command and at 0.1 m/s
for r in 2 5 10; do for v in 0.25 0.1; do
  ev $D/dynamic "ramps_${r}_$v" --policy models/dynamic --ramps -$r $r --episodes 20 --command-speed $v
done; done
rows=("governor25 s1 (\`models/dynamic\`)=docs/results/dynamic/governor25/s1")
for k in $RUNS; do rows+=("ramps25 $k=$D/$k"); done
{
  echo "Made by \`bash docs/results/dynamic/ramps25/make.sh\` (\`python docs/results/dynamic/seed_table.py\`)."
  echo
  python docs/results/dynamic/seed_table.py "${rows[@]}"
} > $D/table.md
