# ppo_residual_ankle_task_sym_p5 with the residual penalty gated by the capture point (residual.penalty_gate, m):
# each env step's 5.0 · mean(r²) is weighted by exp(-(|ξ - c| / 0.05 m)²), c the soles' midpoint. The p5 runs
# gained off the sagittal axis and nothing forward and backward, where the ankle base is weakest and a gain needs the
# hip strategy's large Ḣ (the weighted-ID hip policy recovers 17 % more forward): the flat penalty priced the offset at
# rest (which cost the earlier runs up to 12.5 % forward) and the large residual after a push alike. Gated, the offset
# at rest still costs ~0.9 of the full price and the answer to a push that has moved ξ 0.1 m from the feet's centre
# 2 % of it (README, RL agents).
algo: PPO
env:
  id: HumanoidPush/Stand-v0
  kwargs:
    model: thesis72
    push: {impulse_range: [16.0, 28.0], direction_scale: [1.0, 1.22, 1.70, 1.55, 1.19, 1.55, 1.72, 1.14],
           first_time: 1.0, interval_range: [2.5, 3.5]}
    episode_length_s: 8.0
residual: {base_policy: "hpe_baselines.wbc.standing:ankle", space: task, clip: 1.0, base_in_obs: true, period: 8,
           penalty: 5.0, rate_penalty: 2.0, penalty_gate: 0.05}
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
