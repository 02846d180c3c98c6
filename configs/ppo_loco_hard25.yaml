# configs/ppo_loco_clock25.yaml aimed at three hard cells at once (docs/results/dynamic/hard25/):
# - the mass cell scales every body by 1.75x together; wide25 drew each body's factor alone (mean 1.33x), so
#   a robot 1.6x heavier all over was rare. Here one factor for all five bodies (mass_scale_common), 0.85-1.85x;
#   the load cells' sum shows the policy its weight.
# - forward pushes fell every learned gait from 0.6-0.9 N s (the cell: 1.55 N s): fore-aft pushes to 1.8 N s.
# - the friction cell (0.236 on +10 deg): friction down to 0.22 (0.5 by default).
# - a wider clock (clock_modulation 0.7: the rate 0.3-1.7x the command's), so that a heavy or slipping robot
#   can step slower than the command's cadence.
# Starts from models/dynamic (the clock's entry at a zero mean, training.ppo.widened_actor).
#   biped-slope train --config configs/ppo_loco_hard25.yaml --run-name loco_hard25_s1
env_id: BipedSlopeLoco-v2
env_kwargs:
  randomization:                    # every term at its default range (sim.randomization.DEFAULT_RANGES) but
    friction: [0.22, 1.2]           # the change: (0.5, 1.2) by default
    mass_scale: [0.85, 1.85]        # the change: (0.85, 1.15) by default, and ...
    mass_scale_common: true         # ... one factor for every body
    com_offset: 0.01
    motor_strength: [0.8, 1.1]
    joint_damping_scale: [0.7, 1.3]
    load_cell_noise: 0.3
    load_cell_bias: 0.3
    load_cell_lowpass_hz: 5.0
    encoder_noise: 0.001
    action_latency: [0, 2]
    obs_delay: [0, 1]
    push_impulse: [0.0, 1.8]        # the change: (0.0, 0.4) N s by default,
    push_direction: fore_aft        # ... and any heading in the slope plane
  randomization_share: 0.5          # 0.3 by default
  housing_temp_range_c: [25.0, 60.0]
  # interface (the env's defaults):
  action_scale: 0.25               # [rad] the field's 0.25-0.5; the probe's 0.25 walked
  servo_kp: 1.5                    # [1/rad] 1.5 G per rad (28 N m/rad on the hips at 24 V)
  servo_kd: 0.0                    # the drives' back-EMF (b = 2.06 N m s/rad on the hips) damps
  pd_rate: physics                 # 16 % slower per step than once per control step (measured)
  command_speed_range: [0.0, 0.25] # [m/s] standing to about 8x the analytic gait (as ppo_loco_cross25)
  climb_power_w: 1.5               # [W] the tracked speed's cap on a climb (the env's text)
  command_governor_w: 1.5          # [W] the command (observed, clocked) capped on a climb
  clock_modulation: 0.7            # the change: the clock's rate 1 + 0.7 a, a the action's 7th entry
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
normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0, clip_reward: 10.0}
n_envs: 8
vec_env: threaded
n_timesteps: !!float 2.0e6
seed: 1
checkpoint_freq: 200000
success_speed: 0.01              # [m/s] a training episode succeeds with no fall and >= 0.2 m in 20 s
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
  command_max_mps: 0.25
  promote_ratio: 0.8
  demote_ratio: 0.5
  random_share: 0.2
