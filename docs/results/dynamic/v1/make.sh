#!/usr/bin/env bash
# The v1 observation's model (BipedSlopeLoco-v1, configs/ppo_loco_v1.yaml) against cop, on the protocols
# of models/dynamic's figures (../make.sh, ../finetune/make.sh), so that each table here pairs with one
# there. Run from the checkout's root; M overrides the model folder.
set -euo pipefail
D=docs/results/dynamic/v1
M=${M:-models/dynamic_v1}
ev() { name=$1; shift; biped-slope evaluate --seconds 20 --workers 2 --json "$D/$name.json" --md "$D/$name.md" "$@"; }
# every randomisation term on, -5...5 deg, 40 episodes (../v15_rand.md: models/dynamic 21 of 40)
ev rand_0.15 --policy "$M" --slopes -5 -2.5 0 2.5 5 --episodes 8 --command-speed 0.15 --randomization default
ev rand_0.2 --policy "$M" --slopes -5 -2.5 0 2.5 5 --episodes 8 --randomization default
# each term alone (../finetune/term_*.md) and one motor-strength factor on every drive
for t in motor_strength push_impulse action_latency obs_delay friction mass_scale; do
  ev "term_$t" --policy "$M" --slopes 0 2.5 --episodes 4 --command-speed 0.15 --randomization "$t"
done
python "$D/motor_strength.py" "$M"
# the benchmark's grid (63 episodes), its randomisation table and its hard cells, with cop beside it
biped-slope benchmark --policies "cop,$M" --no-push --out "$D/bench"
# tracking at 1x, 4x and 7x cop's flat speed, and heat over 10 minutes at the top command
for v in 0.03 0.12 0.2; do ev "track_$v" --policy "$M" --slopes -10 0 10 --episodes 1 --command-speed "$v"; done
biped-slope evaluate --policy "$M" --slopes 0 10 --episodes 1 --seconds 600 --workers 2 --json "$D/heat20.json" --md "$D/heat20.md"
