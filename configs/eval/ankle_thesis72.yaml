# hpe-eval --config configs/eval/ankle_thesis72.yaml [--out runs/eval/ankle]   (flags override these keys)
# The thesis's protocol (Table 8.1): thesis72 standing, 0.1 s rectangular pushes at mid torso, 8 directions.
policy: hpe_baselines.wbc.standing:ankle
env: HumanoidPush/Stand-v0
env_kwargs: {model: thesis72}
directions: [8]          # a count of evenly spaced directions, or a list of degrees (0 forward, 90 left)
seeds: [0, 1, 2]
duration: 0.1            # s
shape: rect
settle_time: 1.0         # s before the push
recovery_window: 3.0     # s after it
speed_threshold: 0.1     # m/s
resolution: 0.5          # N·s, bisection
