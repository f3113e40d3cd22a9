# hpe-eval --config configs/eval/lipm_capture_point.yaml   (seconds: pure numpy)
# The analytic capture-point controller on LIPM-v0 reaches the ankle bound m ω δ (22.5 N·s for thesis72).
policy: hpe_baselines.policies:capture_point
env: HumanoidPush/LIPM-v0
env_kwargs: {model: thesis72, action_mode: target, control_dt: 0.002, max_cop_rate: 100.0}
directions: [0, 90, 180]
seeds: [0]
duration: 0.001
settle_time: 0.1
resolution: 0.5
