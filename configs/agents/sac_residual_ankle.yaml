# Residual SAC on the standing DBFC-VMC ankle policy: the same residual, env and curriculum as
# ppo_residual_ankle.yaml, off-policy. (Its README row was trained with `log_std_init: -3.0` here, which SB3's SAC
# reads only with gSDE: the actor's log-std head started at random weights, a pre-squash std of about 1, so the
# setting is gone; sac_residual_ankle_task.yaml starts the head at it with `zero_init: true`.)
algo: SAC
env:
  id: HumanoidPush/Stand-v0
  kwargs:
    model: thesis72
    push: {impulse_range: [15.0, 30.0], first_time: 1.0, interval_range: [2.0, 3.0]}
    episode_length_s: 6.0
residual: {base_policy: "hpe_baselines.wbc.standing:ankle", scale: 0.1, clip: 1.0, base_in_obs: true}
curriculum: {impulse_start: [10.0, 20.0], impulse_end: [15.0, 32.0], fraction: 0.7, every: 10000}
n_envs: 2
vec_env: subproc
seed: 0
total_timesteps: 200000
normalize: {observations: true, rewards: false, clip_obs: 10.0}
hyperparameters: {learning_rate: 0.0003, buffer_size: 200000, batch_size: 256, learning_starts: 5000, gamma: 0.99,
                  train_freq: 1, gradient_steps: 1}
policy_kwargs: {net_arch: [256, 256]}
eval: {freq: 50000, n_episodes: 3}
checkpoint_freq: 100000
