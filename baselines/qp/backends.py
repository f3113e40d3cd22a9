"""QP backends behind one interface: DAQP (dense active set, exact) and OSQP (ADMM, sparse).

Every solve returns a :class:`QPResult` with a status; "solved inaccurate", the iteration limit and
infeasibility are reported as such, never as success. OSQP runs with tight tolerances and polishing by
default, because the LIPM QPs of PR-MPC are ill-conditioned (the cost is nearly flat along the footsteps)
and OSQP's default 1e-3 tolerances leave errors of decimetres there.
"""

from __future__ import annotations

import time

import numpy as np

from baselines.qp.problem import QPProblem, QPResult, QPStatus
from humanoid_push_envs.errors import ConfigError

_DAQP_STATUS = {1: QPStatus.SOLVED, 2: QPStatus.SOLVED, -1: QPStatus.PRIMAL_INFEASIBLE,
                -2: QPStatus.NUMERICAL_ERROR, -3: QPStatus.DUAL_INFEASIBLE, -4: QPStatus.MAX_ITER,
                -5: QPStatus.DUAL_INFEASIBLE, -6: QPStatus.NUMERICAL_ERROR}

#: OSQP settings used unless overridden (OSQP 1.x names: polishing, warm_starting).
OSQP_DEFAULTS = dict(verbose=False, eps_abs=1e-9, eps_rel=1e-9, eps_prim_inf=1e-9, eps_dual_inf=1e-9,
                     max_iter=200_000, polishing=True, polish_refine_iter=10, scaling=25, adaptive_rho=True,
                     warm_starting=True)


class DaqpSolver:
    """Dense active-set solver (DAQP). Warm-started from the previous active set when the size is unchanged."""

    name = "daqp"

    def __init__(self, **settings):
        import daqp  # noqa: F401  (import error surfaces at construction)

        self.settings = {"iter_limit": 10_000, **settings}
        self._lam: np.ndarray | None = None

    def solve(self, p: QPProblem) -> QPResult:
        import daqp

        m = p.m
        A = p.A if m else np.zeros((1, p.n))
        u = np.where(np.isfinite(p.u), p.u, 1e30) if m else np.array([1e30])
        lo = np.where(np.isfinite(p.l), p.l, -1e30) if m else np.array([-1e30])
        sense = np.where(p.l == p.u, 5, 0).astype(np.int32) if m else np.zeros(1, np.int32)
        kwargs = dict(self.settings)
        if self._lam is not None and self._lam.shape[0] == A.shape[0]:
            kwargs["dual_start"] = self._lam
        t0 = time.perf_counter()
        x, fval, flag, info = daqp.solve(np.ascontiguousarray(p.H), p.f, np.ascontiguousarray(A), u, lo, sense,
                                         **kwargs)
        elapsed = time.perf_counter() - t0
        status = _DAQP_STATUS.get(int(flag), QPStatus.NUMERICAL_ERROR)
        x = np.asarray(x, dtype=float)
        lam = np.asarray(info["lam"], dtype=float)[:m] if m else np.zeros(0)
        if status is not QPStatus.SOLVED or not np.all(np.isfinite(x)):
            status = status if status is not QPStatus.SOLVED else QPStatus.NUMERICAL_ERROR
            x = np.where(np.isfinite(x), x, 0.0)
            self._lam = None
        else:
            self._lam = lam if m else None
        return QPResult(x=x, y=np.nan_to_num(lam), status=status, objective=p.objective(x),
                        iterations=int(info.get("iterations", 0)), solve_time=elapsed, backend=self.name, problem=p)


class OsqpSolver:
    """OSQP with a fixed sparsity pattern: the first solve sets up, later solves of same-shaped problems update
    the numeric values only (and warm-start)."""

    name = "osqp"

    def __init__(self, **settings):
        import osqp  # noqa: F401

        self.settings = {**OSQP_DEFAULTS, **settings}
        self._solver = None
        self._shape = None

    def solve(self, p: QPProblem) -> QPResult:
        import osqp
        import scipy.sparse as sp

        # Dense data as a fully populated pattern (explicit zeros kept), so every update keeps the pattern.
        H_triu = np.triu(p.H)
        rows, cols = np.triu_indices(p.n)
        P = sp.csc_matrix((H_triu[rows, cols], (rows, cols)), shape=(p.n, p.n))
        Ar, Ac = np.indices(p.A.shape)
        A = sp.csc_matrix((p.A.ravel(), (Ar.ravel(), Ac.ravel())), shape=p.A.shape)
        P.sort_indices()
        A.sort_indices()
        l = np.where(np.isfinite(p.l), p.l, -np.inf)
        u = np.where(np.isfinite(p.u), p.u, np.inf)
        shape = (p.n, p.m)
        t0 = time.perf_counter()
        if self._solver is None or self._shape != shape:
            self._solver = osqp.OSQP()
            self._solver.setup(P, p.f, A, l, u, **self.settings)
            self._shape = shape
        else:
            self._solver.update(q=p.f, l=l, u=u, Px=P.data, Ax=A.data)
        res = self._solver.solve(raise_error=False)
        elapsed = time.perf_counter() - t0
        val = osqp.SolverStatus
        sv = res.info.status_val
        status = {val.OSQP_SOLVED: QPStatus.SOLVED, val.OSQP_SOLVED_INACCURATE: QPStatus.SOLVED_INACCURATE,
                  val.OSQP_MAX_ITER_REACHED: QPStatus.MAX_ITER, val.OSQP_PRIMAL_INFEASIBLE: QPStatus.PRIMAL_INFEASIBLE,
                  val.OSQP_PRIMAL_INFEASIBLE_INACCURATE: QPStatus.PRIMAL_INFEASIBLE,
                  val.OSQP_DUAL_INFEASIBLE: QPStatus.DUAL_INFEASIBLE,
                  val.OSQP_DUAL_INFEASIBLE_INACCURATE: QPStatus.DUAL_INFEASIBLE,
                  }.get(sv, QPStatus.NUMERICAL_ERROR)
        x = np.asarray(res.x, dtype=float) if res.x is not None else np.zeros(p.n)
        y = np.asarray(res.y, dtype=float) if res.y is not None else np.zeros(p.m)
        if not np.all(np.isfinite(x)):
            x, status = np.where(np.isfinite(x), x, 0.0), (QPStatus.NUMERICAL_ERROR if status is QPStatus.SOLVED
                                                          else status)
        return QPResult(x=x, y=np.nan_to_num(y), status=status, objective=p.objective(x),
                        iterations=int(res.info.iter), solve_time=elapsed, backend=self.name, problem=p)


BACKENDS = {"daqp": DaqpSolver, "osqp": OsqpSolver}
#: Chosen by measurement (benchmarks/bench_qp.py): exact and fastest on the project's small dense QPs.
DEFAULT_BACKEND = "daqp"


def make_solver(backend: str = DEFAULT_BACKEND, **settings):
    """A persistent solver (keeps warm-start state and, for OSQP, its factorization pattern)."""
    if backend not in BACKENDS:
        raise ConfigError(f"QP backend={backend!r} is unknown; choose one of {sorted(BACKENDS)}")
    return BACKENDS[backend](**settings)


def solve_qp(H, f, A=None, l=None, u=None, backend: str = DEFAULT_BACKEND, **settings) -> QPResult:
    """One-shot solve of ½xᵀHx + fᵀx s.t. l ≤ Ax ≤ u. Check ``result.ok`` (or call ``raise_for_status``)."""
    f = np.asarray(f, dtype=float)
    if A is None:
        A, l, u = np.zeros((0, f.shape[0])), np.zeros(0), np.zeros(0)
    A = np.asarray(A, dtype=float)
    m = A.shape[0] if A.ndim == 2 else 0
    l = np.full(m, -np.inf) if l is None else l
    u = np.full(m, np.inf) if u is None else u
    return make_solver(backend, **settings).solve(QPProblem(H, f, A, l, u))
