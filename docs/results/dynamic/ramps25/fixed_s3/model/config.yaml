env_id: BipedSlopeLoco-v2
env_kwargs:
  randomization: default
  randomization_share: 0.3
  housing_temp_range_c: [25.0, 60.0]
  action_scale: 0.25
  servo_kp: 1.5
  servo_kd: 0.0
  pd_rate: physics
  command_speed_range: [0.0, 0.25]
  climb_power_w: 1.5
  command_governor_w: 1.5
  descent_governor_w: 2.65
  terrain: ramps
  ramp_length_m: [0.3, 1.0]
  observe_slope: true
  observe_randomization: true
  observe_temperature: true
max_episode_steps: 2000
policy: MlpPolicy
policy_kwargs:
  net_arch:
    pi: [64, 64]
    vf: [128, 128]
  activation_fn: tanh
  log_std_init: -1.0
  ortho_init: true
  critic_only: [slope, randomization, temperature]
zero_init_actor: false
hyperparameters: {learning_rate: 0.00015, n_steps: 512, batch_size: 256, n_epochs: 10,
  gamma: 0.99, gae_lambda: 0.95, clip_range: 0.2, normalize_advantage: true, ent_coef: 0.0,
  vf_coef: 0.5, max_grad_norm: 0.5, target_kl: 0.02}
normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0, clip_reward: 10.0}
n_envs: 8
vec_env: threaded
n_timesteps: 1000000
seed: 3
checkpoint_freq: 200000
keep_checkpoints: 3
device: cpu
torch_threads: 1
progress_bar: false
success_speed: 0.01
curriculum: {enabled: true, mode: per_env, slope_start_deg: 10.0, slope_max_deg: 25.0,
  cross_start_deg: 5.0, cross_max_deg: 10.0, levels: 5, success_threshold: 0.8, window: 40,
  command_min_mps: 0.0, command_start_mps: 0.2, command_max_mps: 0.25, promote_ratio: 0.8,
  demote_ratio: 0.5, random_share: 0.2}
init_from: models/dynamic
