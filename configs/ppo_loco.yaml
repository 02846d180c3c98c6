# PPO on the clock-driven locomotion task (BipedSlopeLoco-v0), the field's recipe (legged_gym, MuJoCo
# Playground's joystick tasks, Siekmann et al. 2021) on this robot: the policy sets joint targets
# q* = q_stand + 0.25 a [rad] around the standing pose, a servo u = clip(1.5 (q* - q), +-1) runs at the
# physics rate (1 kHz) into the RE25 drive model (envelope, current limit and heat unchanged; no K_d: the
# back-EMF damps), and a gait clock whose frequency rises with the command (1.25 Hz + 5 Hz per m/s:
# 2.25 Hz at the top command) says which foot swings.
# Reward (the env's defaults, LocoWorld): speed tracking exp(-(v - v_cmd)^2 / (0.4 v_cmd)^2) on the
# progress speed low-passed over 0.1 s (the width relative to the command, so every command is tracked to
# the same relative error; the probe's sigmas were (0.4 v_cmd)^2 at 7.5, 15 and 25 cm/s), + 0.5 alive,
# - 0.5 x the load share of the foot the clock swings, - 0.02 |a_t - a_{t-1}|^2, - (1 - cos psi) of the
# heading error psi (without it the first run walked a slow curve, 25-54 deg off in 20 s, and fell on
# the slopes where it turned across them), - 0.1 x the squared torque over each drive's continuous
# rating (the probe, without it, reached 84-96 C over 10 minutes; the windings' limit is 125 C), and
# - 20 on a fall. No progress term and no control cost. The speed tracked ramps from 0 to the command
# over the first second (the first run, without the ramp, fell in 21 of 40 randomised episodes, 15 of
# them in the first 2 s, launching from standing at once to the full speed).
# Every env_kwargs value below the line "interface" is the env's default (a test checks it), so the
# shipped model runs in a plain gym.make("BipedSlopeLoco-v0").
# Training world: 30 % of the episodes under every randomisation term (pushes, latency, masses, motor
# strength, friction, sensor noise), the rest nominal; motors starting warm (25-60 C). Each env climbs its
# own curriculum over slope (+-5 -> +-10 deg), cross slope (0 -> +-5 deg) and command (0-0.1 -> 0-0.2
# m/s): promoted when it walks 80 % of the commanded distance without a fall, demoted when it falls or
# walks under half (nominal episodes only); a fifth of the episodes go to a random level. The critic
# alone sees the slope, the randomisation draw and the winding temperatures.
# PPO as the probe that walked 5x the analytic gait in 2 M steps: 8 envs x 512 steps, batch 256,
# 10 epochs, gamma 0.99, lr 3e-4, 64x64 tanh actor (std e^-1 = 0.37 of each action, about 0.09 rad),
# a wider critic for its privileged inputs; the actor's last layer zeroed so the first policy holds the
# standing pose.
#   biped-slope train --config configs/ppo_loco.yaml --export models/dynamic
env_id: BipedSlopeLoco-v0
env_kwargs:
  randomization: default           # every term, in 30 % of the episodes (the rest nominal)
  randomization_share: 0.3
  housing_temp_range_c: [25.0, 60.0]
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
  slope_max_deg: 10.0
  cross_start_deg: 0.0
  cross_max_deg: 5.0
  command_min_mps: 0.0
  command_start_mps: 0.1
  command_max_mps: 0.2
  promote_ratio: 0.8
  demote_ratio: 0.5
  random_share: 0.2
