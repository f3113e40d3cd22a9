# Task-space residual PPO on the PR-MPC + DBFC stepping policy, mirror-symmetric (as ppo_residual_ankle_task_sym:
# a 50 Hz agent on the 400 Hz base, an offset to C̈_des,xy and Ḣ_des through the base's task_residual seam, which the
# stepping policy's DBFC applies in double and single support; penalty 0.5; symmetric: true). Pushes from the base's
# maxima upward: its maxima on the training seeds 0 1 2 are 41.9-48.1 N·s in seven directions and 59.4 backward (the
# README's stepping table), so the curriculum climbs from [25, 45] to [35, 60] N·s without a direction scale.
algo: PPO
env:
  id: HumanoidPush/Stand-v0
  kwargs:
    model: thesis72
    push: {impulse_range: [35.0, 60.0], first_time: 1.0, interval_range: [3.0, 4.0]}
    episode_length_s: 8.0
residual: {base_policy: "hpe_baselines.stepping.policy:prmpc_dbfc", space: task, clip: 1.0, base_in_obs: true,
           period: 8, penalty: 0.5}
curriculum: {impulse_start: [25.0, 45.0], impulse_end: [35.0, 60.0], fraction: 0.7, every: 5000}
n_envs: 2
vec_env: subproc
seed: 0
total_timesteps: 150000
hyperparameters: {learning_rate: 0.0003, n_steps: 1024, batch_size: 256, n_epochs: 10, gamma: 0.99, gae_lambda: 0.95}
policy_kwargs: {net_arch: [256, 256], log_std_init: -1.5}
eval: {freq: 25000, n_episodes: 3}
checkpoint_freq: 25000
symmetric: true
