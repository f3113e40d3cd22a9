# Residual PPO on the standing DBFC-VMC ankle policy in task space, at 50 Hz: the agent's 5 numbers are an offset
# to the base's desired COM acceleration (x, y) and centroidal angular-momentum rate (x, y, z)
# (hpe_baselines.wbc.task_residual; full scale 2 m/s², 40 N·m, 10 N·m), which the base's contact QP and DBFC
# turn into torques inside the friction cone and the feet: a residual Ḣ with a residual C̈ beyond the feet is the hip
# strategy (3.3), which a joint-torque residual (ppo_residual_ankle_50hz.yaml) has to find joint by joint. The agent
# acts every 8 env steps (400 Hz base, gamma = 0.99 looks ~2 s ahead) and observes the base's last torques. Pushes
# and curriculum as ppo_residual_ankle_50hz.yaml (the base's maxima are 20-34 N·s over 8 directions). Step counts
# are agent steps: 150k agent steps are 1.2M env steps. penalty 0.5: each env step's reward loses 0.5 · mean(r²) (the
# alive bonus is 1), so a residual that buys nothing decays instead of settling into a constant offset (measured
# without it: a constant 0.28 m/s² and -6.5 N·m at rest, and forward pushes recovered 23 % less than the base).
algo: PPO
env:
  id: HumanoidPush/Stand-v0
  kwargs:
    model: thesis72
    push: {impulse_range: [20.0, 40.0], first_time: 1.0, interval_range: [2.5, 3.5]}
    episode_length_s: 8.0
residual: {base_policy: "hpe_baselines.wbc.standing:ankle", space: task, clip: 1.0, base_in_obs: true, period: 8,
           penalty: 0.5}
curriculum: {impulse_start: [10.0, 25.0], impulse_end: [20.0, 42.0], fraction: 0.7, every: 5000}
n_envs: 2
vec_env: subproc
seed: 0
total_timesteps: 150000
hyperparameters: {learning_rate: 0.0003, n_steps: 1024, batch_size: 256, n_epochs: 10, gamma: 0.99, gae_lambda: 0.95}
policy_kwargs: {net_arch: [256, 256], log_std_init: -1.5}
eval: {freq: 25000, n_episodes: 3}
checkpoint_freq: 25000
