"""QP backends behind one interface: DAQP (dense active set, exact) and OSQP (ADMM, sparse).

Every solve returns a :class:`QPResult` with a status; "solved inaccurate", the iteration limit and
infeasibility are reported as such, never as success. OSQP runs with tight tolerances and polishing by
default, because the LIPM QPs of PR-MPC are ill-conditioned (the cost is nearly flat along the footsteps)
and OSQP's default 1e-3 tolerances leave errors of decimetres there.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from scipy.linalg.lapack import dposv

from hpe_baselines.qp.problem import QPProblem, QPResult, QPStatus
from humanoid_push_envs.core.errors import ConfigError

_DAQP_STATUS = {1: QPStatus.SOLVED, 2: QPStatus.SOLVED, -1: QPStatus.PRIMAL_INFEASIBLE,
                -2: QPStatus.NUMERICAL_ERROR, -3: QPStatus.DUAL_INFEASIBLE, -4: QPStatus.MAX_ITER,
                -5: QPStatus.DUAL_INFEASIBLE, -6: QPStatus.NUMERICAL_ERROR}
_INF = 1e30  # DAQP's infinity: bounds beyond it are clipped to it

#: OSQP settings used unless overridden (OSQP 1.x names: polishing, warm_starting). ADMM reaches 1e-6
#: quickly; the exact answer then comes from an active-set refinement (:func:`refine_active_set`), because
#: on these ill-conditioned QPs (cond(H) ~ 1e10) OSQP's own polishing often fails and tighter tolerances
#: cost 10^4-10^5 iterations.
OSQP_DEFAULTS = dict(verbose=False, eps_abs=1e-6, eps_rel=1e-6, eps_prim_inf=1e-7, eps_dual_inf=1e-7,
                     max_iter=100_000, polishing=True, polish_refine_iter=10, scaling=25, adaptive_rho=True,
                     warm_starting=True)
#: KKT residual accepted as exact after refinement.
EXACT_KKT = 1e-9


def refine_active_set(p: QPProblem, x: np.ndarray, y: np.ndarray, max_iter: int = 20
                      ) -> tuple[np.ndarray, np.ndarray] | None:
    """Primal-dual active-set iterations from an approximate solution; the exact (x, y) or None.

    The initial working set is the rows whose bound the iterate touches (or whose dual is clearly non-zero);
    each iteration solves the equality-constrained KKT system, adds violated rows and drops rows whose
    multiplier has the wrong sign.
    """
    Ax = p.A @ x
    scale = max(1.0, float(np.abs(Ax).max(initial=0)))
    tol = 1e-6 * scale
    upper = (np.abs(Ax - p.u) <= tol) | (y > 1e-9)
    lower = (np.abs(Ax - p.l) <= tol) | (y < -1e-9)
    eq = p.l == p.u
    for _ in range(max_iter):
        work_u, work_l = (upper & ~lower) | eq, lower & ~upper & ~eq
        rows = np.flatnonzero(work_u | work_l)
        b = np.where(work_u, p.u, p.l)[rows]
        Aa = p.A[rows]
        k = rows.size
        K = np.zeros((p.n + k, p.n + k))
        K[:p.n, :p.n], K[:p.n, p.n:], K[p.n:, :p.n] = p.H, Aa.T, Aa
        rhs = np.concatenate([-p.f, b])
        try:
            sol = np.linalg.solve(K, rhs)
        except np.linalg.LinAlgError:  # degenerate working set (dependent active rows): min-norm multipliers
            sol = np.linalg.lstsq(K, rhs, rcond=None)[0]
        xs = sol[:p.n]
        ys = np.zeros(p.m)
        ys[rows] = sol[p.n:]
        Ax = p.A @ xs
        viol_u, viol_l = Ax > p.u + tol * 1e-3, Ax < p.l - tol * 1e-3
        wrong = (work_u & ~eq & (ys < -1e-12)) | (work_l & (ys > 1e-12))
        if not (viol_u.any() or viol_l.any() or wrong.any()):
            return xs, ys
        upper = (work_u | viol_u) & ~(wrong & work_u)
        lower = (work_l | viol_l) & ~(wrong & work_l)
    return None


class DaqpSolver:
    """Dense active-set solver (DAQP). Warm-started from the previous active set when the size is unchanged.

    Args:
        soft_inequalities: make every inequality row soft (DAQP's soft-constraint sense): a violation costs
            ``soft_penalty``⁻¹ · violation² instead of making the QP infeasible; equalities stay hard. The
            "softened" retry of PR-MPC uses this.
        soft_penalty: DAQP's ``rho_soft`` (smaller = stiffer), used with ``soft_inequalities``.
        unconstrained_first: first solve H x = −f by Cholesky (LAPACK ``dposv``); when that x satisfies every
            row to 1e-12 it is the QP's solution (H positive definite: the minimizer is unique), returned with
            ``iterations=0`` and zero multipliers, and DAQP is not called. For QPs whose rows bind on few solves
            (the IK's joint limits, Eq. 7.8); an H that is not positive definite goes to DAQP.
        settings: other DAQP settings (``iter_limit``, …).
    """

    name = "daqp"
    _HARD, _EQUALITY, _SOFT = np.int32(0), np.int32(5), np.int32(8)  # DAQP constraint sense codes (int32 arrays)

    def __init__(self, soft_inequalities: bool = False, soft_penalty: float = 1e-8, unconstrained_first: bool = False,
                 **settings):
        import daqp  # import error surfaces at construction

        self._daqp = daqp
        self.unconstrained_first = unconstrained_first
        self.settings = {"iter_limit": 10_000, **settings}
        self._inequality_sense = self._SOFT if soft_inequalities else self._HARD
        if soft_inequalities:
            self.settings["rho_soft"] = soft_penalty
        self._lam: np.ndarray | None = None

    def solve(self, p: QPProblem) -> QPResult:
        m = p.m
        if self.unconstrained_first and m:
            t0 = time.perf_counter()
            _, x, info = dposv(p.H, -p.f)
            if info == 0 and np.isfinite(x).all():
                Ax = p.A @ x
                if (Ax <= p.u + 1e-12).all() and (Ax >= p.l - 1e-12).all():
                    return QPResult(x=x, y=np.zeros(m), status=QPStatus.SOLVED, objective=p.objective(x), iterations=0,
                                    solve_time=time.perf_counter() - t0, backend=self.name, problem=p)
        if m:
            A = p.A
            u = np.minimum(np.maximum(p.u, -_INF), _INF)  # DAQP's infinity
            lo = np.minimum(np.maximum(p.l, -_INF), _INF)
            sense = np.where(p.l == p.u, self._EQUALITY, self._inequality_sense)
        else:
            A, u, lo, sense = np.zeros((1, p.n)), np.array([_INF]), np.array([-_INF]), np.zeros(1, np.int32)
        kwargs = self.settings
        if self._lam is not None and self._lam.shape[0] == A.shape[0]:
            kwargs = {**kwargs, "dual_start": self._lam}
        t0 = time.perf_counter()
        x, fval, flag, info = self._daqp.solve(np.ascontiguousarray(p.H), p.f, np.ascontiguousarray(A), u, lo, sense,
                                               **kwargs)
        elapsed = time.perf_counter() - t0
        status = _DAQP_STATUS.get(flag, QPStatus.NUMERICAL_ERROR)
        lam = info["lam"][:m] if m else np.zeros(0)
        if status is not QPStatus.SOLVED or not np.isfinite(x).all():
            status = status if status is not QPStatus.SOLVED else QPStatus.NUMERICAL_ERROR
            x = np.where(np.isfinite(x), x, 0.0)
            self._lam = None
        else:
            self._lam = lam if m else None
        y = lam if np.isfinite(lam).all() else np.nan_to_num(lam)
        return QPResult(x=x, y=y, status=status, objective=p.objective(x),
                        iterations=int(info.get("iterations", 0)), solve_time=elapsed, backend=self.name, problem=p)


class OsqpSolver:
    """OSQP with a fixed sparsity pattern: the first solve sets up, later solves of same-shaped problems update
    the numeric values only (and warm-start). ``refine=True`` (default) finishes with
    :func:`refine_active_set`; a result whose KKT residual stays above 1e-6 is reported as SOLVED_INACCURATE
    even when OSQP calls it solved."""

    name = "osqp"

    def __init__(self, refine: bool = True, **settings):
        import osqp  # noqa: F401

        self.refine = refine
        self.settings = {**OSQP_DEFAULTS, **settings}
        self._solver: Any = None  # osqp.OSQP, set up on the first solve (and again when the size changes)
        self._shape: tuple[int, int] | None = None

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
        if status in (QPStatus.SOLVED, QPStatus.SOLVED_INACCURATE, QPStatus.MAX_ITER) and self.refine \
                and np.all(np.isfinite(x)) and np.all(np.isfinite(y)):
            refined = refine_active_set(p, x, y)
            if refined is not None and p.kkt_residual(*refined) <= EXACT_KKT:
                x, y, status = refined[0], refined[1], QPStatus.SOLVED
            elif status is QPStatus.SOLVED and p.kkt_residual(x, y) > 1e-6:
                status = QPStatus.SOLVED_INACCURATE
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
