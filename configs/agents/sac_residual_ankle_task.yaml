# SAC task-space residual on the standing DBFC-VMC ankle policy: ppo_residual_ankle_task_sym_p5's env, pushes,
# curriculum and residual (50 Hz on the 400 Hz base, penalty 5.0, rate penalty 2.0), off-policy. SAC's automatic
# entropy coefficient targets −dim(A) = −5 nats, a pre-squash std of about 0.09 of full scale per component, near
# the PPO runs' exp(−1.5) = 0.22. The residual starts at its base and learns from the base's behaviour
# (hpe_agents.sac; residual policy learning, Silver et al. 2018): `zero_init` starts the actor's mean at exactly 0
# and its log-std head flat at log_std_init (SB3 reads log_std_init for SAC only with gSDE: without it the head
# starts at random weights, a pre-squash std of about 1, residuals at full scale from the first step); `warmup:
# policy` fills the first 5,000 agent steps of the buffer with those rollouts (the base plus noise) instead of
# SB3's uniform actions (full-scale 2 m/s² and 40 N·m offsets, which fell the robot); `critic_burn_in` keeps the
# actor and the entropy coefficient still for the first 5,000 gradient steps, so that the actor follows the
# gradient of a critic that has learnt the base's values, not of a random one.
# (Not mirror-symmetric: `symmetric` is implemented for PPO's MlpPolicy only.)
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
hyperparameters: {learning_rate: 0.0003, buffer_size: 100000, batch_size: 256, learning_starts: 5000, gamma: 0.99,
                  train_freq: 1, gradient_steps: 1, warmup: policy, critic_burn_in: 5000}
policy_kwargs: {net_arch: [256, 256], log_std_init: -3.0}
eval: {freq: 25000, n_episodes: 3}
checkpoint_freq: 25000
zero_init: true
