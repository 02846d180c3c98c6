# configs/ppo_loco_steep25.yaml (models/dynamic fine-tuned 1 M steps more on slopes to +-25 deg; read its header)
# with three changes, for the hard cells' crest (up 25.3 deg, then down as steep) and the steep descents:
# - the floor is ramps (terrain: ramps): chains of planar segments 0.3-1.0 m long, each segment's gradient drawn
#   from the curriculum's slope range, so the policy meets crests and valleys (up to twice the range's top) and
#   not only planes. models/dynamic falls over the crest in 20 of 20 episodes, its hip structure 4.6-5.3 cm past
#   the crest while its ankles are still 2.8-3.9 cm before it (docs/results/dynamic/crest/);
# - the command governed on a descent too (descent_governor_w, 2.65 W: 0.25 m/s on -15 deg is not capped,
#   19.1 cm/s on -20 deg, 15.3 on -25 deg), which steep25's model needs there (8 of 8 on -25 deg with it, 0 of 8
#   without);
# - PPO's target_kl at 0.02 (docs/results/dynamic/kl25/: the same result in half the time).
#   biped-slope train --config configs/ppo_loco_ramps25.yaml seed=K --run-name loco_ramps25_sK \
#     --export docs/results/dynamic/ramps25/sK/model        (K = 1, 2, 3)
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
  levels: 5
  slope_start_deg: 10.0
  slope_max_deg: 25.0             # as steep25: 10, 13.75, ... 25 deg
  cross_start_deg: 5.0
  cross_max_deg: 10.0
  command_min_mps: 0.0
  command_start_mps: 0.2
  command_max_mps: 0.25
  promote_ratio: 0.8
  demote_ratio: 0.5
  random_share: 0.2
