env_id: BipedSlopeGait-v0
env_kwargs: {residual_scale: 0.12, rate_max: 2.5, ctrl_cost_weight: 0.05}
max_episode_steps: 2000
policy: MlpPolicy
policy_kwargs:
  net_arch:
    pi: [64, 64]
    vf: [64, 64]
  activation_fn: tanh
  log_std_init: -2.0
  ortho_init: true
zero_init_actor: true
hyperparameters: {learning_rate: 0.0003, n_steps: 512, batch_size: 256, n_epochs: 10,
  gamma: 0.995, gae_lambda: 0.95, clip_range: 0.2, normalize_advantage: true, ent_coef: 0.0,
  vf_coef: 0.5, max_grad_norm: 0.5, target_kl: null}
normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0, clip_reward: 10.0}
n_envs: 8
vec_env: threaded
n_timesteps: 1500000
seed: 2
checkpoint_freq: 100000
keep_checkpoints: 3
device: cpu
torch_threads: 1
progress_bar: false
success_speed: 0.01
curriculum: {enabled: true, slope_start_deg: 5.0, slope_max_deg: 15.0, cross_start_deg: 0.0,
  cross_max_deg: 10.0, levels: 4, success_threshold: 0.7, window: 40}
