# PPO that reshapes the paper's CoP-feedback walking gait at a commanded speed (BipedSlopeGait-v0,
# PMTG style): each step the policy sets the gait's clock rate, step angle, fore-aft and lateral CoP
# references and clearance (WalkingGait.modulate, through a 4 Hz low-pass), and adds a torque residual
# (0.12 of the drive command: half the peak torque at stall; a quarter of that on the hip
# differential, so that step length comes from the step-angle modulation).
# The task is the field's velocity task (legged_gym, MuJoCo Playground): a commanded speed, observed,
# tracked by exp(-(v - v_cmd)^2 / sigma) on the speed low-passed over about a step (1 s), a progress
# term, a fall that costs 500 (about a 2-s horizon of reward), a cost on torque above each
# drive's continuous rating (the windings' thermal limit); 30 % of the episodes under every
# randomisation term (all of them randomised, the base gait alone falls in over half: the curriculum
# never left its first levels in a 400 k-step probe).
# Each env climbs its own curriculum over slope (+-5 -> +-15 deg), cross slope (0 -> +-10 deg) and
# command (0.02-0.035 -> 0.02-0.09 m/s): promoted when it walks 80 % of the commanded distance without
# a fall, demoted when it falls or walks under half (nominal episodes only); a fifth of the episodes
# go to a random level.
# The critic also sees the slope, the randomisation draw and the winding temperatures; the actor only
# the robot's sensors, the gait's phase and modulation, and the command.
# The shipped models (models/fast/README.md has the commands and wall times):
#   biped-slope train --config configs/ppo_gait.yaml --export models/fast
env_id: BipedSlopeGait-v0
env_kwargs:
  residual_scale: 0.12             # half the peak torque at stall (0.5 tau_peak / G, 24 V drive)
  hip_residual_scale: 0.03
  rate_max: 2.5
  modulation_filter_hz: 4.0        # 2 Hz let too little exploration through (no speed-up by 1 M steps)
  command_speed_range: [0.02, 0.09]  # the curriculum draws within it
  forward_reward_weight: 20.0      # a dense push to speed beside the tracking term (5: no speed-up)
  tracking_reward_weight: 2.0
  tracking_sigma: 0.002            # [(m/s)^2]: half the reward at 3.7 cm/s of error
  tracking_tau_s: 1.0
  termination_penalty: 500.0
  overload_cost_weight: 1.0
  ctrl_cost_weight: 0.05
  randomization: default           # every term, in 30 % of the episodes (the rest nominal)
  randomization_share: 0.3
  observe_slope: true              # critic only
  observe_randomization: true      # critic only
  observe_temperature: true        # critic only
  housing_temp_range_c: [25.0, 60.0]
max_episode_steps: 2000          # 20 s episodes
policy: MlpPolicy
policy_kwargs:
  net_arch: {pi: [64, 64], vf: [128, 128]}
  activation_fn: tanh
  log_std_init: -1.5             # std 0.22 of each normalised action (before the modulations' low-pass)
  ortho_init: true
  critic_only: [slope, randomization, temperature]
zero_init_actor: true
hyperparameters:
  learning_rate: !!float 3e-4
  n_steps: 512                   # per env: 8 x 512 = 4096 steps per rollout
  batch_size: 256
  n_epochs: 10
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0, clip_reward: 100.0}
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
  slope_max_deg: 15.0
  cross_start_deg: 0.0
  cross_max_deg: 10.0
  command_min_mps: 0.02
  command_start_mps: 0.035
  command_max_mps: 0.09
  promote_ratio: 0.8
  demote_ratio: 0.5
  random_share: 0.2
