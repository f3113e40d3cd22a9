# Task-space residual PPO on the standing DBFC-VMC ankle policy (as ppo_residual_ankle_task.yaml: 50 Hz agent on the
# 400 Hz base, an offset to C̈_des,xy and Ḣ_des, penalty 0.5), with training pushes equally hard in every direction:
# push.direction_scale multiplies the drawn impulse by the base's per-direction maximum over its forward one (ankle
# policy, thesis72, seeds 0 1 2 — training seeds, never the evaluation's: 20.00 24.38 34.06 30.94 23.75 30.94 34.38
# 22.81 N·s at 0°, 45°, ..., 315°), so the impulse range and curriculum read as forward-equivalent N·s: [10, 22] ->
# [16, 28] is 0.5-1.1 -> 0.8-1.4 times the base's maximum in every direction. With uniform pushes of 20-42 N·s
# (ppo_residual_ankle_task) most forward pushes were beyond any recovery and most sideways ones within the base's.
# rate_penalty 2.0 (2 · mean((r - r_prev)²) per agent step) is what the README's row was trained with; measured after
# the run, it did not make the deployed residual smoother (rms change per agent step 0.07-0.13 of full scale after an
# 18 N·s forward push, 0.08-0.09 without; 50.0 gave 0.09-0.17), likely because the exploration noise pays it.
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
