# PPO hyperparameters for rl-baselines3-zoo, in the zoo's own format: the same hyperparameters,
# normalisation, env kwargs, zero-initialised actor and slope curriculum as configs/ppo_residual.yaml
# (BipedSlopeResidual-v0) and configs/ppo_scratch.yaml (BipedSlope-v0); tests/test_zoo.py checks that
# the two stay equal.
#
#   python -m rl_zoo3.train --algo ppo --env BipedSlopeResidual-v0 --gym-packages biped_slope_env \
#       --conf-file configs/rl_zoo3/ppo.yml --num-threads 1
#
# What does not carry over from `biped-slope train`:
# - the run folder's atomic checkpoints with resume of step count, RNG state and curriculum level (the
#   zoo has --save-freq checkpoints and -i to continue from a model, with the curriculum restarting);
# - vec_env: threaded (the zoo runs DummyVecEnv, or SubprocVecEnv with --vec-env subproc);
# - torch_threads: 1 is the zoo's --num-threads 1;
# - the export to a model folder (meta.json): evaluate the zoo's logs/ppo/<env>_<n>/ with the zoo's
#   enjoy, or copy its <env>.zip and <env>/vecnormalize.pkl into a folder with a meta.json.
# The zoo adds gamma to VecNormalize's arguments, as biped-slope train does.

BipedSlopeResidual-v0:
  n_envs: 8
  n_timesteps: !!float 1e6
  policy: biped_slope_env.training.zoo.ZeroInitActorPolicy   # MlpPolicy, actor output layer at zero
  policy_kwargs: "dict(net_arch=dict(pi=[64, 64], vf=[64, 64]), activation_fn=nn.Tanh, log_std_init=-2.0, ortho_init=True)"
  env_kwargs:
    base_policy: cop
    residual_scale: 0.12             # half the peak torque at stall (0.5 tau_peak / G, 24 V drive)
  normalize: "{'norm_obs': True, 'norm_reward': True, 'clip_obs': 10.0, 'clip_reward': 10.0}"
  env_wrapper:
    - biped_slope_env.wrappers.curriculum.SlopeCurriculum:
        slope_range_deg: [-5.0, 5.0]
        cross_slope_range_deg: [0.0, 0.0]
  callback:
    - biped_slope_env.training.zoo.CurriculumCallback:
        success_speed: 0.01
        slope_start_deg: 5.0
        slope_max_deg: 15.0
        cross_start_deg: 0.0
        cross_max_deg: 10.0
        levels: 4
        success_threshold: 0.7
        window: 40
  learning_rate: !!float 3e-4
  n_steps: 512
  batch_size: 256
  n_epochs: 10
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5

BipedSlope-v0:
  n_envs: 8
  n_timesteps: !!float 1e6
  policy: MlpPolicy
  policy_kwargs: "dict(net_arch=dict(pi=[64, 64], vf=[64, 64]), activation_fn=nn.Tanh, log_std_init=-0.5, ortho_init=True)"
  env_kwargs: {}
  normalize: "{'norm_obs': True, 'norm_reward': True, 'clip_obs': 10.0, 'clip_reward': 10.0}"
  env_wrapper:
    - biped_slope_env.wrappers.curriculum.SlopeCurriculum:
        slope_range_deg: [-5.0, 5.0]
        cross_slope_range_deg: [0.0, 0.0]
  callback:
    - biped_slope_env.training.zoo.CurriculumCallback:
        success_speed: 0.01
        slope_start_deg: 5.0
        slope_max_deg: 15.0
        cross_start_deg: 0.0
        cross_max_deg: 10.0
        levels: 4
        success_threshold: 0.7
        window: 40
  learning_rate: !!float 3e-4
  n_steps: 512
  batch_size: 256
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
