"""Throughput of the pure-numpy simple-model envs against Gymnasium's CartPole-v1, one env on one core (run by
hand).

Each env is stepped with zero actions in ``"target"`` mode (the COP held at the support centre) under random
pushes, with ``info_level="full"`` (the default) and ``"lean"``; CartPole-v1 with action 1; resets are not
timed. Unwrapped and through ``gym.make`` (TimeLimit, OrderEnforcing, PassiveEnvChecker) side by side, cases
interleaved in each round, median of rounds; the last columns are the ratio to CartPole-v1 of the same round.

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
    a = 1 if isinstance(env.action_space, gym.spaces.Discrete) else np.zeros(env.action_space.shape, np.float32)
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
    cases = {"CartPole-v1": ("CartPole-v1", {})}
    for env_id in IDS:
        for level in ("full", "lean"):
            cases[f"{env_id}, info_level={level}"] = (env_id, {**kwargs, "info_level": level})
    rows: dict[str, dict[str, list[float]]] = {c: {"unwrapped": [], "gym.make": []} for c in cases}
    for _ in range(args.repeats):
        for name, (env_id, kw) in cases.items():
            env = gym.make(env_id, **kw)
            rows[name]["unwrapped"].append(rate(env.unwrapped, args.steps, 0))
            rows[name]["gym.make"].append(rate(env, args.steps, 0))
    ref = rows["CartPole-v1"]
    print("| env | steps/s unwrapped | steps/s via gym.make | ÷ CartPole unwrapped | ÷ CartPole via gym.make |")
    print("|---|---|---|---|---|")
    for name, r in rows.items():
        ratio = {k: statistics.median(a / b for a, b in zip(r[k], ref[k])) for k in r}
        print(f"| {name} | {statistics.median(r['unwrapped']):,.0f} | {statistics.median(r['gym.make']):,.0f} | "
              f"{ratio['unwrapped']:.2f} | {ratio['gym.make']:.2f} |")
    for n in (64, 1024):
        rates = [batched_rate(n, args.steps, kwargs) for _ in range(args.repeats)]
        print(f"| LIPMVectorEnv, {n} envs (env steps/s) | {statistics.median(rates):,.0f} | — | — | — |")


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
