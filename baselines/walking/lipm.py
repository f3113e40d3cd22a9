"""The walking PR-MPC closed loop on the exact LIPM (the check behind the walker's choice of objective).

The plant is the 2-D LIPM of Eq. (3.5) for ``params`` with the COP moving at the planned rate, integrated exactly
over ``sim_dt``; PR-MPC is re-solved every ``sim_dt`` at v_des = (v, 0) with the walker's timing (steps one
``period`` apart, the weight moved at touchdown), and each step lands at its planned time on the latest planned
footstep, the COP clipped into the new stance foot. Returns the mean forward and lateral COM velocity over the
second half of the run.

    python -m hpe_baselines.walking.lipm      # both objectives at 0.2, 0.4, 0.6 m/s
"""

from __future__ import annotations

from typing import Any

import numpy as np

from hpe_baselines.mpc import PRMPC, PRMPCConfig, lipm_state
from humanoid_push_envs.core.errors import check_range
from humanoid_push_envs.dynamics import lipm
from humanoid_push_envs.models.simple import simple_params


def lipm_walk_speed(speed: float, objective: str = "com", period: float = 0.35, lookahead: int = 3,
                    params: str = "thesis72", duration: float = 8.0, sim_dt: float = 0.01,
                    weights: dict[str, Any] | None = None) -> tuple[float, float]:
    """(mean forward, mean lateral) COM velocity (m/s) of PR-MPC walking at ``speed`` on the LIPM; ``weights``:
    PR-MPC weight overrides (``w_com``, ...)."""
    check_range("duration", duration, 1.0, 100.0)
    p = simple_params(params)
    cfg = PRMPCConfig(objective=objective, n_steps=lookahead, step_time=period, shift_time=0.0, **(weights or {}))
    mpcs = {s: PRMPC(cfg.replace(first_swing=s), params=p) for s in ("left", "right")}
    sysd = lipm(p).discretize(sim_dt)
    half = np.array([mpcs["left"].cfg.foot_half_length, mpcs["left"].cfg.foot_half_width])
    feet = {"left": np.array([0.0, p.stance_width / 2]), "right": np.array([0.0, -p.stance_width / 2])}
    X = lipm_state([0.0, 0.0], [speed, 0.0], [0.0, 0.0])
    swing, e, vel = "left", 0.0, []
    for _ in range(round(duration / sim_dt)):
        plan = mpcs[swing].plan(X, feet["left"], feet["right"], e, desired_velocity=(speed, 0.0))
        for ax in (0, 1):
            X[ax] = sysd.A @ X[ax] + (sysd.B @ np.atleast_1d(plan.cop_rate[0, ax])).ravel()
        e += sim_dt
        if e >= plan.touchdown_times[0] - 1e-9:
            feet[swing] = plan.footsteps[0].copy()
            X[:, 2] = np.clip(X[:, 2], feet[swing] - half, feet[swing] + half)
            swing, e = ("right" if swing == "left" else "left"), 0.0
        vel.append(X[:, 1].copy())
    v = np.array(vel[len(vel) // 2:])
    return float(v[:, 0].mean()), float(v[:, 1].mean())


def main() -> None:
    print("| objective | 0.2 m/s | 0.4 m/s | 0.6 m/s |")
    print("|---|---|---|---|")
    for objective, weights in (("com", {"w_com": 0.1}), ("capture_point", {})):
        cells = [f"{lipm_walk_speed(v, objective, weights=weights)[0]:.3f}" for v in (0.2, 0.4, 0.6)]
        print(f"| {objective} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
