#!/usr/bin/env bash
# The candidates' protocol at the top command (0.25 m/s), as seed_table.py reads it:
#   bash docs/results/dynamic/protocol25.sh DIR [MODEL]   (from the checkout's root; MODEL defaults to DIR/model)
# the benchmark's grid (slopes -15...15 deg and cross slopes +-10 deg, seeds 0-6, the same episodes as
# docs/results/benchmark/), every randomisation term on at 0.25 m/s (-5...5 deg, 40 episodes), tracking at
# 0.03/0.12/0.25 m/s (1x/4x/8x cop's flat speed) on -10/0/+10 deg, and the hard cells (the model alone).
set -euo pipefail
D=$1
M=${2:-$D/model}
ev() { name=$1; shift; biped-slope evaluate --seconds 20 --workers 2 --json "$D/$name.json" --md "$D/$name.md" "$@"; }
ev grid --policy "$M" --slopes -15 -10 -5 0 5 10 15 --episodes 7
ev grid_cross --policy "$M" --slopes 0 --cross-slopes -10 10 --episodes 7
ev rand_0.25 --policy "$M" --slopes -5 -2.5 0 2.5 5 --episodes 8 --command-speed 0.25 --randomization default
for v in 0.03 0.12 0.25; do ev "track_$v" --policy "$M" --slopes -10 0 10 --episodes 1 --command-speed "$v"; done
biped-slope hard --policies "$M" --out "$D/hard"
