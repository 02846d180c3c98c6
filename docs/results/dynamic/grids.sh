#!/usr/bin/env bash
# The benchmark's grid (slopes -15...15 deg, cross slopes +-10 deg, seeds 0-6, 20 s, the model's top command)
# for each FOLDER's model, into FOLDER/grid.{json,md} and FOLDER/grid_cross.{json,md}, then DIR/ratios.md:
#   bash docs/results/dynamic/grids.sh DIR FOLDER [FOLDER ...]   (FOLDERs under DIR; from the checkout's root)
set -euo pipefail
D=$1
shift
ev() { d=$1; name=$2; shift 2; biped-slope evaluate --seconds 20 --workers 2 --json "$d/$name.json" --md "$d/$name.md" "$@"; }
for k in "$@"; do
  ev "$D/$k" grid --policy "$D/$k/model" --slopes -15 -10 -5 0 5 10 15 --episodes 7
  ev "$D/$k" grid_cross --policy "$D/$k/model" --slopes 0 --cross-slopes -10 10 --episodes 7
done
python docs/results/dynamic/ratios.py "$D" "$@"
