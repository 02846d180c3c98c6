#!/usr/bin/env bash
# A governor25 variant's three PPO seeds (DIR/s1..s3/model, trained from models/dynamic_cross/seed1 as governor25's
# were) on the candidates' protocol at the top command (protocol25.sh), then DIR/table.md beside governor25's own
# three seeds (their rest in ../training_physics/governor25_s2, _s3):
#   bash docs/results/dynamic/beside_governor25.sh DIR NAME   (from the checkout's root; NAME labels the rows)
# SEEDS="s1 s3" evaluates those alone; SEEDS= makes the table alone.
set -euo pipefail
D=$1
N=$2
G=docs/results/dynamic/governor25
T=docs/results/training_physics
for s in ${SEEDS-s1 s2 s3}; do bash docs/results/dynamic/protocol25.sh $D/$s; done
{
  echo "Made by \`bash $D/make.sh\` (\`python docs/results/dynamic/seed_table.py\`)."
  echo
  python docs/results/dynamic/seed_table.py "governor25 s1 (\`models/dynamic\`)=$G/s1" \
    "governor25 s2=$G/s2,$T/governor25_s2" "governor25 s3=$G/s3,$T/governor25_s3" \
    "$N s1=$D/s1" "$N s2=$D/s2" "$N s3=$D/s3"
} > $D/table.md
