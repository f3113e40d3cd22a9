"""Cost per control tick of the standing reference policy (thesis ch. 5 / 7.3), side by side in one run.

    python benchmarks/bench_wbc.py [--ticks 2000]

Each policy drives thesis72 Stand-v0 through a 15 N·s forward push (so the contact QPs see saturated as well
as easy ticks); its own ``last["timing"]`` splits every tick into the model update (Pinocchio terms from the
state), the contact QP (5.3-5.12; for the hip strategy the weighted-objective QP 7.10 plus the flywheel MPC)
and the torque solve (5.19) with the joint bias. The joint-PD hold's predict and one env step are timed in
the same run as references. One process, one core; median and p99 in µs.

Each predict and env step is timed twice: by the wall clock (``time.perf_counter``; what a real-time loop waits
for) and by the process's CPU time (``time.process_time``, rows marked "(CPU)"), which leaves out the time the
process is descheduled, so that on a shared machine the CPU p99 shows the controller's own tail (data-dependent
work, allocations, garbage collection) and the wall p99 adds the machine's. BLAS threads are pinned to one
(``OMP_NUM_THREADS=1``) so that the CPU time is the tick's alone.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before NumPy's BLAS starts: a tick's CPU time is its own

import gymnasium as gym
import numpy as np

import humanoid_push_envs  # noqa: F401
from hpe_baselines.pd_hold import JointPDHoldPolicy
from hpe_baselines.wbc.standing import StandingBalancePolicy, StandingConfig

#: ``last["timing"]`` keys of the standing policy and the labels they are printed under
STANDING_PARTS = {"model": "model update", "qp": "COM feedback + contact or ID QP", "torque": "torque solve + bias"}


def _env(impulse: float = 15.0, seconds: float = 60.0):
    push = dict(impulse_range=(impulse, impulse), direction_deg=0.0, duration=0.1, first_time=0.5, max_pushes=1,
                body="torso")
    return gym.make("HumanoidPush/Stand-v0", model="thesis72", push=push, episode_length_s=seconds)


def run(make_policy, ticks: int, parts: dict[str, str] | None = None, impulse: float = 15.0,
        seconds: float = 60.0, env=None, warmup: int = 0, probe=None) -> dict[str, np.ndarray]:
    """Drive ``warmup`` + ``ticks`` control ticks (resetting with the same seed after a fall or the episode end);
    times of predict, env step (wall clock, and CPU time under ``"predict (CPU)"``, ``"env step (CPU)"``) and
    each ``last["timing"]`` part (wall clock; s) over the last ``ticks``, and of the warm-up ticks' predict under
    ``"warm-up"``. ``env``: a made env (default: thesis72 Stand-v0 with one forward push of
    ``impulse`` N·s at 0.5 s, ``seconds`` long). ``probe(policy) -> bool``, called after each predict: its
    values over the measured ticks under ``"probe"``."""
    parts = STANDING_PARTS if parts is None else parts
    env = _env(impulse, seconds) if env is None else env
    pol = make_policy(env)
    obs, _ = env.reset(seed=0)
    rows, total, step, warm, probed, cpu = [], [], [], [], [], []
    wall_clock, cpu_clock = time.perf_counter, time.process_time
    for k in range(warmup + ticks):
        if k == warmup:
            warm, rows, total, step, probed, cpu = total, [], [], [], [], []
        c0, t0 = cpu_clock(), wall_clock()
        a, _ = pol.predict(obs)
        t1, c1 = wall_clock(), cpu_clock()
        obs, _, term, trunc, _ = env.step(a)
        t2, c2 = wall_clock(), cpu_clock()
        if probe is not None:  # outside both timed spans
            probed.append(probe(pol))
        total.append(t1 - t0)
        step.append(t2 - t1)
        cpu.append((c1 - c0, c2 - c1))
        if hasattr(pol, "last"):
            rows.append([pol.last["timing"][k] for k in parts])
        if term or trunc:
            obs, _ = env.reset(seed=0)
    env.close()
    c = np.array(cpu).reshape(-1, 2)
    out = {"predict": np.array(total), "predict (CPU)": c[:, 0], "env step": np.array(step), "env step (CPU)": c[:, 1]}
    if warmup:
        out["warm-up"] = np.array(warm)
    if probe is not None:
        out["probe"] = np.array(probed, dtype=bool)
    if rows:
        r = np.array(rows)
        out.update({label: r[:, i] for i, label in enumerate(parts.values())})
    return out


HEADER = "| policy | part | median (µs) | p99 (µs) | p99 / median |\n|---|---|---|---|---|"


def row(name: str, part: str, ts: np.ndarray) -> str:
    """One table row of times ``ts`` (s)."""
    med, p99 = np.median(ts), np.percentile(ts, 99)
    return f"| {name} | {part} | {med * 1e6:.0f} | {p99 * 1e6:.0f} | {p99 / med:.2f} |"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--ticks", type=int, default=2000)
    args = ap.parse_args()
    policies = {
        "joint-PD hold (reference)": JointPDHoldPolicy.from_env,
        "DBFC-VMC ankle": lambda env: StandingBalancePolicy(env, StandingConfig(strategy="ankle")),
        "weighted-objective ID hip": lambda env: StandingBalancePolicy(env, StandingConfig(strategy="hip",
                                                                                           joint_kp_scale=0.02)),
    }
    print(HEADER)
    for name, make in policies.items():
        for part, ts in run(make, args.ticks).items():
            print(row(name, part, ts))


if __name__ == "__main__":
    main()
