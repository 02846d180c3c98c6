#!/usr/bin/env bash
# The figures of models/dynamic against cop (docs/results/dynamic/): run from the checkout's root.
set -euo pipefail
D=docs/results/dynamic
ev() { name=$1; shift; biped-slope evaluate --seconds 20 --workers 2 --json "$D/$name.json" --md "$D/$name.md" "$@"; }
ev v25 --policy models/dynamic --slopes -15 -10 -5 0 5 10 15 --episodes 2
ev v25_cross --policy models/dynamic --slopes 0 --cross-slopes -10 -5 5 10 --episodes 2
ev v20 --policy models/dynamic --slopes -15 -10 -5 0 5 10 15 --episodes 2 --command-speed 0.2
ev v20_cross --policy models/dynamic --slopes 0 --cross-slopes -10 -5 5 10 --episodes 2 --command-speed 0.2
ev v15 --policy models/dynamic --slopes -15 -10 -5 0 5 10 15 --episodes 2 --command-speed 0.15
ev v15_cross --policy models/dynamic --slopes 0 --cross-slopes -10 -5 5 10 --episodes 2 --command-speed 0.15
ev cop --policy cop --slopes -15 -10 -5 0 5 10 15 --episodes 2
ev cop_cross --policy cop --slopes 0 --cross-slopes -10 -5 5 10 --episodes 2
ev v15_rand --policy models/dynamic --slopes -5 -2.5 0 2.5 5 --episodes 8 --command-speed 0.15 --randomization default
ev cop_rand --policy cop --slopes -5 -2.5 0 2.5 5 --episodes 8 --randomization default
for v in 0.03 0.12 0.25; do ev "track_$v" --policy models/dynamic --slopes -10 0 10 --episodes 1 --command-speed "$v"; done
biped-slope hard --policies cop,models/dynamic --out "$D/hard"
biped-slope evaluate --policy models/dynamic --slopes 0 10 --episodes 1 --seconds 600 --workers 2 --json "$D/heat25.json" --md "$D/heat25.md"
biped-slope evaluate --policy models/dynamic --slopes 0 10 --episodes 1 --seconds 600 --workers 2 --command-speed 0.15 --json "$D/heat15.json" --md "$D/heat15.md"
# the README's clip: models/dynamic (left) and cop (right) on +5 deg, the same 8 s
biped-slope video --policy models/dynamic --versus cop --slope 5 --seconds 8 --fps 10 --width 280 --height 190 --out "$D/dynamic_vs_cop.gif"
