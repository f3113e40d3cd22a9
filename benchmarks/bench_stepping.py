"""Cost per control tick of the PR-MPC + DBFC stepping policy, by stage, beside the ankle policy and an env step.

    python benchmarks/bench_stepping.py [--ticks 4000]

Both policies drive thesis72 Stand-v0 through the same 28 N·s forward push at 0.5 s (the stepping policy steps;
the ankle policy falls and is reset), 4-s episodes repeated. Stages of the stepping tick (its ``last["timing"]``):
state (Pinocchio update + F/T contact), plan (Multi-Strategy PR-MPC at the trigger: five QPs; the chosen
strategy's re-optimization on each weight-shift tick), force (COM tracking, swing row, weighted-objective ID, and the
IK step of the legs' posture, 7.2.1, but for ``prmpc_dbfc_touchdown_posture``).
One process, one core; median and p99 in µs, by the wall clock and by CPU time (``bench_wbc.run``).

A warm-up of ``--warmup`` seconds (default one 4-s episode) is driven first and reported on its own row: its
manoeuvre builds the chosen strategy's phase QPs on first use (PR-MPC's precomputed phases, 4.3.4; ~3 ms each,
one per weight-shift tick), which the measured ticks then reuse, as a controller that runs on does. With
``--warmup 0`` the first episode's builds are among the measured ticks (~1 % of 4000).
"""

from __future__ import annotations

import argparse

from bench_wbc import HEADER, row, run

from hpe_baselines.stepping.policy import prmpc_dbfc, prmpc_dbfc_touchdown_posture
from hpe_baselines.wbc.standing import ankle

PARTS = {"state": "state + contact", "plan": "PR-MPC", "force": "tracking + swing + weighted ID"}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--ticks", type=int, default=4000)
    ap.add_argument("--warmup", type=float, default=4.0, help="seconds driven (and reported) before the ticks")
    args = ap.parse_args()
    warm = round(args.warmup / 0.0025)
    print(HEADER)
    policies = (("DBFC-VMC ankle", ankle, None), ("PR-MPC + DBFC stepping (IK posture)", prmpc_dbfc, PARTS),
                ("stepping, touchdown posture", prmpc_dbfc_touchdown_posture, PARTS))
    for name, make, parts in policies:
        for part, ts in run(make, args.ticks, parts, impulse=28.0, seconds=4.0, warmup=warm).items():
            print(row(name, "warm-up ticks (phase QPs built)" if part == "warm-up" else part, ts))


if __name__ == "__main__":
    main()
