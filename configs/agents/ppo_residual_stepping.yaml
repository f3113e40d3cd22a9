# Residual PPO on the PR-MPC + DBFC stepping policy (torque mode):
# applied = stepping-policy torque + 0.1 · τ_max · clip(residual, ±1), the base action observed.
# The push curriculum starts below the base's maxima (40-55 N·s, 8 directions) and climbs past them.
algo: PPO
env:
  id: HumanoidPush/Stand-v0
  kwargs:
    model: thesis72
    push: {impulse_range: [30.0, 50.0], first_time: 1.0, interval_range: [3.0, 4.0]}
    episode_length_s: 6.0
residual: {base_policy: "hpe_baselines.stepping.policy:prmpc_dbfc", scale: 0.1, clip: 1.0, base_in_obs: true}
curriculum: {impulse_start: [25.0, 40.0], impulse_end: [35.0, 55.0], fraction: 0.7, every: 10000}
n_envs: 2
vec_env: subproc
seed: 0
total_timesteps: 300000
hyperparameters: {learning_rate: 0.0003, n_steps: 2048, batch_size: 256, gamma: 0.99}
policy_kwargs: {net_arch: [128, 128], log_std_init: -2.0}
eval: {freq: 50000, n_episodes: 3}
checkpoint_freq: 100000
