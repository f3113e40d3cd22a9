"""Cost per control tick of the PR-MPC walking policy, by stage, beside an env step of the same run.

    python benchmarks/bench_walking.py [--ticks 4000] [--policy prmpc_walk|prmpc_walk_estimated]

thesis72 Walk-v0 at 0.4 m/s, no pushes. A warm-up walk of ``--warmup`` seconds first (its ticks build the walking
PR-MPC's phase QPs on first use, 4.3.4; their cost is reported as the warm-up's p99), then ``--ticks`` ticks
measured: state (Pinocchio update + F/T contact; with the estimator, the feet EKF), plan (the walking PR-MPC's
re-optimization, every tick), force (COM tracking, swing row, weighted-objective ID), the whole ``predict`` and
the env step. One process, one core; median and p99 in µs.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

import humanoid_push_envs  # noqa: F401
from hpe_baselines.walking import policy as walking

PARTS = ("state", "plan", "force")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--ticks", type=int, default=4000)
    ap.add_argument("--warmup", type=float, default=2.0)
    ap.add_argument("--policy", default="prmpc_walk", choices=("prmpc_walk", "prmpc_walk_estimated"))
    args = ap.parse_args()
    env = gym.make("HumanoidPush/Walk-v0", model="thesis72", push={"enabled": False},
                   episode_length_s=args.warmup + args.ticks * 0.0025 + 1.0)
    pol = getattr(walking, args.policy)(env)
    obs, _ = env.reset(seed=0, options={"command_speed": 0.4})
    warm = []
    for _ in range(round(args.warmup / 0.0025)):
        t0 = time.perf_counter()
        a, _ = pol.predict(obs)
        warm.append(time.perf_counter() - t0)
        obs, *_ = env.step(a)
    rows, step, total = [], [], []
    for _ in range(args.ticks):
        t0 = time.perf_counter()
        a, _ = pol.predict(obs)
        t1 = time.perf_counter()
        obs, _, term, trunc, _ = env.step(a)
        step.append(time.perf_counter() - t1)
        total.append(t1 - t0)
        rows.append([pol.last["timing"][k] for k in PARTS])
        if term or trunc:
            raise SystemExit("the walker fell during the benchmark")
    r = np.array(rows)
    print(f"| {args.policy} | part | median (µs) | p99 (µs) |")
    print("|---|---|---|---|")
    for name, ts in (*((p, r[:, i]) for i, p in enumerate(PARTS)), ("predict (whole tick)", np.array(total)),
                     ("env step (same run)", np.array(step)), ("warm-up ticks (phase QPs built)", np.array(warm))):
        print(f"| | {name} | {np.median(ts) * 1e6:.0f} | {np.percentile(ts, 99) * 1e6:.0f} |")


if __name__ == "__main__":
    main()
