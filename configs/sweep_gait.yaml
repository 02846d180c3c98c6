# Three seeds of the shipped gait-modulating config (configs/ppo_gait.yaml), each trained for its full
# budget, evaluated on the benchmark's slope grid. `biped-slope sweep` trains a missing trial (one after
# the other) and evaluates every trial; these trials were trained side by side (three
# `biped-slope train` processes at once; commands and wall times in models/fast/README.md), then
# evaluated by this command:
#   biped-slope sweep --config configs/sweep_gait.yaml
base_config: configs/ppo_gait.yaml
out: runs/sweep_gait
search: grid
parameters:
  seed: [0, 1, 2]
overrides:
  - progress_bar=false
workers: 1
cpus_per_trial: 2
eval:
  slopes: [-15, -10, -5, 0, 5, 10, 15]
  cross_slopes: [0]
  episodes: 4
  seconds: 20
  seed: 1000
  bands: {gentle: [0, 5], steep: [10, 15]}
