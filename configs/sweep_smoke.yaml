# Two tiny trials (configs/smoke.yaml, seeds 0 and 1: 384 steps each on the joint-hold residual) run at
# once on a local Ray, each evaluated on flat ground for 0.5 s: the pipeline of `biped-slope sweep` in
# well under a minute (tests/eval/test_distributed.py runs it).
#   biped-slope sweep --config configs/sweep_smoke.yaml
base_config: configs/smoke.yaml
out: runs/sweep_smoke
search: grid
parameters:
  seed: [0, 1]
overrides:
  - vec_env=dummy                   # the envs in the trial's process: no worker start-up
  - progress_bar=false
workers: 2
cpus_per_trial: 1
eval:
  slopes: [0, 2]
  cross_slopes: [0]
  episodes: 1
  seconds: 0.5
  seed: 1000
  bands: {flat: [0, 0], gentle: [0.1, 5]}
  success_distance: -1.0            # success = no fall (0.5 s of standing covers no distance)
