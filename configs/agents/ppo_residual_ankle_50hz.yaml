# Residual PPO on the standing DBFC-VMC ankle policy at 50 Hz: the agent acts every 8 env steps (period 8; the
# ankle policy acts at every one, 400 Hz), so that gamma = 0.99 looks ~2 s ahead (a push recovery), not the 0.25 s
# of a residual at 400 Hz (ppo_residual_ankle.yaml). applied = DBFC torque + 0.2 · τ_max · clip(residual, ±1), the
# base action observed. A push every 2.5-3.5 s from 1 s on; the curriculum climbs from the base's recovery range
# past its largest maxima (20-34 N·s over 8 directions). Step counts (total_timesteps, eval, checkpoints,
# curriculum) are agent steps: 150k agent steps are 1.2M env steps.
algo: PPO
env:
  id: HumanoidPush/Stand-v0
  kwargs:
    model: thesis72
    push: {impulse_range: [20.0, 40.0], first_time: 1.0, interval_range: [2.5, 3.5]}
    episode_length_s: 8.0
residual: {base_policy: "hpe_baselines.wbc.standing:ankle", scale: 0.2, clip: 1.0, base_in_obs: true, period: 8}
curriculum: {impulse_start: [10.0, 25.0], impulse_end: [20.0, 42.0], fraction: 0.7, every: 5000}
n_envs: 2
vec_env: subproc
seed: 0
total_timesteps: 150000
hyperparameters: {learning_rate: 0.0003, n_steps: 1024, batch_size: 256, n_epochs: 10, gamma: 0.99, gae_lambda: 0.95}
policy_kwargs: {net_arch: [256, 256], log_std_init: -1.5}
eval: {freq: 25000, n_episodes: 3}
checkpoint_freq: 25000
