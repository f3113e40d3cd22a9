# hpe-eval --config walk_thesis72 [--gait-phase double:0.5] [--out runs/eval/walk]   (flags override these keys)
# Pushes while walking (the walking issue's protocol): thesis72 walking at 0.4 m/s on Walk-v0, a 0.1 s rectangular
# push at mid torso, phase-locked to the env's F/T gait clock (mid left single support; "double:0.5" for mid double
# support), the first such moment after 3 s of walking; a success is no fall for 3 s after the push (the walker
# keeps walking, so the standing rest test does not apply).
policy: hpe_baselines.walking.policy:prmpc_walk
env: HumanoidPush/Walk-v0
env_kwargs: {model: thesis72, command_speed_range: [0.4, 0.4]}
directions: [8]          # a count of evenly spaced directions, or a list of degrees (0 forward, 90 left)
seeds: [0, 1, 2]
duration: 0.1            # s
shape: rect
settle_time: 3.0         # s of walking before the push may come
gait_phase: "left:0.5"   # support:fraction of the env's gait clock
success: upright         # no fall until the end of the window
recovery_window: 3.0     # s after the push
speed_threshold: 0.1     # m/s (unused by "upright")
resolution: 0.5          # N·s, bisection
