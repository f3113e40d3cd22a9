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

    def _segment(self, t: float) -> tuple[int, float]:
        """Index k of the knot interval holding t (clamped to the plan) and the time into it (s)."""
        last = len(self.t) - 2
        k = min(max(int(np.searchsorted(self.t, t, side="right")) - 1, 0), last)
        t0, t1 = float(self.t[k]), float(self.t[k + 1])
        return k, min(max(float(t) - t0, 0.0), t1 - t0)

    def com_at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """COM position, velocity, acceleration at time t from the quintic spline through the knots
        (continuous position, velocity and acceleration). Clamped to the plan's time span.

        On each knot interval (length T, time s into it) the quintic matching position, velocity and acceleration
        at both knots, in its Hermite form: with u = s/T, the basis of
        (p0, v0, a0, p1, v1, a1) is (1 − h, T(u − 6u³ + 8u⁴ − 3u⁵), T²(u² − 3u³ + 3u⁴ − u⁵)/2, h,
        T(−4u³ + 7u⁴ − 3u⁵), T²(u³ − 2u⁴ + u⁵)/2), h = 10u³ − 15u⁴ + 6u⁵; scalars, then one (3 × 6)(6 × 2)
        product."""
        k, s = self._segment(t)
        T = float(self.t[k + 1] - self.t[k])
        u = s / T
        u2, u3 = u * u, u * u * u
        u4, u5 = u3 * u, u3 * u2
        T2 = T * T
        basis = np.array([
            [1 - 10 * u3 + 15 * u4 - 6 * u5, T * (u - 6 * u3 + 8 * u4 - 3 * u5),
             0.5 * T2 * (u2 - 3 * u3 + 3 * u4 - u5), 10 * u3 - 15 * u4 + 6 * u5, T * (-4 * u3 + 7 * u4 - 3 * u5),
             0.5 * T2 * (u3 - 2 * u4 + u5)],
            [(-30 * u2 + 60 * u3 - 30 * u4) / T, 1 - 18 * u2 + 32 * u3 - 15 * u4,
             T * (u - 4.5 * u2 + 6 * u3 - 2.5 * u4), (30 * u2 - 60 * u3 + 30 * u4) / T, -12 * u2 + 28 * u3 - 15 * u4,
             T * (1.5 * u2 - 4 * u3 + 2.5 * u4)],
            [(-60 * u + 180 * u2 - 120 * u3) / T2, (-36 * u + 96 * u2 - 60 * u3) / T, 1 - 9 * u + 18 * u2 - 10 * u3,
             (60 * u - 180 * u2 + 120 * u3) / T2, (-24 * u + 84 * u2 - 60 * u3) / T, 3 * u - 12 * u2 + 10 * u3]])
        ends = np.array([self.com[k], self.com_vel[k], self.com_acc[k], self.com[k + 1], self.com_vel[k + 1],
                         self.com_acc[k + 1]])
        pva = basis @ ends
        return pva[0], pva[1], pva[2]

    def cop_at(self, t: float) -> np.ndarray:
        """Planned COP at time t (piecewise linear: the COP rate is constant over a step)."""
        k, s = self._segment(t)
        return self.cop[k] + self.cop_rate[min(k, len(self.cop_rate) - 1)] * s

    def shifted(self, t: float) -> MPCPlan:
        """The same plan used from time t on (the PREVIOUS fallback)."""
        return MPCPlan(self.t, self.com, self.com_vel, self.com_acc, self.cop, self.cop_rate, self.footsteps,
                       self.footstep_feet, self.touchdown_times, PlanStatus.PREVIOUS, self.qp_status, self.cost,
                       0.0, self.strategy, dict(self.extras))
