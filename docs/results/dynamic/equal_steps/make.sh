#!/usr/bin/env bash
# The learned policies at equal env steps (table.md): models/dynamic's seed-2 run at its 1.0 M-step
# checkpoint (dynamic_1M/, exported by export.py from runs/loco_s2) on the benchmark's grid (the same cells and
# seeds) and hard cells, beside the committed benchmark's records of the others. From the checkout's root.
set -euo pipefail
D=docs/results/dynamic/equal_steps
ev() { name=$1; shift; biped-slope evaluate --policy "$D/dynamic_1M" --seconds 20 --workers 2 --episodes 7 --json "$D/$name.json" --md "$D/$name.md" "$@"; }
ev grid --slopes -15 -10 -5 0 5 10 15
ev grid_cross --slopes 0 --cross-slopes -10 10
biped-slope hard --policies "$D/dynamic_1M" --out "$D/hard"
python "$D/table.py"
