"""A convex QP, its solution record, and the KKT residual that says how exact a solution is.

    minimize ½ xᵀHx + fᵀx   subject to   l ≤ A x ≤ u

Equality rows have l = u; a missing bound is ±inf. Dual variables y follow the convention shared by OSQP
and DAQP: H x + f + Aᵀ y = 0 at the optimum, y > 0 where the upper bound is active, y < 0 at the lower.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np

from humanoid_push_envs.core.errors import ConfigError, NumericalError


class QPStatus(enum.Enum):
    SOLVED = "solved"
    SOLVED_INACCURATE = "solved_inaccurate"
    MAX_ITER = "max_iter"
    PRIMAL_INFEASIBLE = "primal_infeasible"
    DUAL_INFEASIBLE = "dual_infeasible"
    NUMERICAL_ERROR = "numerical_error"


@dataclass
class QPProblem:
    """Dense problem data (``H`` symmetric positive semidefinite, n x n; ``A`` m x n)."""

    H: np.ndarray
    f: np.ndarray
    A: np.ndarray
    l: np.ndarray
    u: np.ndarray

    def __post_init__(self) -> None:
        self.H = np.asarray(self.H, dtype=float)
        self.f = np.asarray(self.f, dtype=float).ravel()
        n = self.f.shape[0]
        self.A = np.asarray(self.A, dtype=float).reshape(-1, n) if np.size(self.A) else np.zeros((0, n))
        m = self.A.shape[0]
        self.l = np.broadcast_to(np.asarray(self.l, dtype=float), (m,)).copy()
        self.u = np.broadcast_to(np.asarray(self.u, dtype=float), (m,)).copy()
        if self.H.shape != (n, n):
            raise ConfigError(f"QP H has shape {self.H.shape}; expected ({n}, {n}) to match f")
        for name in ("H", "f", "A"):
            if not np.all(np.isfinite(getattr(self, name))):
                raise ConfigError(f"QP {name} contains NaN or inf")
        if np.any(np.isnan(self.l)) or np.any(np.isnan(self.u)):
            raise ConfigError("QP bounds l, u contain NaN")
        if np.any(self.l > self.u):
            rows = np.flatnonzero(self.l > self.u)[:5].tolist()
            raise ConfigError(f"QP has l > u in rows {rows}")

    @classmethod
    def trusted(cls, H, f, A, l, u) -> QPProblem:
        """Build without validation, for internal callers whose data are finite and consistent by construction
        (the per-tick QPs of the controllers; validation costs more than a small solve)."""
        p = object.__new__(cls)
        p.H, p.f, p.A, p.l, p.u = H, f, A, l, u
        return p

    @property
    def n(self) -> int:
        return self.f.shape[0]

    @property
    def m(self) -> int:
        return self.A.shape[0]

    def objective(self, x: np.ndarray) -> float:
        return float(0.5 * x @ self.H @ x + self.f @ x)

    def kkt_residual(self, x: np.ndarray, y: np.ndarray) -> float:
        """Largest violation of the KKT conditions, each scaled by the size of its terms.

        Stationarity ‖Hx + f + Aᵀy‖∞, primal feasibility max(l − Ax, Ax − u, 0), dual sign (y ≥ 0 only where
        Ax reaches u, y ≤ 0 only where it reaches l) and complementarity |y|·gap.
        """
        Ax = self.A @ x
        scale = max(1.0, np.abs(self.H @ x).max(initial=0), np.abs(self.f).max(initial=0))
        stat = np.abs(self.H @ x + self.f + self.A.T @ y).max(initial=0.0) / scale
        if self.m == 0:
            return float(stat)
        prim = max(0.0, float(np.max(self.l - Ax)), float(np.max(Ax - self.u)))
        gap_u = np.where(np.isfinite(self.u), self.u - Ax, np.inf)
        gap_l = np.where(np.isfinite(self.l), Ax - self.l, np.inf)
        y_pos, y_neg = np.maximum(y, 0.0), np.maximum(-y, 0.0)
        # a zero multiplier on a missing bound contributes nothing (avoid 0 · inf = nan)
        comp_u = np.where(y_pos > 0, y_pos * np.minimum(gap_u, 1e300), 0.0)
        comp_l = np.where(y_neg > 0, y_neg * np.minimum(gap_l, 1e300), 0.0)
        comp = max(float(np.max(comp_u)), float(np.max(comp_l)))
        return float(max(stat, prim, comp / scale))


@dataclass
class QPResult:
    """Outcome of one solve. ``x`` is never NaN: when no solution was found it is the best iterate or zeros."""

    x: np.ndarray
    y: np.ndarray
    status: QPStatus
    objective: float
    iterations: int
    solve_time: float  # s, as reported by the solver
    backend: str
    problem: QPProblem | None = field(default=None, repr=False)

    @property
    def ok(self) -> bool:
        return self.status is QPStatus.SOLVED

    def raise_for_status(self) -> QPResult:
        if not self.ok:
            raise QPSolveError(self)
        return self


class QPSolveError(NumericalError):
    """A QP solve that did not reach SOLVED; ``.result`` carries the status and the problem."""

    def __init__(self, result: QPResult):
        self.result = result
        super().__init__(f"QP ({result.backend}) ended with status {result.status.value} after "
                         f"{result.iterations} iterations")
