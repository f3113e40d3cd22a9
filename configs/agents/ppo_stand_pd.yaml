# PPO on the MuJoCo standing task in pd mode, thesis72 robot: a fixed budget that fits a session.
algo: PPO
env:
  id: HumanoidPush/Stand-v0
  kwargs:
    model: thesis72
    action_mode: pd
    push: {impulse_range: [5.0, 25.0], first_time: 1.0, interval_range: [1.5, 2.5]}
    episode_length_s: 6.0
n_envs: 2
vec_env: subproc
seed: 0
total_timesteps: 200000
normalize: {observations: true, rewards: true, clip_obs: 10.0}
hyperparameters:
  learning_rate: 0.0003
  n_steps: 2048
  batch_size: 256
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
  clip_range: 0.2
policy_kwargs: {net_arch: [128, 128], log_std_init: -1.5}
eval: {freq: 50000, n_episodes: 3, seed: 10000}
checkpoint_freq: 100000
