"""Throughput of the pure-numpy simple-model envs, one env on one core (run by hand).

Each env is stepped with zero actions in ``"target"`` mode (the COP held at the support centre) under random
pushes; resets are not timed. Unwrapped and through
``gym.make`` (TimeLimit, OrderEnforcing, PassiveEnvChecker) side by side, in one run, median of rounds.

    python benchmarks/bench_simple_envs.py --steps 100000 --repeats 3
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import numpy as np

import humanoid_push_envs  # noqa: F401

IDS = ["HumanoidPush/LIPM-v0", "HumanoidPush/LIPMFlywheel-v0", "HumanoidPush/LIPMStep-v0"]


def rate(env, steps: int, seed: int) -> float:
    env.reset(seed=seed)
    a = np.zeros(env.action_space.shape, np.float32)
    total = 0.0
    done = 0
    while done < steps:
        t0 = time.perf_counter()
        n = 0
        term = trunc = False
        while n < 1000 and not (term or trunc):
            _, _, term, trunc, _ = env.step(a)
            n += 1
        total += time.perf_counter() - t0
        done += n
        if term or trunc:
            env.reset()
    return done / total


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=100_000)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    kwargs = dict(action_mode="target", push={"impulse_range": (5.0, 15.0), "interval_range": (1.0, 2.0)})
    rows = {i: {"unwrapped": [], "gym.make": []} for i in IDS}
    for _ in range(args.repeats):
        for env_id in IDS:
            env = gym.make(env_id, **kwargs)
            rows[env_id]["unwrapped"].append(rate(env.unwrapped, args.steps, 0))
            rows[env_id]["gym.make"].append(rate(env, args.steps, 0))
    print("| env | steps/s unwrapped | steps/s via gym.make |")
    print("|---|---|---|")
    for env_id in IDS:
        r = rows[env_id]
        print(f"| {env_id} | {statistics.median(r['unwrapped']):,.0f} | {statistics.median(r['gym.make']):,.0f} |")
    for n in (64, 1024):
        rates = [batched_rate(n, args.steps, kwargs) for _ in range(args.repeats)]
        print(f"| LIPMVectorEnv, {n} envs (env steps/s) | {statistics.median(rates):,.0f} | — |")


def batched_rate(n: int, steps: int, kwargs: dict) -> float:
    from humanoid_push_envs.envs import LIPMVectorEnv

    env = LIPMVectorEnv(num_envs=n, **kwargs)
    env.reset(seed=0)
    a = np.zeros((n, 2), np.float32)
    calls = max(10, steps // n)
    t0 = time.perf_counter()
    for _ in range(calls):
        env.step(a)
    return calls * n / (time.perf_counter() - t0)


if __name__ == "__main__":
    main()
