# configs/ppo_loco_ramps25.yaml (models/dynamic fine-tuned on ramps to +-25 deg, the command governed on descents;
# read its header) with one change: the curriculum starts on gentle ramps, +-2.5 deg, and climbs to +-25 over 8
# levels (ramps25: +-10 to +-25 over 5). On ramps25's first level models/dynamic's fine-tunes fell in 47-55 % of
# their training episodes after 1 M steps, and their levels stayed near the first (docs/results/dynamic/ramps25/).
#   biped-slope train --config configs/ppo_loco_ramps25_gentle.yaml seed=K --run-name loco_ramps25_gentle_sK \
#     --export docs/results/dynamic/ramps25/gentle_sK/model        (K = 1, 2, 3)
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
  command_speed_range: [0.0, 0.25] # [m/s] standing to about 8x the analytic gait (as ppo_loco_cross25)
  climb_power_w: 1.5               # [W] the tracked speed's cap on a climb (the env's text)
  command_governor_w: 1.5          # [W] the command (observed, clocked) capped alike
  descent_governor_w: 2.65         # [W] the change: the command capped alike on a descent
  terrain: ramps                   # the change: chains of segments (the curriculum's slope range each)
  ramp_length_m: [0.3, 1.0]        # [m] each segment's length (the env's default)
  observe_slope: true              # critic only
  observe_randomization: true      # critic only
  observe_temperature: true        # critic only
max_episode_steps: 2000          # 20 s episodes
policy: MlpPolicy
policy_kwargs:
  net_arch: {pi: [64, 64], vf: [128, 128]}
  activation_fn: tanh
  log_std_init: -1.0
  ortho_init: true
  critic_only: [slope, randomization, temperature]
init_from: models/dynamic
zero_init_actor: false
hyperparameters:
  learning_rate: !!float 1.5e-4
  n_steps: 512                   # per env: 8 x 512 = 4096 steps per rollout
  batch_size: 256
  n_epochs: 10
  gamma: 0.99                    # a 1-s horizon: about two gait cycles
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  target_kl: 0.02                # the change: stop an update's epochs once the KL passes 0.03
normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0, clip_reward: 10.0}
n_envs: 8
vec_env: threaded
n_timesteps: !!float 1e6
seed: 1
checkpoint_freq: 200000
success_speed: 0.01              # [m/s] a training episode succeeds with no fall and >= 0.2 m in 20 s
curriculum:
  enabled: true
  mode: per_env
  levels: 8                      # the change (5 in ramps25)
  slope_start_deg: 2.5            # the change (10 in ramps25): 2.5, 5.7, ... 25 deg
  slope_max_deg: 25.0             # as ramps25
  cross_start_deg: 5.0
  cross_max_deg: 10.0
  command_min_mps: 0.0
  command_start_mps: 0.2
  command_max_mps: 0.25
  promote_ratio: 0.8
  demote_ratio: 0.5
  random_share: 0.2
