# configs/ppo_loco.yaml (read its header: the task, the servo, the reward, the curriculum, PPO) with three
# changes, from the two runs before it:
# 1. the current-limit cost at 0.3 (configs/ppo_loco_limit.yaml had 1.0: 30 of 40 randomised episodes
#    succeeded against models/dynamic's 21, but it fell on +10/+15 deg, where the climb needs the peak);
# 2. the curriculum's slope to +-15 deg and 3. its cross slope to +-10 deg: the grid's extremes, where
#    models/dynamic (trained to +-10 and +-5) falls in 7 of 63 benchmark episodes (all at cross +10).
# The command range, randomisation share, network, PPO and budget are configs/ppo_loco.yaml's.
# Result (seed 0, 3.0 M steps, 3,704 s): the envs' mean curriculum level reached 7.5 of 9 (the levels couple
# slope, cross slope and command), and the model falls in the launch at 0.2 m/s on every slope: 56 of 63
# grid falls, 10 of 160 hard cells; not shipped (docs/results/dynamic/limit_wide/README.md).
#   biped-slope train --config configs/ppo_loco_limit_wide.yaml --run-name loco_limit_wide_s0
env_id: BipedSlopeLoco-v0
env_kwargs:
  randomization: default           # every term, in 30 % of the episodes (the rest nominal)
  randomization_share: 0.3
  housing_temp_range_c: [25.0, 60.0]
  current_limit_weight: 0.3        # change 1 (LocoWorld's default: 0; configs/ppo_loco_limit.yaml: 1.0)
  # interface (the env's defaults):
  action_scale: 0.25               # [rad] the field's 0.25-0.5; the probe's 0.25 walked
  servo_kp: 1.5                    # [1/rad] 1.5 G per rad (28 N m/rad on the hips at 24 V)
  servo_kd: 0.0                    # the drives' back-EMF (b = 2.06 N m s/rad on the hips) damps
  pd_rate: physics                 # 16 % slower per step than once per control step (measured)
  command_speed_range: [0.0, 0.2]  # [m/s] standing to about 6x the analytic gait (the curriculum draws)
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
n_timesteps: !!float 3e6
seed: 0
checkpoint_freq: 200000
success_speed: 0.01              # [m/s] a training episode succeeds with no fall and >= 0.2 m in 20 s
curriculum:
  enabled: true
  mode: per_env
  levels: 10
  slope_start_deg: 5.0
  slope_max_deg: 15.0            # change 2 (configs/ppo_loco.yaml: 10)
  cross_start_deg: 0.0
  cross_max_deg: 10.0            # change 3 (configs/ppo_loco.yaml: 5)
  command_min_mps: 0.0
  command_start_mps: 0.1
  command_max_mps: 0.2
  promote_ratio: 0.8
  demote_ratio: 0.5
  random_share: 0.2
