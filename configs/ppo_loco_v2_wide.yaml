# configs/ppo_loco_v2_scratch.yaml (the task from scratch in one stage; read its header) with one change: the
# actor 256 x 256 instead of 64 x 64 (the critic alike, 256 x 256 instead of 128 x 128). The field's
# locomotion actors are wider (legged_gym 512-256-128, MuJoCo Playground 4 x 128); every models/dynamic so
# far has had 64 x 64, and its fine-tunes traded speed against robustness (docs/results/dynamic/).
#   biped-slope train --config configs/ppo_loco_v2_wide.yaml --run-name loco_v2_wide_s0 \
#     --export docs/results/dynamic/wide_actor/wide_s0/model
env_id: BipedSlopeLoco-v2
env_kwargs:
  randomization: default           # every term, in 30 % of the episodes (the rest nominal)
  randomization_share: 0.3
  housing_temp_range_c: [25.0, 60.0]
  # interface (the env's defaults):
  action_scale: 0.25               # [rad] the field's 0.25-0.5; the probe's 0.25 walked
  servo_kp: 1.5                    # [1/rad] 1.5 G per rad (28 N m/rad on the hips at 24 V)
  servo_kd: 0.0                    # the drives' back-EMF (b = 2.06 N m s/rad on the hips) damps
  pd_rate: physics                 # 16 % slower per step than once per control step (measured)
  command_speed_range: [0.0, 0.25] # [m/s] standing to about 8x the analytic gait (v2's)
  climb_power_w: 1.5               # [W] the tracked speed's cap on a climb (v2's)
  command_governor_w: 1.5          # [W] the command (observed, clocked) capped alike (v2's)
  timestep: 0.002                  # [s] the cheaper training physics, 2 ms x 5 (docs/results/training_physics/)
  frame_skip: 5
  observe_slope: true              # critic only
  observe_randomization: true      # critic only
  observe_temperature: true        # critic only
max_episode_steps: 2000          # 20 s episodes
policy: MlpPolicy
policy_kwargs:
  net_arch: {pi: [256, 256], vf: [256, 256]}  # the change
  activation_fn: tanh
  log_std_init: -1.0
  ortho_init: true
  critic_only: [slope, randomization, temperature]
zero_init_actor: true
hyperparameters:
  learning_rate: !!float 3e-4
  n_steps: 512                   # per env: 8 x 512 = 4096 steps per rollout
  batch_size: 256
  n_epochs: 10
  gamma: 0.99                    # a 1-s horizon: about two gait cycles
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0, clip_reward: 10.0}
n_envs: 8
vec_env: threaded
n_timesteps: !!float 4e6
seed: 0
checkpoint_freq: 200000
success_speed: 0.01              # [m/s] a training episode succeeds with no fall and >= 0.2 m in 20 s
curriculum:
  enabled: true
  mode: per_env
  levels: 10
  slope_start_deg: 5.0
  slope_max_deg: 15.0
  cross_start_deg: 0.0
  cross_max_deg: 10.0
  command_min_mps: 0.0
  command_start_mps: 0.1
  command_max_mps: 0.25
  promote_ratio: 0.8
  demote_ratio: 0.5
  random_share: 0.2
