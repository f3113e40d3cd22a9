# Residual SAC in task space on the standing DBFC-VMC ankle policy: ppo_residual_ankle_task_sym_p5's env, pushes,
# curriculum and residual (C̈_xy, Ḣ offsets at 50 Hz, penalty 5.0, rate penalty 2.0), off-policy. SAC's max-entropy
# exploration starts at full scale (a tanh-squashed Gaussian with std ~1, and uniform actions during
# learning_starts), which knocked the earlier joint-torque SAC residuals over; here the residual penalty
# (5.0 · mean(r²) per env step, ~13 per agent step at uniform actions) and a temperature starting at 0.05 instead
# of SB3's 1.0 shrink it fast, to about std 0.09 of full scale at the automatic target entropy (−5).
# Not mirror symmetric (MirrorPolicy is PPO's).
algo: SAC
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
total_timesteps: 100000
normalize: {observations: true, rewards: false, clip_obs: 10.0}
hyperparameters: {learning_rate: 0.0003, buffer_size: 100000, batch_size: 256, learning_starts: 1000, gamma: 0.99,
                  train_freq: 1, gradient_steps: 1, ent_coef: "auto_0.05"}
policy_kwargs: {net_arch: [256, 256]}
eval: {freq: 25000, n_episodes: 3}
checkpoint_freq: 25000
