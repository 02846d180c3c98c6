# Four seeds of the residual config (configs/ppo_residual.yaml), each trained for 131,072 steps (32
# rollouts of 8 envs x 512) instead of 1 M, so that a trial fits in about 5 minutes on this 2-core
# machine: this config trains at 543 env steps/s (`biped-slope bench-speed`, docs/results/bench_speed.md)
# to 1,039 (the shipped model's 1 M-step run, models/residual/meta.json), so 2-4 min of training, plus
# about 1 min for the evaluation below (18 episodes of 2,000 steps at the 1.4 ms per step that
# bench-speed measured for the residual). Not yet run here as a whole. The spread across seeds, not the
# level, is the point: the shipped model trains for 1 M steps.
#   biped-slope sweep --config configs/sweep_residual.yaml            # one trial after the other
#   biped-slope sweep --config configs/sweep_residual.yaml --address auto   # on a running Ray cluster
# Interrupted? Run the same command again: finished trials are kept, started ones resume.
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
  slopes: [-15, -12.5, -10, -5, 0, 5, 10, 12.5, 15]
  cross_slopes: [0]
  episodes: 2
  seconds: 20
  seed: 1000
  bands: {gentle: [0, 5], steep: [10, 15]}
