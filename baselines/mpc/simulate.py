"""Closed-loop LIPM simulation of PR-MPC push recovery (Table 4.1's model column, Figs. 4.5 and 4.16).

The plant is the exact 2-D LIPM (Eq. 3.5) with an external force, the COP moving at the commanded rate and
held inside the *true* support polygon of the feet in contact (projected when the plan asks for more).
A step lands at its fixed touchdown time on the latest planned location. Protocol:

* the robot stands on parallel feet (``stance_width`` apart) with the COM over their midpoint, at rest;
* a push (``push_force`` N for ``push_duration`` s, or an initial velocity ``v0``) acts on the COM;
* until the capture point leaves the ankle region (``trigger`` = ``"capture_point"``; or at t = 0 with
  ``"immediate"``), the no-step PR-MPC (M = 0) balances; then the stepping manoeuvre starts;
* recovered: after ``duration`` the COM speed is below 5 cm/s with the capture point inside the support;
  fallen: the capture point is more than 5 cm outside the support with no steps left.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hpe_baselines.mpc.config import PRMPCConfig
from hpe_baselines.mpc.controller import PRMPC, lipm_state
from hpe_baselines.mpc.support import project, signed_distance, support_polygon
from hpe_baselines.simple_models.limits import bisect_velocity
from humanoid_push_envs.core.capture import capture_point
from humanoid_push_envs.core.errors import check_choice, check_range
from humanoid_push_envs.dynamics import lipm
from humanoid_push_envs.models.simple import SimpleModelParams, simple_params


@dataclass
class PushSim:
    recovered: bool
    t: np.ndarray
    com: np.ndarray
    com_vel: np.ndarray
    cop: np.ndarray
    footsteps: list = field(default_factory=list)  # (time, foot, (x, y)) per touchdown
    solves: int = 0
    non_optimal: int = 0


def simulate_push(cfg: PRMPCConfig, v0=(0.0, 0.0), push_force=(0.0, 0.0), push_duration: float = 0.1,
                  params: SimpleModelParams | str = "thesis72", duration: float = 3.0, sim_dt: float = 0.01,
                  trigger: str = "immediate", mpc: PRMPC | None = None, stand: PRMPC | None = None) -> PushSim:
    """Simulate one push; ``mpc``/``stand`` may be passed in to reuse their precomputed phases."""
    check_choice("trigger", trigger, ("immediate", "capture_point"))
    check_range("sim_dt", sim_dt, 1e-4, cfg.dt)
    params = simple_params(params)
    mpc = mpc or PRMPC(cfg, params=params)
    stand = stand or PRMPC(cfg.replace(n_steps=0), params=params)
    mpc.reset()
    hl, hw = mpc.cfg.foot_half_length, mpc.cfg.foot_half_width  # robot-derived when the config leaves them unset
    feet = {"left": np.array([0.0, params.stance_width / 2]), "right": np.array([0.0, -params.stance_width / 2])}
    sys = lipm(params).discretize(sim_dt)
    mass, omega = params.mass, params.omega
    X = lipm_state([0, 0], v0, [0, 0])
    t, t_start, plan, touched = 0.0, None if trigger == "capture_point" else 0.0, None, False
    pending = list(range(cfg.n_steps))
    next_foot = cfg.first_swing
    log = {"t": [], "com": [], "vel": [], "cop": []}
    out = PushSim(False, *(np.zeros(0) for _ in range(4)))
    n_ticks = int(round(duration / sim_dt))
    for _ in range(n_ticks):
        elapsed = None if t_start is None else t - t_start
        airborne = None
        if elapsed is not None and pending and elapsed >= cfg.shift_time - 1e-9:
            airborne = next_foot
        contact = [f for name, f in feet.items() if name != airborne]
        poly = support_polygon(contact, hl, hw)
        xi = capture_point(X[:, 0], X[:, 1], omega)
        if t_start is None and signed_distance(poly, xi) > 0:
            t_start, elapsed = t, 0.0
        if t_start is None or not pending:  # standing on both feet: the no-step PR-MPC, every tick
            plan, query = stand.plan(X, feet["left"], feet["right"]), sim_dt
            out.solves += 1
        else:
            prev = plan
            plan = mpc.update(X, feet["left"], feet["right"], elapsed=elapsed, touchdown=touched)
            query = elapsed + sim_dt
            out.solves += plan is not prev
        out.non_optimal += not plan.ok
        touched = False
        target = project(poly, plan.cop_at(query))
        u = (target - X[:, 2]) / sim_dt
        a_ext = (np.asarray(push_force, float) / mass) if t < push_duration - 1e-12 else np.zeros(2)
        for ax in (0, 1):  # exact LIPM step, the push as a constant acceleration over the tick
            X[ax] = sys.A @ X[ax] + sys.B[:, 0] * u[ax]
            X[ax, 0] += 0.5 * a_ext[ax] * sim_dt ** 2
            X[ax, 1] += a_ext[ax] * sim_dt
        t += sim_dt
        for k, v in zip(("t", "com", "vel", "cop"), (t, X[:, 0].copy(), X[:, 1].copy(), X[:, 2].copy())):
            log[k].append(v)
        if airborne and pending and (t - t_start) >= cfg.shift_time + (cfg.n_steps - len(pending) + 1) * \
                cfg.step_time - 1e-9:
            feet[airborne] = plan.footsteps[0].copy() if len(plan.footsteps) else feet[airborne]
            out.footsteps.append((t, airborne, feet[airborne].copy()))
            pending.pop(0)
            next_foot = "left" if airborne == "right" else "right"
            touched = True  # touchdown: replan in both modes
        if not pending or t_start is None:
            poly_now = support_polygon(list(feet.values()), hl, hw)
            if signed_distance(poly_now, capture_point(X[:, 0], X[:, 1], omega)) > 0.05 and (t_start is not None or
                                                                                  trigger == "immediate"):
                break
    out.t, out.com, out.com_vel, out.cop = (np.array(log[k]) for k in ("t", "com", "vel", "cop"))
    poly_now = support_polygon(list(feet.values()), hl, hw)
    xi = capture_point(X[:, 0], X[:, 1], omega)
    out.recovered = bool(len(out.t) == n_ticks and np.linalg.norm(X[:, 1]) < 0.05
                         and signed_distance(poly_now, xi) <= 0)
    return out


def max_recoverable(recovers, lo: float = 0.0, hi: float = 2.0, resolution: float = 0.005) -> float:
    """Largest value v in [lo, hi] with ``recovers(v)`` true, by bisection (assumes one threshold)."""
    if recovers(hi):
        return hi
    return bisect_velocity(lambda v: not recovers(v), lo, hi, resolution)


def max_impulse(cfg: PRMPCConfig, direction=(1.0, 0.0), params: SimpleModelParams | str = "thesis72", **kw) -> float:
    """Largest initial-velocity impulse m·v0 (N·s) PR-MPC recovers from (Table 4.1's model column)."""
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    params = simple_params(params)
    mpc, stand = PRMPC(cfg, params=params), PRMPC(cfg.replace(n_steps=0), params=params)
    ok = lambda v: simulate_push(cfg, v0=v * d, params=params, mpc=mpc, stand=stand, **kw).recovered
    return params.mass * max_recoverable(ok)
