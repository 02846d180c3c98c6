# Three seeds of the variant tried before the shipped config (configs/ppo_gait_ramps.yaml: full residual
# authority, trained on ramps), evaluated on the benchmark's slope grid as configs/sweep_gait.yaml does.
# The trials were trained side by side (three `biped-slope train` processes, 1.5 M steps, then
# `--resume RUN n_timesteps=3600000`), then evaluated by this command:
#   biped-slope sweep --config configs/sweep_gait_ramps.yaml
base_config: configs/ppo_gait_ramps.yaml
out: runs/sweep_gait_ramps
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
