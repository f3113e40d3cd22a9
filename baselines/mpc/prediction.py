"""Condensed linear prediction over the horizon, Eqs. (4.1)-(4.5), with a known disturbance (4.41).

    X̄ = Ā X_t + B̄ Ū + Ē w̄

per axis, for any continuous linear model ẋ = A x + B u + b_err w whose states include the COM position
``x``, velocity ``xd`` and COP ``xc`` (names as in :mod:`hpe_baselines.simple_models.lipm`). ``w`` is the
disturbance of Perturbed PR-MPC: an acceleration (external force / mass, m/s²) entering the COM velocity row
unless ``b_err`` says otherwise; α of Eq. (4.41) scales it. Discretization is exact (zero-order hold).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.dynamics import StateSpace


@dataclass(frozen=True)
class Prediction:
    """Rows of Eq. (4.1) for the COM position (c), velocity (v) and COP (z), knots 1..N.

    ``Phi_*`` (N × n) multiply X_t, ``Gam_*`` (N × N·nu) multiply Ū, ``Psi_*`` (N × N) multiply w̄.
    ``accel_X`` (n,) and ``accel_w`` give the continuous COM acceleration at a knot: a = accel_X·X + accel_w·w.
    """

    model: StateSpace
    dt: float
    N: int
    Phi: np.ndarray
    Gam: np.ndarray
    Psi: np.ndarray
    ic: int
    iv: int
    iz: int
    accel_X: np.ndarray
    accel_w: float
    first_dt: float

    @functools.cached_property
    def knot_times(self) -> np.ndarray:
        """Times of knots 0..N from now (s); read-only (computed once)."""
        t = np.concatenate([[0.0], self.first_dt + self.dt * np.arange(self.N)])
        t.flags.writeable = False
        return t

    @property
    def n(self) -> int:
        return self.model.A.shape[0]

    @property
    def nu(self) -> int:
        return self.model.B.shape[1]

    def rows(self, i: int):
        """(Φ_i, Γ_i, Ψ_i) for state index i at knots 1..N."""
        return self.Phi[i::self.n], self.Gam[i::self.n], self.Psi[i::self.n]

    def trajectory(self, X0: np.ndarray, U: np.ndarray, w: np.ndarray) -> np.ndarray:
        """States at knots 0..N, (N + 1) × n."""
        Xs = (self.Phi @ X0 + self.Gam @ U + self.Psi @ w).reshape(self.N, self.n)
        return np.vstack([X0, Xs])


def _zoh(model: StateSpace, Bc: np.ndarray, dt: float):
    n, m = Bc.shape
    Mx = np.zeros((n + m, n + m))
    Mx[:n, :n], Mx[:n, n:] = model.A, Bc
    E = expm(Mx * dt)
    return E[:n, :n], E[:n, n:]


def predict(model: StateSpace, dt: float, N: int, b_err: np.ndarray | None = None,
            first_dt: float | None = None) -> Prediction:
    """Condense a continuous single-axis model over N steps (Eqs. 4.4-4.5).

    The first step lasts ``first_dt`` (default ``dt``), the others ``dt``: with ``first_dt`` = the time to the
    next multiple of ``dt`` on the manoeuvre clock, every later knot falls on a phase boundary grid, so a
    touchdown never lies inside a prediction step. With ``first_dt = dt`` this is exactly Eq. (4.4)-(4.5).
    """
    if model.dt is not None:
        raise ConfigError("PR-MPC needs the continuous model (dt is None); it discretizes it itself")
    names = model.state_names
    for s in ("x", "xd", "xc"):
        if s not in names:
            raise ConfigError(f"PR-MPC model must have a state named {s!r}; it has {names}")
    n, nu = model.B.shape
    ic, iv, iz = names.index("x"), names.index("xd"), names.index("xc")
    if b_err is None:
        b_err = np.zeros(n)
        b_err[iv] = 1.0
    b_err = np.asarray(b_err, dtype=float).reshape(n)
    Bc = np.column_stack([model.B, b_err])
    A, BB = _zoh(model, Bc, dt)
    A1, BB1 = (A, BB) if first_dt is None or abs(first_dt - dt) < 1e-12 else _zoh(model, Bc, first_dt)
    Phi = np.zeros((N * n, n))
    Gam = np.zeros((N * n, N * nu))
    Psi = np.zeros((N * n, N))
    # X_1 = A1 X_0 + B1 U_0 + b1 w_0;  X_{i+1} = A X_i + B U_i + b w_i  (Eq. 4.1 row by row)
    Phi[:n], Gam[:n, :nu], Psi[:n, 0] = A1, BB1[:, :nu], BB1[:, nu]
    for i in range(1, N):
        r, q = slice(i * n, (i + 1) * n), slice((i - 1) * n, i * n)
        Phi[r] = A @ Phi[q]
        Gam[r] = A @ Gam[q]
        Psi[r] = A @ Psi[q]
        Gam[r, i * nu:(i + 1) * nu] = BB[:, :nu]
        Psi[r, i] = BB[:, nu]
    return Prediction(model, dt, N, Phi, Gam, Psi, ic, iv, iz, model.A[iv].copy(), float(b_err[iv]),
                      dt if first_dt is None else float(first_dt))
