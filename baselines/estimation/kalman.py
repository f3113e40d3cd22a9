"""Kalman filters: the linear filter of Eqs. (6.14)-(6.17) and an extended one for nonlinear process models."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.linalg.lapack import dposv

from hpe_baselines.estimation.models import EstimatorModel
from humanoid_push_envs.core.errors import ConfigError, NumericalError


def correct(x: np.ndarray, P: np.ndarray, C: np.ndarray, R: np.ndarray, y: np.ndarray
            ) -> tuple[np.ndarray, np.ndarray]:
    """The measurement update of Eqs. (6.16)-(6.17): K = P Cᵀ S⁻¹ with S = C P Cᵀ + R, x + K (y − C x), and P in
    Joseph form (I − K C) P (I − K C)ᵀ + K R Kᵀ (stays symmetric positive semi-definite). S is solved by Cholesky
    (LAPACK ``dposv``; by LU should S have lost definiteness to rounding)."""
    CP = C @ P
    S = CP @ C.T + R
    _, X, info = dposv(S, CP)
    K = (X if info == 0 else np.linalg.solve(S, CP)).T
    IKC = np.eye(x.shape[0]) - K @ C
    return x + K @ (y - C @ x), IKC @ P @ IKC.T + K @ R @ K.T


class KalmanFilter:
    """Discrete Kalman filter for an :class:`EstimatorModel` (predict with the input, then correct).

    ``step(u, y)`` returns the posterior state. The covariance is kept symmetric (Joseph form); a
    non-finite measurement raises instead of poisoning the estimate.
    """

    def __init__(self, model: EstimatorModel, x0=None, P0: float | np.ndarray = 1e-2):
        self.model = model
        n = model.A.shape[0]
        self.x = np.zeros(n) if x0 is None else np.asarray(x0, dtype=float).copy()
        self.P = np.eye(n) * P0 if np.ndim(P0) == 0 else np.asarray(P0, dtype=float).copy()
        if self.x.shape != (n,) or self.P.shape != (n, n):
            raise ConfigError(f"x0 must have shape ({n},) and P0 ({n}, {n})")

    def predict(self, u) -> np.ndarray:
        m = self.model
        self.x = m.A @ self.x + (m.B @ np.atleast_1d(u)).ravel()
        self.P = m.A @ self.P @ m.A.T + m.Q
        return self.x

    def update(self, y) -> np.ndarray:
        m = self.model
        y = np.asarray(y, dtype=float).ravel()
        if y.shape != (m.C.shape[0],) or not np.all(np.isfinite(y)):
            raise ConfigError(f"measurement {y!r} must be {m.C.shape[0]} finite values for {m.sensors}")
        self.x, self.P = correct(self.x, self.P, m.C, m.R, y)
        return self.x

    def step(self, u, y) -> np.ndarray:
        self.predict(u)
        return self.update(y).copy()

    def get(self, name: str) -> float:
        return float(self.x[self.model.index(name)])


class ExtendedKalmanFilter:
    """EKF with process x⁺ = f(x), Jacobian F(x), state-dependent process noise Q(x), linear measurement C.
    F and Q may return a buffer of theirs that the next call rewrites: ``step`` reads them at once."""

    def __init__(self, f: Callable, F: Callable, Q: Callable, C: np.ndarray, R: np.ndarray, x0: np.ndarray,
                 P0: np.ndarray):
        self.f, self.F, self.Q, self.C, self.R = f, F, Q, np.asarray(C), np.asarray(R)
        self.x, self.P = np.asarray(x0, dtype=float).copy(), np.asarray(P0, dtype=float).copy()

    def step(self, y) -> np.ndarray:
        Fx = self.F(self.x)
        Qx = self.Q(self.x)
        self.x = self.f(self.x)
        self.P = Fx @ self.P @ Fx.T + Qx
        y = np.asarray(y, dtype=float)
        if not np.all(np.isfinite(y)):
            raise NumericalError("Kalman filter measurement contains NaN or inf")
        self.x, self.P = correct(self.x, self.P, self.C, self.R, y)
        return self.x.copy()
