"""The thesis's PR-MPC examples as data: Table 4.1 (model column), Figs. 4.5, 4.9, 4.11, 4.12, 4.13, 4.16.

Shared set-up: thesis72 (72 kg, COM 1.0 m), feet 0.20 × 0.10 m, 0.25 m apart, shift 0.1 s, step 0.4 s,
maximum stance width 0.5 m, N = 30 at 0.05 s.
"""

from __future__ import annotations

import numpy as np

from hpe_baselines.mpc.config import PRMPCConfig
from hpe_baselines.mpc.controller import PRMPC, lipm_state
from hpe_baselines.mpc.multi_strategy import MultiStrategyPRMPC
from hpe_baselines.mpc.simulate import max_impulse, max_recoverable, simulate_push
from humanoid_push_envs.dynamics import lipm_force
from humanoid_push_envs.models.simple import SimpleModelParams, simple_params

#: The thesis's robot (72 kg, COM 1.0 m), derived from the ``"thesis72"`` robot description.
THESIS72 = simple_params("thesis72")
LEFT, RIGHT = (0.0, THESIS72.stance_width / 2), (0.0, -THESIS72.stance_width / 2)
#: Fig. 4.10: the left foot 5 cm ahead of the right one.
SKEW_LEFT, SKEW_RIGHT = (0.025, THESIS72.stance_width / 2), (-0.025, -THESIS72.stance_width / 2)


def table_4_1(cfg: PRMPCConfig | None = None, params: SimpleModelParams = THESIS72) -> dict[str, dict[str, float]]:
    """Largest forward initial-velocity impulse (N·s) recovered by 1- and 2-step PR-MPC in closed loop,
    with continuous re-optimization and with replanning at touchdown only."""
    cfg = cfg or PRMPCConfig()
    out = {}
    for M in (1, 2):
        out[f"{M}-step"] = {rp: round(max_impulse(cfg.replace(n_steps=M, replan=rp), params=params, duration=4.0), 1)
                            for rp in ("every_tick", "touchdown")}
    return out


def fig_4_5(cfg: PRMPCConfig | None = None, params: SimpleModelParams = THESIS72) -> dict[str, dict[str, float]]:
    """Largest forward push force (N, over 0.1 s) recovered with and without continuous re-optimization.

    The push is not known to the planner: the robot balances without stepping until the capture point
    leaves the support, then starts the stepping manoeuvre while the push may still be acting.
    """
    cfg = cfg or PRMPCConfig()
    out = {}
    for M in (1, 2):
        row = {}
        for rp in ("every_tick", "touchdown"):
            c = cfg.replace(n_steps=M, replan=rp)
            mpc, stand = PRMPC(c, params=params), PRMPC(c.replace(n_steps=0), params=params)

            def ok(force, c=c, mpc=mpc, stand=stand):
                return simulate_push(c, push_force=(force, 0.0), push_duration=0.1, params=params, duration=4.0,
                                     trigger="capture_point", mpc=mpc, stand=stand).recovered

            row[rp] = round(max_recoverable(ok, 0.0, 800.0, resolution=2.0), 0)
        out[f"{M}-step"] = row
    return out


def strategy_map(skewed: bool = False, xs=None, xds=None, cfg: PRMPCConfig | None = None):
    """(xs, xds, names) of Fig. 4.9 (parallel feet) or Fig. 4.11 (5 cm skew)."""
    xs = np.linspace(-0.2, 0.2, 21) if xs is None else np.asarray(xs)
    xds = np.linspace(-1.0, 1.0, 21) if xds is None else np.asarray(xds)
    left, right = (SKEW_LEFT, SKEW_RIGHT) if skewed else (LEFT, RIGHT)
    return xs, xds, MultiStrategyPRMPC(cfg).strategy_map(xs, xds, left, right)


def sinusoid_disturbance(cfg: PRMPCConfig, force: float = 30.0, period: float = 1.0, mass: float = THESIS72.mass):
    """Fig. 4.12's assumed lateral force, as accelerations at the knots (N × 2, m/s²)."""
    t = cfg.dt * np.arange(cfg.horizon_steps)
    w = np.zeros((cfg.horizon_steps, 2))
    w[:, 1] = force / mass * np.sin(2 * np.pi * t / period)
    return w


def fig_4_12(force: float = 30.0, period: float = 1.0):
    """Standing (M = 0) plan under an assumed sinusoidal side force: (plan, disturbance)."""
    cfg = PRMPCConfig(n_steps=0)
    w = sinusoid_disturbance(cfg, force, period)
    return PRMPC(cfg).plan(lipm_state([0, 0], [0, 0], [0, 0]), LEFT, RIGHT, disturbance=w), w


def fig_4_13(force: float = -40.0):
    """One-step plans without and with an assumed constant side force (N, +y = left): (plain, perturbed)."""
    cfg = PRMPCConfig(n_steps=1, first_swing="right")
    mpc = PRMPC(cfg)
    X = lipm_state([0, 0], [0, 0], [0, 0])
    w = np.zeros((cfg.horizon_steps, 2))
    w[:, 1] = force / THESIS72.mass
    return mpc.plan(X, LEFT, RIGHT), mpc.plan(X, LEFT, RIGHT, disturbance=w)


def fig_4_16(velocities=None, forces=None):
    """Forward step distance (m) planned by one-step PR-MPC on the LIPM + constant force model (Eq. 3.8),
    over initial forward velocity (m/s) and constant forward force (N): (velocities, forces, distance)."""
    velocities = np.linspace(0.0, 0.8, 33) if velocities is None else np.asarray(velocities)
    forces = np.array([0.0, 20.0, 40.0]) if forces is None else np.asarray(forces)
    mpc = PRMPC(PRMPCConfig(n_steps=1), model=lipm_force(THESIS72))
    dist = np.zeros((len(forces), len(velocities)))
    for i, f in enumerate(forces):
        for j, v in enumerate(velocities):
            X = np.array([[0.0, v, 0.0, f / THESIS72.mass], [0.0, 0.0, 0.0, 0.0]])
            dist[i, j] = mpc.plan(X, LEFT, RIGHT).footsteps[0, 0] - RIGHT[0]
    return velocities, forces, dist
