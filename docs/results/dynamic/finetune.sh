#!/usr/bin/env bash
# A fine-tune's evaluation at its top command (0.25 m/s), as models/dynamic's (governor25/s1/, hard/): the
# benchmark's grid (grids.sh, then DIR/ratios.md), the hard cells and every randomisation term on (the
# default ranges), for each FOLDER's model, into DIR/FOLDER/:
#   bash docs/results/dynamic/finetune.sh DIR FOLDER [FOLDER ...]   (FOLDERs under DIR; from the checkout's root)
set -euo pipefail
D=$1
shift
bash docs/results/dynamic/grids.sh "$D" "$@"
for k in "$@"; do
  biped-slope hard --policies "$D/$k/model" --out "$D/$k/hard"
  biped-slope evaluate --seconds 20 --workers 2 --json "$D/$k/rand_0.25.json" --md "$D/$k/rand_0.25.md" \
    --policy "$D/$k/model" --slopes -5 -2.5 0 2.5 5 --episodes 8 --command-speed 0.25 --randomization default
done
