# ppo_residual_ankle_task_sym with a 10x residual penalty (5.0 · mean(r²) per env step): the task residuals trained with
# 0.5 all held a forward C̈_x offset of 0.10-0.25 m/s² at rest, which 0.5 prices at ~0.002 per env step against a
# reward of ~1.4; with 5.0 the offset at rest is 0.05 m/s² (traced, seed 100) and the residual gains in 7 of 8
# directions, the eighth within the bisection's resolution (README, footnote 8).
algo: PPO
env:
  id: HumanoidPush/Stand-v0
  kwargs:
    model: thesis72
    push: {impulse_range: [16.0, 28.0], direction_scale: [1.0, 1.22, 1.70, 1.55, 1.19, 1.55, 1.72, 1.14],
           first_time: 1.0, interval_range: [2.5, 3.5]}
    episode_length_s: 8.0
residual: {base_policy: "hpe_baselines.wbc.standing:ankle", space: task, clip: 1.0, base_in_obs: true, period: 8,
           penalty: 5.0, rate_penalty: 2.0}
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
