# ppo_residual_ankle_task_dir with a left-right mirror-equivariant policy (symmetric: true, hpe_agents.symmetry): the
# humanoid and its physics are mirror symmetric to rounding, the unconstrained policies of ppo_residual_ankle_task_dir
# were not (e.g. +11 % at 90°, -10 % at 270°, one run). Everything else as that config, so the row isolates symmetry.
algo: PPO
env:
  id: HumanoidPush/Stand-v0
  kwargs:
    model: thesis72
    push: {impulse_range: [16.0, 28.0], direction_scale: [1.0, 1.22, 1.70, 1.55, 1.19, 1.55, 1.72, 1.14],
           first_time: 1.0, interval_range: [2.5, 3.5]}
    episode_length_s: 8.0
residual: {base_policy: "hpe_baselines.wbc.standing:ankle", space: task, clip: 1.0, base_in_obs: true, period: 8,
           penalty: 0.5, rate_penalty: 2.0}
curriculum: {impulse_start: [10.0, 22.0], impulse_end: [16.0, 28.0], fraction: 0.7, every: 5000}
n_envs: 2
vec_env: subproc
seed: 0
total_timesteps: 150000
hyperparameters: {learning_rate: 0.0003, n_steps: 1024, batch_size: 256, n_epochs: 10, gamma: 0.99, gae_lambda: 0.95}
policy_kwargs: {net_arch: [256, 256], log_std_init: -1.5}
eval: {freq: 25000, n_episodes: 3}
checkpoint_freq: 25000
symmetric: true
