"""The output of one PR-MPC solve: COP plan, COM trajectory (quintic splines, 4.3.3), footsteps, status."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np


class PlanStatus(enum.Enum):
    """How the plan was obtained.

    ``OPTIMAL``: the QP solved. ``SOFTENED``: the QP failed (infeasible or solver failure) and the plan
    comes from the softened problem (every inequality may be violated at a high quadratic price, DAQP soft
    constraints). ``PREVIOUS``: that failed too; the previous plan, shifted in time. ``HOLD``: no plan
    at all yet; hold the COP where it is (clipped to the support), footsteps at their references.
    """

    OPTIMAL = "optimal"
    SOFTENED = "softened"
    PREVIOUS = "previous"
    HOLD = "hold"


def quintic_coeffs(p0, v0, a0, p1, v1, a1, T):
    """Coefficients c0..c5 of the quintic with the given position, velocity, acceleration at 0 and T."""
    T2, T3 = T * T, T ** 3
    c0, c1, c2 = p0, v0, 0.5 * a0
    d0 = p1 - (c0 + c1 * T + c2 * T2)
    d1 = v1 - (c1 + 2 * c2 * T)
    d2 = a1 - 2 * c2
    c3 = (10 * d0 - 4 * d1 * T + 0.5 * d2 * T2) / T3
    c4 = (-15 * d0 + 7 * d1 * T - d2 * T2) / (T3 * T)
    c5 = (6 * d0 - 3 * d1 * T + 0.5 * d2 * T2) / (T3 * T2)
    return np.stack([c0, c1, c2, c3, c4, c5])


@dataclass
class MPCPlan:
    """One PR-MPC plan. Times are absolute (``t0`` = manoeuvre time of the solve); world frame, SI units.

    Attributes:
        t: knot times (N + 1,), s.
        com, com_vel, com_acc: COM position, velocity and acceleration at the knots (N + 1, 2).
        cop: planned COP at the knots (N + 1, 2); cop_rate: the QP inputs (N, 2) (m/s).
        footsteps: (K, 2) planned footstep locations; footstep_feet: which foot lands ("left"/"right");
        touchdown_times: (K,) absolute touchdown times.
        status: :class:`PlanStatus`; qp_status: the QP solver's status string; cost: objective value
            (constants included, comparable between strategies); strategy: name (multi-strategy only).
    """

    t: np.ndarray
    com: np.ndarray
    com_vel: np.ndarray
    com_acc: np.ndarray
    cop: np.ndarray
    cop_rate: np.ndarray
    footsteps: np.ndarray
    footstep_feet: tuple[str, ...]
    touchdown_times: np.ndarray
    status: PlanStatus
    qp_status: str
    cost: float
    solve_time: float = 0.0
    strategy: str = ""
    extras: dict = field(default_factory=dict, repr=False)

    @property
    def ok(self) -> bool:
        return self.status is PlanStatus.OPTIMAL

    def _segment(self, t: float):
        k = int(np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self.t) - 2))
        return k, float(np.clip(t - self.t[k], 0.0, self.t[k + 1] - self.t[k]))

    def com_at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """COM position, velocity, acceleration at time t from the quintic spline through the knots
        (continuous position, velocity and acceleration). Clamped to the plan's time span."""
        k, s = self._segment(t)
        T = self.t[k + 1] - self.t[k]
        c = quintic_coeffs(self.com[k], self.com_vel[k], self.com_acc[k], self.com[k + 1], self.com_vel[k + 1],
                           self.com_acc[k + 1], T)
        pw = np.array([1, s, s ** 2, s ** 3, s ** 4, s ** 5])
        dpw = np.array([0, 1, 2 * s, 3 * s ** 2, 4 * s ** 3, 5 * s ** 4])
        ddpw = np.array([0, 0, 2, 6 * s, 12 * s ** 2, 20 * s ** 3])
        return pw @ c, dpw @ c, ddpw @ c

    def cop_at(self, t: float) -> np.ndarray:
        """Planned COP at time t (piecewise linear: the COP rate is constant over a step)."""
        k, s = self._segment(t)
        return self.cop[k] + self.cop_rate[min(k, len(self.cop_rate) - 1)] * s

    def shifted(self, t: float) -> MPCPlan:
        """The same plan used from time t on (the PREVIOUS fallback)."""
        return MPCPlan(self.t, self.com, self.com_vel, self.com_acc, self.cop, self.cop_rate, self.footsteps,
                       self.footstep_feet, self.touchdown_times, PlanStatus.PREVIOUS, self.qp_status, self.cost,
                       0.0, self.strategy, dict(self.extras))
