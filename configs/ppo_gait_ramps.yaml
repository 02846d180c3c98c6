# PPO that reshapes the paper's CoP-feedback walking gait (BipedSlopeGait-v0, PMTG style): each step
# the policy sets the gait's clock rate, step angle, fore-aft and lateral CoP references and clearance
# (WalkingGait.modulate), and adds a torque residual with the full authority of the drives
# (residual_scale 0.24, the peak torque at stall). The actor's last layer starts at zero, so training
# starts from the analytic gait exactly. Trained on ramps (segments of 0.3-1.0 m whose gradient changes along the walk): the
# curriculum widens the gradients from +-5 to +-15 degrees and the cross slope from 0 to +-10 degrees.
# The control cost is 5x BipedSlope-v0's default, on the drives' thermal limits (copper losses go as
# the torque squared). A variant tried and not shipped (configs/ppo_gait.yaml is the shipped one; the
# measurements that decided are in models/fast/README.md). Three seeds were trained to 1.5 M steps,
# then resumed to 3.6 M with `--resume RUN n_timesteps=3600000` (56 min wall each, side by side):
#   biped-slope train --config configs/ppo_gait_ramps.yaml
env_id: BipedSlopeGait-v0
env_kwargs:
  residual_scale: 0.24             # the peak torque at stall (tau_peak / G, 24 V drive)
  rate_max: 2.5
  terrain: ramps
  ramp_length_m: [0.3, 1.0]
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
n_timesteps: !!float 3.6e6        # <= 60 min wall on the 2-core machine with three seeds side by side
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
