"""Kalman filters: the linear filter of Eqs. (6.14)-(6.17) and an extended one for nonlinear process models."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.linalg.lapack import dposv

from hpe_baselines.estimation.models import EstimatorModel
from humanoid_push_envs.core.errors import ConfigError, NumericalError


def correct(x: np.ndarray, P: np.ndarray, C: np.ndarray, R: np.ndarray, y: np.ndarray,
            hx: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The measurement update of Eqs. (6.16)-(6.17): K = P Cᵀ S⁻¹ with S = C P Cᵀ + R, x + K (y − C x), and P in
    Joseph form (I − K C) P (I − K C)ᵀ + K R Kᵀ (stays symmetric positive semi-definite). S is solved by Cholesky
    (LAPACK ``dposv``; by LU should S have lost definiteness to rounding). For a nonlinear measurement y = h(x)
    (the EKF), ``hx`` is h(x) and C its Jacobian at x."""
    CP = C @ P
    S = CP @ C.T + R
    _, X, info = dposv(S, CP)
    K = (X if info == 0 else np.linalg.solve(S, CP)).T
    IKC = np.eye(x.shape[0]) - K @ C
    return x + K @ (y - (C @ x if hx is None else hx)), IKC @ P @ IKC.T + K @ R @ K.T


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
    """EKF with process x⁺ = f(x) (or f(x, u) for ``step(y, u)`` with an input), Jacobian F(x) (or F(x, u)),
    state-dependent process noise Q(x), and a linear measurement C or, with ``h``, a nonlinear one y = h(x) whose
    Jacobian is ``H(x)``. F, Q and H may return a buffer of theirs that the next call rewrites: ``step`` reads
    them at once."""

    def __init__(self, f: Callable, F: Callable, Q: Callable, C: np.ndarray, R: np.ndarray, x0: np.ndarray,
                 P0: np.ndarray, h: Callable | None = None, H: Callable | None = None):
        if (h is None) != (H is None):
            raise ConfigError("ExtendedKalmanFilter: give both h and its Jacobian H, or neither")
        self.f, self.F, self.Q, self.C, self.R = f, F, Q, np.asarray(C), np.asarray(R)
        self.h, self.H = h, H
        self.x, self.P = np.asarray(x0, dtype=float).copy(), np.asarray(P0, dtype=float).copy()

    def step(self, y, u=None) -> np.ndarray:
        Fx = self.F(self.x) if u is None else self.F(self.x, u)
        Qx = self.Q(self.x)
        self.x = self.f(self.x) if u is None else self.f(self.x, u)
        self.P = Fx @ self.P @ Fx.T + Qx
        y = np.asarray(y, dtype=float)
        if not np.all(np.isfinite(y)):
            raise NumericalError("Kalman filter measurement contains NaN or inf")
        C, hx = self.C, None
        if self.h is not None and self.H is not None:
            C, hx = self.H(self.x), self.h(self.x)
        self.x, self.P = correct(self.x, self.P, C, self.R, y, hx)
        return self.x.copy()
