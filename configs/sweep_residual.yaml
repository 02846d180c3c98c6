# Four seeds of the residual config (configs/ppo_residual.yaml), each trained for 131,072 steps (32
# rollouts of 8 envs x 512) instead of 1 M, so that the sweep fits in about a quarter of an hour on this
# 2-core machine: measured here, 114-131 s of training per trial and 10 min 56 s for the four trials
# with an evaluation of 9 slopes (docs/results/sweep_residual/). The evaluation goes past the training
# curriculum's +-15 deg (the 'beyond' band) because on 10-15 deg every seed keeps the base controller's
# success. The spread across seeds, not the level, is the point: the shipped model trains for 1 M steps.
#   biped-slope sweep --config configs/sweep_residual.yaml            # one trial after the other
#   biped-slope sweep --config configs/sweep_residual.yaml --address auto   # on a running Ray cluster
# Interrupted? Run the same command again: finished trials are kept, started ones resume; a changed
# eval section re-evaluates the trained models without training them again.
base_config: configs/ppo_residual.yaml
out: runs/sweep_residual
search: grid
parameters:
  seed: [0, 1, 2, 3]
overrides:
  - n_timesteps=131072
  - checkpoint_freq=32768           # a checkpoint every 8 rollouts: an interrupted trial loses < 1 min
  - progress_bar=false
workers: 1                          # the 2 cores run one trial (8 envs) at a time; raise it on a cluster
cpus_per_trial: 2                   # what a trial asks of a Ray cluster (its envs share these cores)
eval:
  slopes: [-22.5, -20, -17.5, -15, -12.5, -10, -5, 0, 5, 10, 12.5, 15, 17.5, 20, 22.5]
  cross_slopes: [0]
  episodes: 2
  seconds: 20
  seed: 1000
  bands: {gentle: [0, 5], steep: [10, 15], beyond: [17.5, 22.5]}
