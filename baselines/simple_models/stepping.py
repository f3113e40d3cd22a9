"""Stepping models (thesis 3.4): LIPM capture steps (3.29-3.34) and Hofmann stepping with impact losses
(3.35-3.39)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.models.simple import SimpleModelParams


def lipm_trajectory(omega: float, x0: float, xd0: float, x_p: float, t):
    """COM state under a fixed COP x_p, Eq. (3.14): x(t) = x_p + (x0 − x_p) cosh ωt + (ẋ0/ω) sinh ωt."""
    t = np.asarray(t, dtype=float)
    c, s = np.cosh(omega * t), np.sinh(omega * t)
    return x_p + (x0 - x_p) * c + xd0 / omega * s, (x0 - x_p) * omega * s + xd0 * c


@dataclass(frozen=True)
class CaptureStep:
    """A LIPM capture step: the swing foot lands at x_C (relative to the stance foot) at time T_C."""

    x_step: float  # x_C (m)
    y_step: float  # y_C (m), lateral, relative to the stance foot
    time: float  # T_C (s)
    x2: float  # COM at impact (m)
    xd2: float  # COM speed at impact (m/s)
    y2: float
    yd2: float


def capture_step(p: SimpleModelParams, x1: float, xd1: float, y1: float = 0.0, yd1: float = 0.0,
                 x_p: float | None = None, y_p: float = 0.0) -> CaptureStep:
    """Sagittal capture step x_C = 2 x₂ (Eqs. 3.29-3.32), its time T_C by root finding, and the lateral step
    y_C (3.33-3.34) so that the return step ends at the home pose, feet W apart.

    The stance foot is at the origin; the COP is held at ``x_p`` (default the toe δ⁺) and ``y_p`` until T_C.
    """
    w = p.omega
    x_p = p.foot_front if x_p is None else x_p
    if x_p <= 0:
        raise ConfigError(f"x_p={x_p} must be in front of the stance ankle (> 0) for a forward capture step")
    x2 = x1 + (xd1 ** 2 - w ** 2 * x1 ** 2) / (2 * w ** 2 * x_p)  # Eq. (3.31)
    if x2 <= max(x1, 0.0) or xd1 <= 0:
        raise ConfigError(f"no forward capture step from (x, ẋ) = ({x1}, {xd1}): the COM is not moving past "
                          "the stance foot")

    # T_C: when the LIPM trajectory under x_p reaches x2 (where also ẋ = ω x2 by construction).
    def gap(t):
        return float(lipm_trajectory(w, x1, xd1, x_p, t)[0]) - x2

    hi = 0.05
    while gap(hi) < 0:
        hi *= 2
        if hi > 60:
            raise ConfigError("capture step time not found within 60 s")
    t_c = brentq(gap, 0.0, hi, xtol=1e-12) if gap(0.0) < 0 else 0.0
    x2_t, xd2 = lipm_trajectory(w, x1, xd1, x_p, t_c)
    y2, yd2 = lipm_trajectory(w, y1, yd1, y_p, t_c)
    sign = 1.0 if (yd2 + w * y2) >= 0 else -1.0
    y_c = float(y2 + sign / w * math.sqrt(yd2 ** 2 + w ** 2 * (p.stance_width / 2) ** 2))
    return CaptureStep(x_step=2 * x2, y_step=y_c, time=float(t_c), x2=float(x2_t), xd2=float(xd2), y2=float(y2),
                       yd2=float(yd2))


def max_velocity_one_step(p: SimpleModelParams, max_step: float, x_p: float | None = None) -> float:
    """Largest initial speed (from x = 0) whose LIPM capture step x_C = 2 x₂ stays within ``max_step``:
    x₂ = ẋ²/(2 ω² x_p) ≤ max_step / 2 (Eq. 3.31 with x₁ = 0)."""
    x_p = p.foot_front if x_p is None else x_p
    return math.sqrt(max_step * p.omega ** 2 * x_p)


# --- Hofmann stepping -------------------------------------------------------------------------------------

@dataclass(frozen=True)
class HofmannStep:
    """The optimal step after a push (Eq. 3.39) and the range of steps that still end in a stable state."""

    v0: float  # initial horizontal speed at θ = 0 (m/s)
    theta: float  # stance-leg angle at impact (rad)
    distance: float  # step distance 2 L sin θ (m)
    v_before: float  # horizontal speed just before impact (m/s)
    v_after: float  # just after (m/s), Eq. (3.37)
    stable_range: tuple[float, float]  # step distances giving a COP-stable post-impact state (m)


def _theta_dot(p: SimpleModelParams, v0: float, theta):
    """Pendulum speed from energy conservation: θ̇² = (v0/L)² + 2 (g/L)(1 − cos θ) (no ankle torque)."""
    L = p.com_height
    return np.sqrt((v0 / L) ** 2 + 2 * p.gravity / L * (1 - np.cos(theta)))


def _post_impact(p: SimpleModelParams, v0: float, theta):
    """Post-impact position (relative to the new foot), speed, and ω after the vertical speed is absorbed."""
    L = p.com_height
    td = _theta_dot(p, v0, theta)
    v_before = L * np.cos(theta) * td
    v_after = v_before - L * td * np.sin(theta) * np.tan(theta)  # Eq. (3.37): Δv_x = L θ̇ sin θ tan θ
    x_after = -L * np.sin(theta)
    omega = np.sqrt(p.gravity / (L * np.cos(theta)))
    return x_after, v_before, v_after, omega


def hofmann_step(p: SimpleModelParams, v0: float, margin: float = 0.0) -> HofmannStep:
    """Optimal step distance for an initial speed ``v0``: the impact state lands on v⁺ + x ω = 0 (3.38),
    i.e. θ̇ = ω₀ sin θ cos^{1/2}θ / cos 2θ (3.39), intersected with the pendulum's energy curve.

    ``stable_range`` is the interval of step distances whose post-impact capture point lies inside
    [δ⁻ − margin, δ⁺ + margin] (``margin`` = the CMP margin to allow the hip strategy after the step).
    """
    if not v0 > 0:
        raise ConfigError(f"v0={v0} must be > 0")
    L, w0 = p.com_height, p.omega

    def optimal_gap(th):
        return _theta_dot(p, v0, th) - w0 * math.sin(th) * math.sqrt(math.cos(th)) / math.cos(2 * th)

    upper = math.pi / 4 - 1e-9  # cos 2θ > 0
    theta = brentq(optimal_gap, 1e-9, upper, xtol=1e-13)
    x_a, v_b, v_a, _ = _post_impact(p, v0, theta)

    def xi(th):
        xa, _, va, om = _post_impact(p, v0, th)
        return float(xa + va / om)

    lo_edge, hi_edge = p.foot_back - margin, p.foot_front + margin
    grid = np.linspace(1e-6, upper, 4001)
    vals = np.array([xi(t) for t in grid])
    inside = (vals > lo_edge) & (vals < hi_edge)
    if inside.any():
        idx = np.flatnonzero(inside)
        a, b = idx[0], idx[-1]
        th_lo = brentq(lambda t: xi(t) - hi_edge, grid[a - 1], grid[a]) if a > 0 else grid[0]
        th_hi = brentq(lambda t: xi(t) - lo_edge, grid[b], grid[b + 1]) if b + 1 < len(grid) else grid[-1]
        rng = (2 * L * math.sin(th_lo), 2 * L * math.sin(th_hi))
    else:
        rng = (float("nan"), float("nan"))
    return HofmannStep(v0=v0, theta=theta, distance=2 * L * math.sin(theta), v_before=float(v_b),
                       v_after=float(v_a), stable_range=rng)
