"""Parametric QPs: a fixed H and constraint pattern, re-solved many times with new f and bounds.

This is the real-time structure of thesis 4.3.4. The Hessian of a PR-MPC problem does not depend on the
state, so its factorization is computed once at :meth:`ParametricQP.__init__` (DAQP keeps the Cholesky factor
and the least-distance form of the constraints inside a persistent ``daqp.Model``; OSQP keeps its KKT
factorization) and each solve only writes the new linear term and bounds, warm-started from the previous
active set. ``update_A`` replaces the constraint values (same shape), for rows that depend on known footholds.
"""

from __future__ import annotations

import time

import numpy as np

from hpe_baselines.qp.backends import _DAQP_STATUS, DEFAULT_BACKEND, OsqpSolver
from hpe_baselines.qp.problem import QPProblem, QPResult, QPStatus
from humanoid_push_envs.core.errors import ConfigError

_BIG = 1e30  # DAQP's "no bound"


class ParametricQP:
    """min ½xᵀHx + fᵀx s.t. l ≤ Ax ≤ u with H (and the shape of A) fixed; ``solve(f, l, u)`` per call.

    Rows with ``l == u`` given at construction are equalities for every later solve. Non-finite entries in
    ``f`` or NaN bounds raise :class:`ConfigError`; every result carries a :class:`QPStatus`.
    """

    def __init__(self, H: np.ndarray, A: np.ndarray, equality: np.ndarray | None = None,
                 backend: str = DEFAULT_BACKEND, **settings):
        self.H = np.ascontiguousarray(H, dtype=float)
        self.n = self.H.shape[0]
        self.A = np.ascontiguousarray(np.asarray(A, dtype=float).reshape(-1, self.n))
        self.m = self.A.shape[0]
        if self.H.shape != (self.n, self.n) or not np.all(np.isfinite(self.H)) or not np.all(np.isfinite(self.A)):
            raise ConfigError(f"ParametricQP needs a finite square H and A with {self.n} columns")
        self.equality = np.zeros(self.m, bool) if equality is None else np.asarray(equality, bool)
        self.backend = backend
        if backend == "daqp":
            import daqp

            self._model = daqp.Model()
            self._model.settings = {"iter_limit": 10_000, **settings}
            self._sense = np.where(self.equality, 5, 0).astype(np.int32)
            self._setup_done = False
            self._setup(np.zeros(self.n), np.full(self.m, -_BIG), np.full(self.m, _BIG))
        elif backend == "osqp":
            self._osqp = OsqpSolver(**settings)
        else:
            raise ConfigError(f"backend={backend!r} is unknown; choose 'daqp' or 'osqp'")

    def _setup(self, f, bl, bu) -> bool:
        """Factorize H and form the least-distance problem (once; DAQP keeps it between solves)."""
        flag = self._model.setup(self.H, f, self.A, bu, bl, self._sense)
        flag = flag[0] if isinstance(flag, tuple) else flag
        self._setup_done = flag >= 0
        return self._setup_done

    def update_A(self, A: np.ndarray) -> None:
        """New constraint values of the same shape (the factorization of H is kept)."""
        A = np.ascontiguousarray(A, dtype=float)
        if A.shape != self.A.shape or not np.all(np.isfinite(A)):
            raise ConfigError(f"update_A needs a finite array of shape {self.A.shape}, got {A.shape}")
        self.A = A
        if self.backend == "daqp" and self._setup_done:
            self._model.update(A=A)

    def problem(self, f, l, u) -> QPProblem:
        return QPProblem(self.H, f, self.A, l, u)

    def solve(self, f: np.ndarray, l: np.ndarray, u: np.ndarray) -> QPResult:
        f = np.asarray(f, dtype=float)
        if f.shape != (self.n,) or not np.isfinite(f).all():
            raise ConfigError(f"QP f must be {self.n} finite values")
        if np.isnan(l).any() or np.isnan(u).any():  # ±inf allowed (no bound)
            raise ConfigError("QP bounds l, u contain NaN")
        if self.backend == "osqp":
            return self._osqp.solve(QPProblem.trusted(self.H, f, self.A, np.asarray(l, float), np.asarray(u, float)))
        bu = np.minimum(u, _BIG)
        bl = np.maximum(l, -_BIG)
        t0 = time.perf_counter()
        if not self._setup_done:
            if not self._setup(f, bl, bu):
                return self._failed(f, l, u, QPStatus.NUMERICAL_ERROR, time.perf_counter() - t0)
        else:
            self._model.update(f=f, bupper=bu, blower=bl)
        x, fval, exitflag, info = self._model.solve()
        elapsed = time.perf_counter() - t0
        status = _DAQP_STATUS.get(int(exitflag), QPStatus.NUMERICAL_ERROR)
        x = np.asarray(x, dtype=float)
        if status is not QPStatus.SOLVED or not np.isfinite(x).all():
            return self._failed(f, l, u, status if status is not QPStatus.SOLVED else QPStatus.NUMERICAL_ERROR,
                                elapsed)
        p = QPProblem.trusted(self.H, f, self.A, l, u)
        return QPResult(x=x, y=np.asarray(info["lam"], dtype=float)[:self.m], status=status,
                        objective=float(fval), iterations=int(info["iterations"]), solve_time=elapsed,
                        backend="daqp", problem=p)

    def _failed(self, f, l, u, status: QPStatus, elapsed: float) -> QPResult:
        # A failed solve leaves DAQP's working set in an unknown state: start the next one from scratch.
        self._setup_done = False
        import daqp

        settings = self._model.settings
        self._model = daqp.Model()
        self._model.settings = settings
        p = QPProblem.trusted(self.H, f, self.A, l, u)
        return QPResult(x=np.zeros(self.n), y=np.zeros(self.m), status=status, objective=p.objective(np.zeros(self.n)),
                        iterations=0, solve_time=elapsed, backend="daqp", problem=p)
