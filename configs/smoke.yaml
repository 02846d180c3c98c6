# Tiny run for the tests and for trying the pipeline: a few hundred steps of the residual on the
# joint-hold base (fast, and independent of the walking gait), 2 SubprocVecEnv workers, a checkpoint
# every rollout (2 envs x 64 steps = 128 steps).
#   biped-slope train --config configs/smoke.yaml
env_id: BipedSlopeResidual-v0
env_kwargs:
  base_policy: hold
  residual_scale: 0.3
  slope_range_deg: [-2.0, 2.0]
max_episode_steps: 100
policy_kwargs:
  net_arch: {pi: [16, 16], vf: [16, 16]}
  activation_fn: tanh
  log_std_init: -2.0
zero_init_actor: true
hyperparameters:
  learning_rate: !!float 3e-4
  n_steps: 64
  batch_size: 64
  n_epochs: 2
n_envs: 2
vec_env: subproc
n_timesteps: 384
seed: 0
checkpoint_freq: 128
progress_bar: false
