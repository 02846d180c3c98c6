#!/usr/bin/env bash
# The fine-tune of the first models/dynamic (now models/dynamic_base/seed0; its tables here were made when it was models/dynamic) on wider ranges (configs/ppo_loco_wide.yaml; its model in model/),
# against it on the same cells and seeds: run from the checkout's root.
set -euo pipefail
D=docs/results/dynamic/finetune
M=$D/model
ev() { name=$1; shift; biped-slope evaluate --seconds 20 --workers 2 --json "$D/$name.json" --md "$D/$name.md" "$@"; }
CELLS=(--slopes -15 -10 -5 0 5 10 15 --cross-slopes 0 --episodes 2)
CROSS=(--slopes 0 --cross-slopes -10 -5 5 10 --episodes 2)
for v in 0.3 0.25 0.2; do
  ev "grid_$v" --policy "$M" "${CELLS[@]}" --command-speed "$v"
  ev "cross_$v" --policy "$M" "${CROSS[@]}" --command-speed "$v"
done
RAND=(--slopes -5 0 5 --episodes 4 --randomization default --command-speed 0.2)
ev rand_0.2 --policy "$M" "${RAND[@]}"
ev rand_0.2_dynamic --policy models/dynamic_base/seed0 "${RAND[@]}"
# why models/dynamic falls when randomised: each term alone at its default range, and one motor-strength
# factor on every drive (motor_strength.py)
for t in motor_strength push_impulse action_latency obs_delay friction mass_scale; do
  biped-slope evaluate --policy models/dynamic_base/seed0 --slopes 0 2.5 --episodes 4 --seconds 20 --workers 2 --command-speed 0.15 --randomization "$t" --json "$D/term_$t.json" --md "$D/term_$t.md"
done
python docs/results/dynamic/motor_strength.py models/dynamic_base/seed0 "$D/motor_strength.json"
