"""Estimator comparison on the simulated humanoid (like thesis Fig. 6.12): RMS COM position and velocity
errors of several F_{i|j} against the simulator's truth, with pushes, a hose force and a COM offset.

    python -m hpe_baselines.estimation.compare --seconds 10 --seed 0 [--json runs/estimation.json]

The robot (thesis72) stands under the joint-PD hold with noisy sensors (:data:`SENSOR_NOISE`); every
estimator reads the same observation stream and uses joint angles, IMU orientation and foot F/T only (never
joint velocities; the PD hold itself uses them). "finite difference" differentiates the raw kinematic COM, the
estimate one gets without a filter.
"""

from __future__ import annotations

import argparse
import json

import gymnasium as gym
import numpy as np

import humanoid_push_envs  # noqa: F401
from hpe_baselines.estimation.models import PROCESS_NOISE_DX_SLOW
from hpe_baselines.estimation.robot import StateEstimator, truth_in_support_frame
from hpe_baselines.pd_hold import JointPDHoldPolicy

#: Sensor noise (std): potentiometers 0.5 mrad, IMU orientation 1e-3 per quaternion component, foot F/T 2 N and
#: 0.2 N·m.
SENSOR_NOISE = {"joint_pos": 5e-4, "imu_quat": 1e-3, "ft_force": 2.0, "ft_torque": 0.2}

ESTIMATORS = [("A0", "S1"), ("A0", "S12"), ("A1", "S12"), ("A2", "S12"), ("A12", "S123")]


def compare(seconds: float = 10.0, seed: int = 0, com_offset=(0.02, 0.0, 0.0), hose_force=(5.0, 0.0, 0.0),
            impulse_range=(4.0, 8.0), settle: float = 1.0) -> list[dict]:
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72", joint_velocity_sensing=True,
                   episode_length_s=seconds + 0.1,
                   push={"impulse_range": impulse_range, "first_time": 2.0, "interval_range": (1.5, 2.5)},
                   model_error={"com_offset": com_offset, "hose_force": hose_force},
                   sensor_noise=SENSOR_NOISE)
    policy = JointPDHoldPolicy.from_env(env)
    obs, info = env.reset(seed=seed)
    # The dual estimator takes the lower COM-offset covariance of Fig. 6.1 (the offset changes slowly, 6.5.2).
    ests = {f"F{s[1:]}|{p[1:]}": StateEstimator(env, p, s, **({"process_noise": {"dx": PROCESS_NOISE_DX_SLOW}}
                                                              if p == "A12" else {}))
            for p, s in ESTIMATORS}
    for e in ests.values():
        e.reset(obs)
    dt = env.unwrapped.control_dt
    errs = {k: [] for k in [*ests, "finite difference"]}
    prev = None
    fell = False
    for k in range(int(round(seconds / dt))):
        a, _ = policy.predict(obs)
        obs, _, term, trunc, info = env.step(a)
        if term:
            fell = True
            break
        tp, tv, _ = truth_in_support_frame(info)
        for name, e in ests.items():
            s = e.update(obs)
            errs[name].append(np.r_[s.com_pos - tp, s.com_vel - tv])
        meas = s.measured_com
        fd = np.zeros(2) if prev is None else (meas - prev) / dt
        prev = meas.copy()
        errs["finite difference"].append(np.r_[meas - tp, fd - tv])
        if trunc:
            break
    skip = int(round(settle / dt))
    rows = []
    for name, v in errs.items():
        v = np.array(v)[skip:]
        rows.append({"estimator": name, "rms_pos_x": float(np.sqrt(np.mean(v[:, 0] ** 2))),
                     "rms_pos_y": float(np.sqrt(np.mean(v[:, 1] ** 2))),
                     "rms_vel_x": float(np.sqrt(np.mean(v[:, 2] ** 2))),
                     "rms_vel_y": float(np.sqrt(np.mean(v[:, 3] ** 2))), "fell": fell,
                     "pushes": len(env.unwrapped.push_history)})
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    rows = compare(args.seconds, args.seed)
    print(f"thesis72 standing, PD hold, sensor noise {SENSOR_NOISE}, COM offset 2 cm "
          f"fwd, hose 5 N fwd, "
          f"{rows[0]['pushes']} pushes of 4-8 N·s, {args.seconds:g} s, seed {args.seed}"
          + (" (FELL)" if rows[0]["fell"] else ""))
    print("| estimator | RMS pos x (m) | RMS pos y (m) | RMS vel x (m/s) | RMS vel y (m/s) |")
    print("|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['estimator']} | {r['rms_pos_x']:.4f} | {r['rms_pos_y']:.4f} | {r['rms_vel_x']:.4f} | "
              f"{r['rms_vel_y']:.4f} |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
