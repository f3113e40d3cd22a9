# hpe-wbc stand --config configs/controllers/ankle_estimated.yaml   (flags override these keys)
# DBFC-VMC ankle strategy on the ch. 6 state estimator, with moderate sensor noise (std per channel).
strategy: ankle
state: estimated
seconds: 10.0
model: thesis72
controller: {feedback: capture_point}      # StandingConfig fields
env_kwargs:
  sensor_noise: {joint_pos: 0.001, imu_gyro: 0.01, ft_force: 2.0}
