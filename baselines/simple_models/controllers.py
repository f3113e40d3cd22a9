"""Balance controllers on the simple models: capture-point COP feedback, the bang-bang flywheel of
Eq. (3.19), and the receding-horizon optimal control of the flywheel model (Eqs. 3.27-3.28) on the QP layer.
"""

from __future__ import annotations

import math

import numpy as np

from hpe_baselines.qp import QPProblem, QPStatus, make_solver
from hpe_baselines.simple_models.regions import bang_bang_half_period, capture_point
from humanoid_push_envs.core.errors import check_range
from humanoid_push_envs.dynamics import lipm_flywheel
from humanoid_push_envs.models.simple import SimpleModelParams


def cop_feedback(p: SimpleModelParams, x: float, xd: float, gain: float = 3.0) -> float:
    """Capture-point COP law x_c = clip(k ξ, δ⁻, δ⁺), k > 1: recovers every state inside Eq. (3.15).

    With ξ̇ = ω(ξ − x_c) and k ξ ≥ ξ on the side of ξ, the capture point never moves outward.
    """
    return min(p.foot_front, max(p.foot_back, gain * (x + xd / p.omega)))


class BangBangFlywheel:
    """CMP balancing by the bang-bang flywheel profile (3.19), then COP balancing.

    At the first call the half period T is the smallest that brings the capture point to ``target_fraction``
    of the way from the edge to the centre (Eqs. 3.24-3.25), capped at T_max (3.23). During [0, 2T] the COP is
    held at the edge on the side of the fall and the flywheel torque is ±τ_max; afterwards τ = 0 and the COP
    follows :func:`cop_feedback`.
    """

    def __init__(self, p: SimpleModelParams, target_fraction: float = 0.5):
        self.p = p
        self.target_fraction = check_range("target_fraction", target_fraction, 0.0, 1.0)
        self.T: float | None = None
        self.sign = 1.0

    def __call__(self, t: float, x: float, xd: float) -> tuple[float, float]:
        """(COP, flywheel torque) at time ``t`` since the push."""
        p = self.p
        if self.T is None:
            xi = float(capture_point(x, xd, p.omega))
            self.sign = 1.0 if xi >= 0 else -1.0
            edge = p.foot_front if xi >= 0 else p.foot_back
            self.T = bang_bang_half_period(p, xi, target=edge * (1.0 - self.target_fraction))
        if t < 2 * self.T:
            edge = p.foot_front if self.sign > 0 else p.foot_back
            tau = self.sign * p.tau_max * (1.0 if t < self.T else -1.0)
            return edge, tau
        return cop_feedback(p, x, xd), 0.0


class FlywheelMPC:
    """Receding-horizon optimal control of the LIPM + flywheel model, Eqs. (3.27)-(3.28), one axis.

    minimize Σ_{i=1..N} γ^{N−i} (X_iᵀ Q X_i + U_{i−1}ᵀ R U_{i−1}),  X = [x, θ, ẋ, θ̇], U = [δ, τ]
    subject to δ⁻ ≤ δ ≤ δ⁺, |τ| ≤ τ_max, |θ_i| ≤ θ_max, condensed over the horizon (X = Φ x0 + Γ U) with
    an exact ZOH discretization. Defaults are the thesis's: Q = diag(1e3, 1e3, 10, 10), R = diag(1e-2, 1e-5),
    γ = 0.9, 1.0 s horizon at 0.02 s (N = 50). The Hessian and constraint matrix are built once; each solve
    only forms f = F x0 and the θ bounds.
    """

    def __init__(self, p: SimpleModelParams, horizon: float = 1.0, dt: float = 0.02,
                 Q=(1e3, 1e3, 10.0, 10.0), R=(1e-2, 1e-5), gamma: float = 0.9, backend: str = "daqp"):
        self.p = p
        self.dt = check_range("dt", dt, 1e-4, 1.0)
        self.N = int(round(check_range("horizon", horizon, dt, 100.0) / dt))
        self.gamma = check_range("gamma", gamma, 0.0, 1.0, lo_open=True)
        sys = lipm_flywheel(p, cop_input=True).discretize(self.dt)
        A, B = sys.A, sys.B
        n, m, N = 4, 2, self.N
        Phi = np.zeros((N * n, n))
        Gam = np.zeros((N * n, N * m))
        Ak = np.eye(n)
        powers = [np.eye(n)]
        for i in range(N):
            Ak = A @ Ak
            powers.append(Ak)
            Phi[i * n:(i + 1) * n] = Ak
        for i in range(N):  # X_{i+1} = A^{i+1} x0 + Σ_j A^{i-j} B U_j
            for j in range(i + 1):
                Gam[i * n:(i + 1) * n, j * m:(j + 1) * m] = powers[i - j] @ B
        w = np.array([self.gamma ** (N - (i + 1)) for i in range(N)])
        Qbar = np.kron(np.diag(w), np.diag(Q))
        Rbar = np.kron(np.diag(w), np.diag(R))
        self.H = 2 * (Gam.T @ Qbar @ Gam + Rbar)
        self.H = 0.5 * (self.H + self.H.T)
        self.F = 2 * Gam.T @ Qbar @ Phi
        theta_rows = Gam[1::n]  # θ_i rows of the prediction
        self._theta_phi = Phi[1::n]
        self.A_con = np.vstack([np.eye(N * m), theta_rows])
        lo_u = np.tile([p.foot_back, -p.tau_max], N)
        hi_u = np.tile([p.foot_front, p.tau_max], N)
        self._lo_u, self._hi_u = lo_u, hi_u
        self.solver = make_solver(backend)
        self.last_status = QPStatus.SOLVED
        self._fallback = np.zeros(2)

    def problem(self, x0: np.ndarray) -> QPProblem:
        """The QP for state x0 = [x, θ, ẋ, θ̇] (public for inspection)."""
        x0 = np.asarray(x0, dtype=float)
        th = self._theta_phi @ x0
        lo = np.concatenate([self._lo_u, -self.p.theta_max - th])
        hi = np.concatenate([self._hi_u, self.p.theta_max - th])
        # An already violated θ bound (after a limit hit) is relaxed to stay feasible.
        lo, hi = np.minimum(lo, hi), np.maximum(lo, hi)
        return QPProblem(self.H, self.F @ x0, self.A_con, lo, hi)

    def __call__(self, x0: np.ndarray) -> np.ndarray:
        """First input [δ, τ] of the optimal plan; on a failed solve the last good input, clipped."""
        res = self.solver.solve(self.problem(x0))
        self.last_status = res.status
        if res.ok:
            self._fallback = res.x[:2].copy()
            return res.x[:2].copy()
        return np.clip(self._fallback, [self.p.foot_back, -self.p.tau_max], [self.p.foot_front, self.p.tau_max])


def flywheel_limit_clip(p: SimpleModelParams, theta: float, thetad: float) -> tuple[float, float]:
    """Joint limit of the flywheel: an inelastic stop at ±θ_max."""
    if abs(theta) >= p.theta_max and theta * thetad > 0:
        return math.copysign(p.theta_max, theta), 0.0
    return theta, thetad
