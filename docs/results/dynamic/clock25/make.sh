#!/usr/bin/env bash
# models/dynamic fine-tuned 1.5 M steps more by configs/ppo_loco_clock25.yaml (wide25 with the clock rate
# set by the policy, clock_modulation 0.5) with PPO seed 1, exported to s1/model/. From
# the checkout's root; the training first:
#   biped-slope train --config configs/ppo_loco_clock25.yaml seed=1 progress_bar=false \
#     --run-name loco_clock25_s1 --export docs/results/dynamic/clock25/s1/model
# and the same run continued to 3 M steps, exported to s1_3m/model/:
#   biped-slope train --resume loco_clock25_s1 n_timesteps=3000000 progress_bar=false \
#     --export docs/results/dynamic/clock25/s1_3m/model
# then the benchmark's grid at the top command (0.25 m/s), the hard cells and every randomisation term on
# (the default ranges) at 0.25 m/s, as models/dynamic's (../governor25/s1/, ../hard/), for each.
set -euo pipefail
D=docs/results/dynamic/clock25
ev() { d=$1; name=$2; shift 2; biped-slope evaluate --seconds 20 --workers 2 --json "$d/$name.json" --md "$d/$name.md" "$@"; }
bash docs/results/dynamic/grids.sh $D s1 s1_3m
for k in s1 s1_3m; do
  biped-slope hard --policies $D/$k/model --out $D/$k/hard
  ev $D/$k rand_0.25 --policy $D/$k/model --slopes -5 -2.5 0 2.5 5 --episodes 8 --command-speed 0.25 --randomization default
done
