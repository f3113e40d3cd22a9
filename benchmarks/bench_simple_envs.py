"""Throughput of the pure-numpy simple-model envs against Gymnasium's CartPole-v1, one env on one core (run by
hand).

Each env is stepped with zero actions in ``"target"`` mode (the COP held at the support centre) under random
pushes, with ``info_level="full"`` (the default) and ``"lean"``; CartPole-v1 with action 1, timed in chunks of
1000 steps alternating with each env's (a change in the machine's load hits both alike); resets are not timed.
Unwrapped and through ``gym.make`` (TimeLimit, OrderEnforcing, PassiveEnvChecker) side by side, median of rounds;
the last columns are the ratio to the CartPole-v1 chunks of the same case and round.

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


def _chunk(env, a, n: int) -> tuple[float, int]:
    """Time up to ``n`` steps (fewer when the episode ends; the reset is not timed)."""
    t0 = time.perf_counter()
    k = 0
    term = trunc = False
    while k < n and not (term or trunc):
        _, _, term, trunc, _ = env.step(a)
        k += 1
    total = time.perf_counter() - t0
    if term or trunc:
        env.reset()
    return total, k


def paired_rates(env, ref, steps: int, seed: int) -> tuple[float, float]:
    """Steps/s of ``env`` and of the reference ``ref``, timed in alternating chunks of 1000 steps, so that a change
    in the machine's load hits both alike."""
    rates = []
    for e in (env, ref):
        e.reset(seed=seed)
        rates.append(1 if isinstance(e.action_space, gym.spaces.Discrete) else np.zeros(e.action_space.shape,
                                                                                          np.float32))
    t = [0.0, 0.0]
    n = [0, 0]
    while n[0] < steps:
        for i, (e, a) in enumerate(((env, rates[0]), (ref, rates[1]))):
            dt, k = _chunk(e, a, 1000)
            t[i] += dt
            n[i] += k
    return n[0] / t[0], n[1] / t[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=100_000)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    kwargs = dict(action_mode="target", push={"impulse_range": (5.0, 15.0), "interval_range": (1.0, 2.0)})
    cases = {}
    for env_id in IDS:
        for level in ("full", "lean"):
            cases[f"{env_id}, info_level={level}"] = (env_id, {**kwargs, "info_level": level})
    kinds = ("unwrapped", "gym.make")
    rows: dict[str, dict[str, list[tuple[float, float]]]] = {c: {k: [] for k in kinds} for c in cases}
    for _ in range(args.repeats):
        for name, (env_id, kw) in cases.items():
            env, ref = gym.make(env_id, **kw), gym.make("CartPole-v1")
            rows[name]["unwrapped"].append(paired_rates(env.unwrapped, ref.unwrapped, args.steps, 0))
            rows[name]["gym.make"].append(paired_rates(env, ref, args.steps, 0))
    print("| env | steps/s unwrapped (CartPole-v1) | steps/s via gym.make (CartPole-v1) | ÷ CartPole unwrapped | "
          "÷ CartPole via gym.make |")
    print("|---|---|---|---|---|")
    for name, r in rows.items():
        med = {k: [statistics.median(x[j] for x in r[k]) for j in (0, 1)] for k in kinds}
        ratio = {k: statistics.median(x[0] / x[1] for x in r[k]) for k in kinds}
        print(f"| {name} | {med['unwrapped'][0]:,.0f} ({med['unwrapped'][1]:,.0f}) | "
              f"{med['gym.make'][0]:,.0f} ({med['gym.make'][1]:,.0f}) | {ratio['unwrapped']:.2f} | "
              f"{ratio['gym.make']:.2f} |")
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
