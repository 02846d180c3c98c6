# An experiment, not the recipe of a shipped model: models/dynamic_base/seed0 (configs/ppo_loco.yaml,
# 3 M steps from scratch; models/dynamic until it was fine-tuned by ppo_loco_cross.yaml; its return was still rising) fine-tuned for 2 M more steps on wider ranges, with the same task,
# reward and network, to reach 8x the analytic gait on every cell. It did not: the figures are in
# docs/results/dynamic/finetune/ (made by its make.sh from the run folder this config writes).
# What it changes, and why (the first stage's misses on the quick benchmark and the hard cells):
# - the command range to 0-0.3 m/s (the first stage: 0-0.2 m/s, 6.1x the analytic gait; 8x needs about
#   0.23 m/s on every cell); the clock reaches 2.75 Hz at the top command (1.25 Hz + 5 Hz per m/s);
# - the cross slope to +-10 deg (the first stage fell in 3 of 8 episodes on cross +5/+10 deg, trained
#   to +-5) and the slope to +-15 deg (the grid's extremes);
# - every randomisation term in half of the episodes (was 30 %): the first stage fell in 19 of 40
#   randomised episodes, most of them from the motor-strength draw alone (3 of 8 with only that term on);
#   pushes up to 1.0 N s (the default range's 0.4, the hard cells' 1.55-1.7);
# - a lower learning rate (1.5e-4, was 3e-4: the first stage ended with a clip fraction of 0.59).
# The PPO step count, optimizer and RNGs start anew; the policy weights and the observation statistics
# come from models/dynamic_base/seed0 (init_from). The command range is not the env's default (0-0.2 m/s), so its
# model needs command_speed_range=(0, 0.3) on gym.make.
#   biped-slope train --config configs/ppo_loco_wide.yaml --run-name loco_wide_s0
env_id: BipedSlopeLoco-v0
env_kwargs:
  randomization:                   # every term at its default range, pushes to 1.0 N s
    friction: [0.5, 1.2]
    mass_scale: [0.85, 1.15]
    com_offset: 0.01
    motor_strength: [0.8, 1.1]
    joint_damping_scale: [0.7, 1.3]
    load_cell_noise: 0.3
    load_cell_bias: 0.3
    load_cell_lowpass_hz: 5.0
    encoder_noise: 0.001
    action_latency: [0, 2]
    obs_delay: [0, 1]
    push_impulse: [0.0, 1.0]
  randomization_share: 0.5
  housing_temp_range_c: [25.0, 60.0]
  command_speed_range: [0.0, 0.3]  # [m/s] standing to about 10x the analytic gait
  # interface (the env's defaults):
  action_scale: 0.25
  servo_kp: 1.5
  servo_kd: 0.0
  pd_rate: physics
  observe_slope: true              # critic only
  observe_randomization: true      # critic only
  observe_temperature: true        # critic only
max_episode_steps: 2000          # 20 s episodes
init_from: models/dynamic_base/seed0
policy: MlpPolicy
policy_kwargs:
  net_arch: {pi: [64, 64], vf: [128, 128]}
  activation_fn: tanh
  log_std_init: -1.0               # replaced by the saved model's log-std
  ortho_init: true
  critic_only: [slope, randomization, temperature]
zero_init_actor: false
hyperparameters:
  learning_rate: !!float 1.5e-4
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
n_envs: 8
vec_env: threaded
n_timesteps: !!float 2e6
seed: 0
checkpoint_freq: 200000
success_speed: 0.01
curriculum:
  enabled: true
  mode: per_env
  levels: 5
  slope_start_deg: 10.0
  slope_max_deg: 15.0
  cross_start_deg: 5.0
  cross_max_deg: 10.0
  command_min_mps: 0.0
  command_start_mps: 0.2
  command_max_mps: 0.3
  promote_ratio: 0.8
  demote_ratio: 0.5
  random_share: 0.2
