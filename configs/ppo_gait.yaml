# PPO that reshapes the paper's CoP-feedback walking gait (BipedSlopeGait-v0, PMTG style): each step
# the policy sets the gait's clock rate, step angle, fore-aft and lateral CoP references and clearance
# (WalkingGait.modulate), and adds a torque residual (residual_scale 0.12: half the peak torque at
# stall, as configs/ppo_residual.yaml).
# The actor's last layer starts at zero, so training starts from the analytic gait exactly. The slope
# curriculum widens the slopes from +-5 to +-15 degrees and the cross slopes from 0 to +-10 degrees as
# the training success rate rises. The control cost is 5x BipedSlope-v0's default, on the drives'
# thermal limits (copper losses go as the torque squared).
# Chosen by measurement over configs/ppo_gait_ramps.yaml (full residual authority, trained on ramps):
# that one walked 1.6-1.9x the analytic gait's speed but fell in 6-16 of 21 validation episodes per
# seed (models/fast/README.md). The shipped model (its README has the command and wall time):
#   biped-slope train --config configs/ppo_gait.yaml --export models/fast
env_id: BipedSlopeGait-v0
env_kwargs:
  residual_scale: 0.12             # half the peak torque at stall (0.5 tau_peak / G, 24 V drive)
  rate_max: 2.5
  ctrl_cost_weight: 0.05
max_episode_steps: 2000          # 20 s episodes
policy: MlpPolicy
policy_kwargs:
  net_arch: {pi: [64, 64], vf: [64, 64]}
  activation_fn: tanh
  log_std_init: -2.0             # std 0.135 of each normalised action
  ortho_init: true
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
normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0, clip_reward: 10.0}
n_envs: 8
vec_env: threaded
n_timesteps: !!float 1.5e6       # 23 min wall per seed with three seeds side by side on the 2-core machine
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
