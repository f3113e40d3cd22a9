"""Closed-loop simulations that check the analytic stability regions (thesis Figs. 3.5-3.9).

Each ``*_falls`` function simulates one initial state (x, ẋ) — the state right after an impulsive push,
flywheel at rest — and reports whether the system fell: the COM left ``fall_distance`` of the ankle (or the
pendulum tilted past the matching angle) within ``duration``.
"""

from __future__ import annotations

import math

import numpy as np

from hpe_baselines.simple_models.controllers import BangBangFlywheel, FlywheelMPC, cop_feedback
from humanoid_push_envs.dynamics import flywheel_limit_clip, lipm_flywheel
from humanoid_push_envs.models.simple import SimpleModelParams


def pendulum_pd_falls(p: SimpleModelParams, x0: float, xd0: float, duration: float = 5.0, dt: float = 5e-4,
                      fall_distance: float = 0.5, gain: float = 3.0) -> bool:
    """Nonlinear single inverted pendulum (point mass m on a massless leg of length L = z0) with a saturated
    PD ankle (Fig. 3.5): m L² θ̈ = m g L sin θ − τ, τ = clip(K_p θ + K_d θ̇, m g δ⁻, m g δ⁺), where
    K_p = k m g L and K_d = k m g L / ω (the linearization of the capture-point law x_c = k ξ). RK4.
    """
    L, g, m = p.com_height, p.gravity, p.mass
    kp, kd = gain * m * g * L, gain * m * g * L / p.omega
    lo, hi = m * g * p.foot_back, m * g * p.foot_front

    def f(th, thd):
        tau = min(hi, max(lo, kp * th + kd * thd))
        return thd, (m * g * L * math.sin(th) - tau) / (m * L * L)

    th = math.asin(max(-1.0, min(1.0, x0 / L)))
    thd = xd0 / (L * math.cos(th))
    limit = math.asin(min(1.0, fall_distance / L))
    for _ in range(int(duration / dt)):
        k1 = f(th, thd)
        k2 = f(th + 0.5 * dt * k1[0], thd + 0.5 * dt * k1[1])
        k3 = f(th + 0.5 * dt * k2[0], thd + 0.5 * dt * k2[1])
        k4 = f(th + dt * k3[0], thd + dt * k3[1])
        th += dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        thd += dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        if abs(th) > limit:
            return True
    return False


def _flywheel_rollout(p: SimpleModelParams, x0: float, xd0: float, policy, duration: float, dt: float,
                      fall_distance: float, record: bool = False):
    """Simulate the LIPM + flywheel (Eq. 3.27 form) under ``policy(t, X) -> (cop, tau)``, exact ZOH."""
    sys = lipm_flywheel(p, cop_input=True).discretize(dt)
    X = np.array([x0, 0.0, xd0, 0.0])
    traj = [np.concatenate([[0.0], X, [0.0, 0.0]])] if record else None
    for k in range(int(round(duration / dt))):
        t = k * dt
        cop, tau = policy(t, X)
        X = sys.A @ X + sys.B @ np.array([cop, tau])
        X[1], X[3] = flywheel_limit_clip(p, X[1], X[3])
        if record:
            traj.append(np.concatenate([[t + dt], X, [cop, tau]]))
        if abs(X[0]) > fall_distance:
            return (True, np.array(traj)) if record else True
    return (False, np.array(traj)) if record else False


def flywheel_bang_bang_falls(p: SimpleModelParams, x0: float, xd0: float, duration: float = 5.0,
                             dt: float = 1e-3, fall_distance: float = 0.5, record: bool = False):
    """LIPM + flywheel under bang-bang CMP balancing then COP balancing (Figs. 3.6-3.7)."""
    ctrl = BangBangFlywheel(p)
    return _flywheel_rollout(p, x0, xd0, lambda t, X: ctrl(t, X[0], X[2]), duration, dt, fall_distance, record)


def flywheel_mpc_falls(p: SimpleModelParams, x0: float, xd0: float, duration: float = 3.0,
                       fall_distance: float = 0.5, record: bool = False, mpc: FlywheelMPC | None = None):
    """LIPM + flywheel under the receding-horizon optimal control of Eqs. (3.27)-(3.28) (Figs. 3.8-3.9),
    re-solved every 0.02 s."""
    mpc = mpc or FlywheelMPC(p)
    return _flywheel_rollout(p, x0, xd0, lambda t, X: mpc(X), duration, mpc.dt, fall_distance, record)


def cop_balancing_falls(p: SimpleModelParams, x0: float, xd0: float, duration: float = 5.0, dt: float = 1e-3,
                        fall_distance: float = 0.5) -> bool:
    """LIPM under the capture-point COP law alone (the linear model of Fig. 3.4's region)."""
    return _flywheel_rollout(p, x0, xd0, lambda t, X: (cop_feedback(p, X[0], X[2]), 0.0), duration, dt,
                             fall_distance)


def agreement(predicted: np.ndarray, fell: np.ndarray) -> float:
    """Fraction of grid points where the analytic region (stable) predicted the outcome (no fall)."""
    return float(np.mean(np.asarray(predicted) == ~np.asarray(fell)))
