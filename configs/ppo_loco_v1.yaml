# PPO on BipedSlopeLoco-v1: configs/ppo_loco.yaml's recipe, ranges and budget (read its header for the
# task, the servo, the reward and the curriculum) on the v1 observation, trained from scratch. What
# differs is what the actor sees: the last action (v0's observation has the one before it) and a history
# of 3 frames of encoder angles, rates and actions, so that it can tell how its drives answer its
# commands. models/dynamic (v0) falls under the motor-strength term (a drive 20 % weaker fells it in
# under 2 s, docs/results/dynamic/finetune/) and sees no history.
# Result (seed 0, 3.0 M steps, 2,689 s): worse than models/dynamic on every protocol measured, not
# shipped (docs/results/dynamic/v1/README.md; the model is docs/results/dynamic/v1/model/).
#   biped-slope train --config configs/ppo_loco_v1.yaml --run-name loco_v1_s0
env_id: BipedSlopeLoco-v1
env_kwargs:
  randomization: default           # every term, in 30 % of the episodes (the rest nominal)
  randomization_share: 0.3
  housing_temp_range_c: [25.0, 60.0]
  # interface (the id's defaults):
  action_scale: 0.25
  servo_kp: 1.5
  servo_kd: 0.0
  pd_rate: physics
  command_speed_range: [0.0, 0.2]  # [m/s]
  previous_action_delay: 1         # v1's: the last action
  history_steps: 3                 # v1's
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
