# Residual PPO on the PR-MPC + DBFC stepping policy at 50 Hz (period 8, as ppo_residual_ankle_50hz.yaml):
# applied = stepping-policy torque + 0.1 · τ_max · clip(residual, ±1), the base action observed; the curriculum
# starts below the base's maxima (40-55 N·s over 8 directions) and climbs to them.
algo: PPO
env:
  id: HumanoidPush/Stand-v0
  kwargs:
    model: thesis72
    push: {impulse_range: [30.0, 55.0], first_time: 1.0, interval_range: [3.0, 4.0]}
    episode_length_s: 8.0
residual: {base_policy: "hpe_baselines.stepping.policy:prmpc_dbfc", scale: 0.1, clip: 1.0, base_in_obs: true, period: 8}
curriculum: {impulse_start: [25.0, 42.0], impulse_end: [35.0, 55.0], fraction: 0.7, every: 5000}
n_envs: 2
vec_env: subproc
seed: 0
total_timesteps: 100000
hyperparameters: {learning_rate: 0.0003, n_steps: 1024, batch_size: 256, n_epochs: 10, gamma: 0.99, gae_lambda: 0.95}
policy_kwargs: {net_arch: [256, 256], log_std_init: -2.0}
eval: {freq: 25000, n_episodes: 3}
checkpoint_freq: 25000
