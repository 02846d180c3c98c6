#!/usr/bin/env bash
# The protocol every candidate for models/dynamic runs (its tables beside models/dynamic's in ..):
#   bash docs/results/dynamic/protocol.sh DIR [MODEL]   (from the checkout's root; MODEL defaults to DIR/model)
# the benchmark's grid (slopes -15...15 deg and cross slopes +-10 deg, seeds 0-6, the top command; the
# same episodes as docs/results/benchmark/), every randomisation term on, the motor-strength term alone
# and one motor strength on every drive, tracking at 0.03/0.12/0.2 m/s on -10/0/+10 deg (TRACK="v ..." sets
# the speeds: 0.03/0.12/0.25 are 1x/4x/8x cop's flat speed), and the hard cells (the model alone: cop's are
# ../hard/; HARD=0 skips them). equal_steps/table.py reads grid*.json and hard/.
set -euo pipefail
D=$1
M=${2:-$D/model}
ev() { name=$1; shift; biped-slope evaluate --seconds 20 --workers 2 --json "$D/$name.json" --md "$D/$name.md" "$@"; }
ev grid --policy "$M" --slopes -15 -10 -5 0 5 10 15 --episodes 7
ev grid_cross --policy "$M" --slopes 0 --cross-slopes -10 10 --episodes 7
ev rand_0.15 --policy "$M" --slopes -5 -2.5 0 2.5 5 --episodes 8 --command-speed 0.15 --randomization default
ev term_motor_strength --policy "$M" --slopes 0 2.5 --episodes 4 --command-speed 0.15 --randomization motor_strength
python docs/results/dynamic/motor_strength.py "$M" "$D/motor_strength.json"
for v in ${TRACK:-0.03 0.12 0.2}; do ev "track_$v" --policy "$M" --slopes -10 0 10 --episodes 1 --command-speed "$v"; done
[ "${HARD:-1}" = 0 ] || biped-slope hard --policies "$M" --out "$D/hard"
