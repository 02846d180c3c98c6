# Residual PPO on top of the paper's CoP-feedback walking gait, trained on ramps: the floor is a chain
# of planar segments whose gradient changes along the walk (terrain: ramps, segments 0.3-1.0 m). The
# slope curriculum widens the segments' gradients from +-5 to +-15 degrees and the cross slope from 0
# to +-10 degrees as the training success rate rises. Otherwise configs/ppo_residual.yaml.
#   biped-slope train --config configs/ppo_residual_ramps.yaml --export models/residual_ramps
env_id: BipedSlopeResidual-v0
env_kwargs:
  base_policy: cop
  residual_scale: 0.12             # half the peak torque at stall (0.5 tau_peak / G, 24 V drive)
  terrain: ramps
  ramp_length_m: [0.3, 1.0]
max_episode_steps: 2000          # 20 s episodes
policy: MlpPolicy
policy_kwargs:
  net_arch: {pi: [64, 64], vf: [64, 64]}
  activation_fn: tanh
  log_std_init: -2.0             # std 0.135 of the residual, times residual_scale
  ortho_init: true
zero_init_actor: true
hyperparameters:
  learning_rate: !!float 3e-4
  n_steps: 512                   # per env: 8 x 512 = 4096 steps per rollout
  batch_size: 256
  n_epochs: 10
  gamma: 0.995                   # 2 s horizon at 100 Hz: with 0.99 (1 s) the residual learnt to trade falls a few seconds later for speed
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0, clip_reward: 10.0}
n_envs: 8                        # 8 envs: measured faster than 2 on the 2 cores
vec_env: threaded                # one process, the physics in threads: the same run as subproc, faster
n_timesteps: !!float 1e6         # ramps cost about 1.9x the plane's step time (bench-speed)
seed: 0
checkpoint_freq: 100000
success_speed: 0.01              # [m/s] a training episode succeeds with no fall and >= 0.2 m in 20 s
curriculum:
  enabled: true
  slope_start_deg: 5.0
  slope_max_deg: 15.0
  cross_start_deg: 0.0
  cross_max_deg: 10.0
  levels: 4
  success_threshold: 0.7
  window: 40
