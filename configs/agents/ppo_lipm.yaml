# PPO on the LIPM env (ankle strategy): a few minutes on 2 CPU cores.
algo: PPO
env:
  id: HumanoidPush/LIPM-v0
  kwargs:
    action_mode: target
    max_cop_rate: 100.0   # the COP follows its target within a step: the ankle limit is the capture-point bound
    push: {impulse_range: [2.0, 24.0], first_time: 0.3, interval_range: [1.5, 2.5]}
    reset_noise_scale: 0.01
n_envs: 2
vec_env: dummy
seed: 0
total_timesteps: 400000
normalize: {observations: true, rewards: true, clip_obs: 10.0}
hyperparameters:
  learning_rate: 0.0003
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
policy_kwargs: {net_arch: [64, 64]}
eval: {freq: 40000, n_episodes: 5, seed: 10000}
checkpoint_freq: 100000
