# PPO from scratch on the MuJoCo standing task (no model-based base): the action is the joint-PD targets
# around the home pose ("pd" mode, q_des = q_home + 0.5 rad · a), at 50 Hz (control_dt 0.02 s, 16 physics
# steps; the PD law runs every physics step), so that gamma = 0.99 looks about 2 s ahead, the time a push
# recovery takes. The policy starts near a = 0 (SB3's small output layer), i.e. standing on the PD hold; the
# push curriculum climbs past the PD hold's maxima (17-32 N·s at 50 Hz). Reward weights: Stand-v0's defaults
# with the COM-velocity and capture-point terms at 1.0 (defaults 0.1 and 0.5), so that standing still (about
# 2 per step) beats moving at 1 m/s (about 0): with the defaults, 3M steps learned to keep moving at 0.8-2 m/s,
# which survives pushes but never comes to rest.
algo: PPO
env:
  id: HumanoidPush/Stand-v0
  kwargs:
    model: thesis72
    action_mode: pd
    control_dt: 0.02
    info_level: lean
    reward_weights: {com_velocity: 1.0, capture_point: 1.0}
    push: {impulse_range: [15.0, 40.0], first_time: 1.0, interval_range: [2.0, 3.0]}
    episode_length_s: 8.0
curriculum: {impulse_start: [5.0, 20.0], impulse_end: [15.0, 40.0], fraction: 0.7, every: 20000}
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
policy_kwargs: {net_arch: [256, 256], log_std_init: -1.0}
eval: {freq: 200000, n_episodes: 3, seed: 10000}
checkpoint_freq: 200000
