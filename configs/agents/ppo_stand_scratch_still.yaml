# ppo_stand_scratch_rest with Stand-v0's action-rate term (1.0 · mean((a - a_prev)²) per 50-Hz step): that agent
# stands and comes to rest but sways about the protocol's 0.1 m/s rest threshold (unpushed, its COM speed peaks
# at 0.10-0.13 m/s), so the rest test at the end of a window fails now and then at any impulse. The sway is an
# oscillation of its own PD targets; the action-rate term prices it (exploration noise alone costs ~0.04 per step,
# a reward of ~3 per step standing still), the rest of the config is unchanged. Measured (README, footnote 10):
# worse at rest than ppo_stand_scratch_rest (unpushed it drifts 0.30-0.47 m in 8 s); kept as that row's config.
algo: PPO
env:
  id: HumanoidPush/Stand-v0
  kwargs:
    model: thesis72
    action_mode: pd
    control_dt: 0.02
    info_level: lean
    reward_weights: {com_velocity: 1.0, capture_point: 1.0, rest: 1.0, joint_velocity: 0.01, action_rate: 1.0}
    push: {impulse_range: [10.0, 25.0], first_time: 1.0, max_pushes: 1}
    episode_length_s: 8.0
curriculum: {impulse_start: [5.0, 15.0], impulse_end: [10.0, 25.0], fraction: 0.7, every: 20000}
n_envs: 2
vec_env: subproc
seed: 0
total_timesteps: 1200000
normalize: {observations: true, rewards: true, clip_obs: 10.0}
hyperparameters:
  learning_rate: 0.0003
  n_steps: 2048
  batch_size: 512
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
  clip_range: 0.2
policy_kwargs: {net_arch: [256, 256], log_std_init: -2.0}
eval: {freq: 200000, n_episodes: 3, seed: 10000}
checkpoint_freq: 200000
symmetric: true
