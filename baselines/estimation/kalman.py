"""Kalman filters: the linear filter of Eqs. (6.14)-(6.17) and an extended one for nonlinear process models."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from hpe_baselines.estimation.models import EstimatorModel
from humanoid_push_envs.core.errors import ConfigError, NumericalError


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
        S = m.C @ self.P @ m.C.T + m.R
        K = np.linalg.solve(S, m.C @ self.P).T
        self.x = self.x + K @ (y - m.C @ self.x)
        IKC = np.eye(self.x.shape[0]) - K @ m.C
        self.P = IKC @ self.P @ IKC.T + K @ m.R @ K.T
        return self.x

    def step(self, u, y) -> np.ndarray:
        self.predict(u)
        return self.update(y).copy()

    def get(self, name: str) -> float:
        return float(self.x[self.model.index(name)])


class ExtendedKalmanFilter:
    """EKF with process x⁺ = f(x), Jacobian F(x), state-dependent process noise Q(x), linear measurement C."""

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
        S = self.C @ self.P @ self.C.T + self.R
        K = np.linalg.solve(S, self.C @ self.P).T
        self.x = self.x + K @ (y - self.C @ self.x)
        IKC = np.eye(self.x.shape[0]) - K @ self.C
        self.P = IKC @ self.P @ IKC.T + K @ self.R @ K.T
        return self.x.copy()
