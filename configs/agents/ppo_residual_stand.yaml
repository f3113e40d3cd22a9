# Residual PPO on top of the joint-PD hold (torque mode): applied = PD torque + 0.2 * residual.
algo: PPO
env:
  id: HumanoidPush/Stand-v0
  kwargs:
    model: thesis72
    push: {impulse_range: [5.0, 25.0], first_time: 1.0, interval_range: [1.5, 2.5]}
    episode_length_s: 6.0
residual: {base_policy: "hpe_baselines.policies:pd_hold", scale: 0.2, clip: 1.0, base_in_obs: true}
n_envs: 2
vec_env: subproc
seed: 0
total_timesteps: 200000
hyperparameters: {learning_rate: 0.0003, n_steps: 2048, batch_size: 256}
policy_kwargs: {net_arch: [128, 128], log_std_init: -1.5}
eval: {freq: 50000, n_episodes: 3}
