"""Parametric QPs: a fixed H and constraint pattern, re-solved many times with new f and bounds.

This is the real-time structure of thesis 4.3.4. The Hessian of a PR-MPC problem does not depend on the
state, so it is factorized once at :meth:`ParametricQP.__init__` and each solve only writes the new linear term
and bounds, warm-started from the previous active set (DAQP keeps its working set inside a persistent
``daqp.Model``; OSQP keeps its KKT factorization). ``update_A`` replaces the constraint values (same shape) and
``update_rows`` a block of them, for rows that depend on known footholds.

**Whitened form (DAQP).** With H = RᵀR (Cholesky, once) and x = R⁻¹y the problem is

    min ½‖y‖² + (R⁻ᵀf)ᵀy   s.t.   l ≤ (A R⁻¹) y ≤ u,

the least-distance form DAQP builds internally from any H. It is handed to DAQP with an identity Hessian and
the whitened rows A R⁻¹ kept here, so that new values of k rows cost k row-times-R⁻¹ products (O(k n²)) instead
of DAQP re-whitening all m rows (O(m n²)): DAQP's ``update(A=...)`` of a 64 × 62 problem (a PR-MPC phase's
size) takes 12.7 µs with the identity Hessian against 31.3 µs with a full one (daqp 0.11, one core here). The
solution is x = R⁻¹y, the multipliers are those of the original rows (the same constraints in other
coordinates) and DAQP's objective is the original one. The plans move by ~1e-9 against DAQP's own
whitening (the QPs' conditioning; their KKT residuals reach 1e-9 either way). (A Hessian of exactly 2I refreshes
faster still in daqp 0.11, 8.4 µs; an implementation detail, not relied on.)
"""

from __future__ import annotations

import time

import numpy as np
from scipy.linalg.lapack import dtrtri

from hpe_baselines.qp.backends import _DAQP_STATUS, DEFAULT_BACKEND, OsqpSolver
from hpe_baselines.qp.problem import QPProblem, QPResult, QPStatus
from humanoid_push_envs.core.errors import ConfigError

_BIG = 1e30  # DAQP's "no bound"


class ParametricQP:
    """min ½xᵀHx + fᵀx s.t. l ≤ Ax ≤ u with H (and the shape of A) fixed; ``solve(f, l, u)`` per call.

    H must be symmetric positive definite (DAQP backend: checked by its Cholesky factor at construction).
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

            try:
                R = np.linalg.cholesky(self.H).T  # upper: H = RᵀR
            except np.linalg.LinAlgError:
                raise ConfigError("ParametricQP needs a positive definite H (its Cholesky factorization failed)") \
                    from None
            # S = R⁻¹ by LAPACK's triangular inverse: unblocked at these sizes, so one thread whatever the BLAS
            # thread count (scipy's solve_triangular(R, I) took ~4 ms instead of ~0.03 under 2 OpenBLAS threads)
            self._S, info = dtrtri(R, lower=0)  # x = S y
            if info != 0:
                raise ConfigError(f"ParametricQP: inverting the Cholesky factor of H failed (dtrtri info={info})")
            self._Aw = self.A @ self._S  # the whitened rows A S
            self._Hw = np.eye(self.n)  # Sᵀ H S
            self._model = daqp.Model()
            self._model.settings = {"iter_limit": 10_000, **settings}
            self._sense = np.where(self.equality, 5, 0).astype(np.int32)
            self._setup_done = self._rows_changed = False
            self._setup(np.zeros(self.n), np.full(self.m, -_BIG), np.full(self.m, _BIG))
        elif backend == "osqp":
            self._osqp = OsqpSolver(**settings)
        else:
            raise ConfigError(f"backend={backend!r} is unknown; choose 'daqp' or 'osqp'")

    def _setup(self, fw, bl, bu) -> bool:
        """Hand DAQP the whitened problem (identity Hessian; once, and again after a failed solve)."""
        flag = self._model.setup(self._Hw, fw, self._Aw, bu, bl, self._sense)
        flag = flag[0] if isinstance(flag, tuple) else flag
        self._setup_done = flag >= 0
        return self._setup_done

    def update_A(self, A: np.ndarray) -> None:
        """New constraint values of the same shape (the factorization of H is kept)."""
        A = np.ascontiguousarray(A, dtype=float)
        if A.shape != self.A.shape or not np.all(np.isfinite(A)):
            raise ConfigError(f"update_A needs a finite array of shape {self.A.shape}, got {A.shape}")
        self.A = A
        if self.backend == "daqp":
            self._Aw = A @ self._S
            self._rows_changed = True  # handed to DAQP by the next solve, with its f and bounds (one update)

    def update_rows(self, first: int, values: np.ndarray) -> None:
        """New values (k × n) of the k constraint rows ``first`` … ``first + k − 1``; the other rows and H are kept.
        With DAQP only these rows are re-whitened."""
        values = np.asarray(values, dtype=float)
        k = values.shape[0] if values.ndim == 2 else -1
        if k < 0 or values.shape[1] != self.n or not 0 <= first <= self.m - k or not np.isfinite(values).all():
            raise ConfigError(f"update_rows needs finite rows of {self.n} values within rows [0, {self.m}); got "
                              f"shape {values.shape} from row {first}")
        A = self.A.copy()  # a new array: earlier results' problems keep the rows they were solved with
        A[first:first + k] = values
        self.A = A
        if self.backend == "daqp":
            self._Aw[first:first + k] = values @ self._S
            self._rows_changed = True  # handed to DAQP by the next solve, with its f and bounds (one update)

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
        fw = f @ self._S  # Sᵀ f
        t0 = time.perf_counter()
        if not self._setup_done:
            if not self._setup(fw, bl, bu):
                return self._failed(f, l, u, QPStatus.NUMERICAL_ERROR, time.perf_counter() - t0)
        elif self._rows_changed:
            self._model.update(A=self._Aw, f=fw, bupper=bu, blower=bl)
        else:
            self._model.update(f=fw, bupper=bu, blower=bl)
        self._rows_changed = False
        y, fval, exitflag, info = self._model.solve()
        elapsed = time.perf_counter() - t0
        status = _DAQP_STATUS.get(int(exitflag), QPStatus.NUMERICAL_ERROR)
        x = self._S @ np.asarray(y, dtype=float)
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
