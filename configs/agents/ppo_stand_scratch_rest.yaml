# PPO from scratch on the MuJoCo standing task, made to come to rest: ppo_stand_scratch's action (joint-PD
# targets around the home pose, q_des = q_home + 0.5 rad · a, at 50 Hz) with what that run lacked.
# - One push per 8-s episode, at 1 s, within what feet-in-place strategies recover (the curriculum ends at
#   10-25 N·s; the ankle policy's limits are 20-34 N·s): ppo_stand_scratch met a push every 2-3 s of up to
#   40 N·s, where never stopping is the best answer to the next push, and it learned to shuffle. Here 6.9 s of
#   every episode follow the push with nothing to prepare for.
# - Stand-v0's rest term (1.0 · exp(-(|ẋ_com| / 0.1 m/s)²), steep at the protocol's 0.1 m/s rest test) and the
#   joint-velocity damping term (0.01), besides ppo_stand_scratch's COM-velocity and capture-point weights:
#   standing still earns about 3 per step, shuffling at 0.2 m/s about 1.5.
# - Exploration noise std exp(-2) = 0.14 (0.07 rad of PD target) instead of 0.37 (0.18 rad), small enough to
#   stand still under.
# - A mirror-symmetric policy (symmetric: true): a push to the left gets the mirror of the answer to the same push
#   to the right, and every sample trains both sides.
algo: PPO
env:
  id: HumanoidPush/Stand-v0
  kwargs:
    model: thesis72
    action_mode: pd
    control_dt: 0.02
    info_level: lean
    reward_weights: {com_velocity: 1.0, capture_point: 1.0, rest: 1.0, joint_velocity: 0.01}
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
