# PPO from scratch on BipedSlope-v0: the same env, rewards, budget, curriculum and PPO settings as
# configs/ppo_residual.yaml, without the analytic controller underneath (the comparison baseline), but
# for gamma (0.99 here, 0.995 for the residual) and the initial log-std (-0.5: exploration from scratch).
#   biped-slope train --config configs/ppo_scratch.yaml --export models/scratch
env_id: BipedSlope-v0
env_kwargs: {}
max_episode_steps: 2000          # 20 s episodes
policy: MlpPolicy
policy_kwargs:
  net_arch: {pi: [64, 64], vf: [64, 64]}
  activation_fn: tanh
  log_std_init: -0.5
  ortho_init: true
zero_init_actor: false
hyperparameters:
  learning_rate: !!float 3e-4
  n_steps: 512
  batch_size: 256
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0, clip_reward: 10.0}
n_envs: 8                        # 8 envs: measured faster than 2 on the 2 cores
vec_env: threaded                # one process, the physics of the 8 envs in one thread per core: the same run as subproc
n_timesteps: !!float 1e6         # <= 30 min wall on the 2-core machine (see models/*/README.md)
seed: 0
checkpoint_freq: 100000
success_speed: 0.01
curriculum:
  enabled: true
  slope_start_deg: 5.0
  slope_max_deg: 15.0
  cross_start_deg: 0.0
  cross_max_deg: 10.0
  levels: 4
  success_threshold: 0.7
  window: 40
