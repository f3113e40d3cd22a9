# Env keywords for gym.make("HumanoidPush/Stand-v0", **yaml.safe_load(open(this file))): the thesis's robot
# with moderate sensor noise and a 2 cm COM offset of the simulated robot.
model: thesis72
sensor_noise: {joint_pos: 0.001, imu_gyro: 0.01, ft_force: 2.0}
model_error: {com_offset: [0.02, 0.0, 0.0]}
push: {impulse_range: [10.0, 30.0], shape: rect, duration: 0.1}
