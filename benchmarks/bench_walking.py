"""Cost per control tick of the PR-MPC walking policy, by stage, beside an env step of the same run.

    python benchmarks/bench_walking.py [--ticks 4000] [--policy prmpc_walk [prmpc_walk_fixed_timing ...]]
                                       [--replan-periods 1 4]

thesis72 Walk-v0 at 0.4 m/s, no pushes. A warm-up walk of ``--warmup`` seconds first (its ticks build the walking
PR-MPC's phase QPs on first use, 4.3.4; their cost is reported as the warm-up's p99), then ``--ticks`` ticks
measured: state (Pinocchio update + F/T contact; with the estimator, the feet EKF), plan (the walking PR-MPC's
re-optimization, every ``replan_period``-th tick), force (COM tracking, swing row, weighted-objective ID), the
whole ``predict`` (also split into the ticks with a new plan, re-optimized or a new step's, and the others)
and the env step. Several ``--policy`` names (or ``--replan-periods``) are timed one after another in the same
run. One process, one core; median and p99 in µs, by the wall clock and by CPU time (``bench_wbc.run``). With
BLAS free to use threads (``OMP_NUM_THREADS`` unset) the phase QPs' first builds ran multi-threaded and the
plan stage's p99 grew from 6.7 to 42 ms on the shared 2-core machine, so BLAS is pinned to one thread here.
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before NumPy's BLAS starts (see bench_wbc)

import gymnasium as gym
from bench_wbc import HEADER, row, run

import humanoid_push_envs  # noqa: F401
from hpe_baselines.walking import policy as walking
from hpe_baselines.walking.policy import WalkingPolicy

PARTS = {"state": "state", "plan": "plan", "force": "force"}


class NewPlan:
    """Probe: whether this tick's predict re-optimized or replaced the walking plan (a new ``plan_`` object)."""

    def __init__(self):
        self.last = None

    def __call__(self, pol) -> bool:
        new, self.last = pol.plan_ is not self.last, pol.plan_
        return new


def with_period(name: str, period: int | None):
    """The walking factory ``name`` with its ``SteppingConfig.replan_period`` set to ``period`` (None: as is)."""
    def make(env) -> WalkingPolicy:
        pol = getattr(walking, name)(env)
        if period is None:
            return pol
        step = dataclasses.replace(pol.wcfg.stepping, replan_period=period)
        return WalkingPolicy(env, dataclasses.replace(pol.wcfg, stepping=step))
    return make


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--ticks", type=int, default=4000)
    ap.add_argument("--warmup", type=float, default=2.0)
    ap.add_argument("--policy", nargs="+", default=["prmpc_walk"],
                    choices=("prmpc_walk", "prmpc_walk_estimated", "prmpc_walk_fixed_timing", "prmpc_walk_half_size"),
                    help="time each of these walking factories, one after another in this run")
    ap.add_argument("--replan-periods", type=int, nargs="+", default=None,
                    help="time the policy with each of these replan_period values, one after another in this run")
    args = ap.parse_args()
    warm = round(args.warmup / 0.0025)
    labels = {"predict": "predict (whole tick)", "env step": "env step (same run)",
              "warm-up": "warm-up ticks (phase QPs built)", "other": "predict, the other ticks"}
    print(HEADER)
    for policy, period in itertools.product(args.policy, args.replan_periods or [None]):
        env = gym.make("HumanoidPush/Walk-v0", model="thesis72", push={"enabled": False},
                       command_speed_range=(0.4, 0.4), episode_length_s=(warm + args.ticks) * 0.0025 + 1.0)
        times = run(with_period(policy, period), args.ticks, PARTS, env=env, warmup=warm, probe=NewPlan())
        reopt = times["probe"]
        times["re-optimizing"], times["other"] = times["predict"][reopt], times["predict"][~reopt]
        labels["re-optimizing"] = f"predict, ticks with a new plan ({reopt.mean():.0%} of them)"
        name = policy if period is None else f"{policy}, replan_period={period}"
        for key in (*PARTS.values(), "predict", "predict (CPU)", "re-optimizing", "other", "env step",
                    "env step (CPU)", "warm-up"):
            ts = times[key]
            if len(ts):
                print(row(name, labels.get(key, key), ts))


if __name__ == "__main__":
    main()
