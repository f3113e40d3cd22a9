"""PR-MPC re-optimization time per backend, against a naive rebuild-every-call version, in one run.

    python benchmarks/bench_mpc.py [--calls 400] [--naive-calls 20]

Each call re-solves PR-MPC from a state of a recorded closed-loop push recovery (2-step, 0.5 m/s), at the
manoeuvre time of that state, so the phase lookup, the f/bound update, the warm start and the plan
read-out are all included ("plan" column); "reopt" stops after the solve (phase lookup, f/bound update, solve:
the issue's "per re-optimization, QP update included"); "qp" is the solver alone. "naive" rebuilds the condensed
prediction, the phase QP and a fresh solver every call (what 4.3.4 says to avoid). Median and p99 in µs.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from hpe_baselines.mpc import PRMPC, PRMPCConfig
from hpe_baselines.mpc.simulate import simulate_push
from hpe_baselines.qp import solve_qp

LEFT, RIGHT = np.array([0.0, 0.125]), np.array([0.0, -0.125])


def states(n: int):
    sim = simulate_push(PRMPCConfig(n_steps=2), v0=(0.5, 0.0), duration=0.9, sim_dt=0.005)
    idx = np.linspace(0, len(sim.t) - 40, n).astype(int)  # before the second touchdown
    return [(np.column_stack([sim.com[i], sim.com_vel[i], sim.cop[i]]), sim.t[i]) for i in idx]


def stats(ts) -> str:
    ts = np.asarray(ts) * 1e6
    return f"{np.median(ts):8.1f} {np.percentile(ts, 99):8.1f}"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--calls", type=int, default=400)
    ap.add_argument("--naive-calls", type=int, default=20)
    args = ap.parse_args()
    samples = states(args.calls)
    print("| N | M | backend | reopt median | reopt p99 | plan median | plan p99 | qp median | qp p99 | "
          "naive median | naive p99 | naive/reopt | max |Δfootstep| vs daqp (m) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for N in (15, 30, 60):
        dt = 1.5 / N if N != 60 else 0.025
        for M in (1, 2):
            ref_steps = None
            for backend in ("daqp", "osqp"):
                cfg = PRMPCConfig(horizon_steps=N, dt=dt, n_steps=M, backend=backend,
                                  phase_resolution=0.005 if round(dt / 0.005, 9).is_integer() else dt)
                mpc = PRMPC(cfg)
                mpc.precompute()
                t_plan, t_qp, t_re, steps = [], [], [], []
                for X, el in samples:
                    el = min(el, cfg.shift_time + (M - 0.5) * cfg.step_time)
                    t0 = time.perf_counter()
                    plan = mpc.plan(X, LEFT, RIGHT, elapsed=el)
                    t_plan.append(time.perf_counter() - t0)
                    t_qp.append(mpc.last_result.solve_time)
                    t_re.append(mpc.last_timing["reopt"])
                    assert plan.ok, plan.qp_status
                    steps.append(plan.footsteps.copy())
                t_naive = []
                for X, el in samples[:args.naive_calls]:
                    el = min(el, cfg.shift_time + (M - 0.5) * cfg.step_time)
                    t0 = time.perf_counter()
                    p = PRMPC(cfg).qp(X, LEFT, RIGHT, elapsed=el)
                    solve_qp(p.H, p.f, p.A, p.l, p.u, backend=backend).raise_for_status()
                    t_naive.append(time.perf_counter() - t0)
                if ref_steps is None:
                    ref_steps = steps
                err = max(float(np.abs(a - b).max(initial=0)) for a, b in zip(steps, ref_steps))
                ratio = np.median(t_naive) / np.median(t_re)
                print(f"| {N} | {M} | {backend} | " + " | ".join(stats(t_re).split()) + " | "
                      + " | ".join(stats(t_plan).split()) + " | "
                      + " | ".join(stats(t_qp).split()) + " | " + " | ".join(stats(t_naive).split())
                      + f" | {ratio:.0f}x | {err:.1e} |")


if __name__ == "__main__":
    main()
