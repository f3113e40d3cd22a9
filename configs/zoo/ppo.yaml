# RL Baselines3 Zoo hyperparameters for this project's ids (rl-zoo3 reads them with -conf):
#   python -m rl_zoo3.train --algo ppo --env HumanoidPush/LIPM-v0 --gym-packages humanoid_push_envs \
#       -conf "$(hpe-agents zoo-conf ppo)" --env-kwargs action_mode:"'target'" -f runs/zoo
# The same settings as configs/agents/ppo_lipm.yaml and ppo_stand_pd.yaml (hpe-agents train).
HumanoidPush/LIPM-v0:
  normalize: true
  n_envs: 2
  policy: 'MlpPolicy'
  n_timesteps: !!float 4e5
  learning_rate: !!float 3e-4
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
  policy_kwargs: "dict(net_arch=[64, 64])"
HumanoidPush/Stand-v0:
  normalize: true
  n_envs: 2
  policy: 'MlpPolicy'
  n_timesteps: !!float 2e5
  learning_rate: !!float 3e-4
  n_steps: 2048
  batch_size: 256
  policy_kwargs: "dict(net_arch=[128, 128], log_std_init=-1.5)"
