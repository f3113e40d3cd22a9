"""Weighted-objective inverse dynamics (thesis 7.3, Eqs. 7.10-7.12), the alternative to DBFC.

Unknowns x = (q̈, τ, F) with F the two feet's wrenches (world-aligned, about the sole centres). Objective rows
of Eq. (7.10), each multiplied by its weight (Eq. 7.12, Table 7.1):

    DYN  M q̈ − S τ − Jᵀ F = −N                 w_DYN = 1
    CON  J q̈ = −J̇ q̇                            w_CON = 1
    COM  D1 F = m C̈_des + F_g                   w_COM = (0, 0, 1e-2) when a desired COP is controlled
    ANG  D2 F = Ḣ_des                           w_ANG = 1e-4
    HIP  J_T q̈ = K_pθ (θ_des − θ) − K_dθ ω − J̇_T q̇   w_HIP = 1e-2   (torso angular acceleration)
    TOR  τ = 0                                  w_TOR = 1e-4
    COP  D_C F = 0 (Eq. 7.11)                   w_COP = 1e-2

minimized as ‖W (A x − b)‖² by QP subject to the torque limits and, per foot, the COP and friction limits and
a minimum normal force. **Decision:** DYN and CON, "given the highest weight", are imposed as equalities
(the limit of that weighting), so the torques and forces are always physically consistent; ``hard=False``
keeps them as weighted rows exactly as printed. Gravity F_g = (0, 0, m g).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hpe_baselines.qp import QPProblem, make_solver
from hpe_baselines.wbc.contact_forces import ContactForceConfig, ContactForceSolver
from hpe_baselines.wbc.dynamics import RobotDynamics
from humanoid_push_envs.core.constants import GRAVITY
from humanoid_push_envs.core.errors import ConfigError

TABLE_7_1 = {"DYN": 1.0, "CON": 1.0, "COM": (0.0, 0.0, 1e-2), "ANG": 1e-4, "HIP": 1e-2, "TOR": 1e-4, "COP": 1e-2}


@dataclass
class WeightedIDConfig:
    weights: dict = field(default_factory=lambda: dict(TABLE_7_1))
    torso_kp: float = 150.0
    torso_kd: float = 150.0
    hard: bool = True
    contact: ContactForceConfig = field(default_factory=ContactForceConfig)

    def __post_init__(self) -> None:
        unknown = set(self.weights) - set(TABLE_7_1)
        if unknown:
            raise ConfigError(f"weights has unknown objectives {sorted(unknown)}; allowed {sorted(TABLE_7_1)}")
        self.weights = {**TABLE_7_1, **self.weights}


@dataclass
class WeightedIDResult:
    tau: np.ndarray
    qdd: np.ndarray
    F: np.ndarray  # (2, 6)
    status: str
    ok: bool


class WeightedInverseDynamics:
    """Eq. (7.10)-(7.12) for two feet in contact."""

    def __init__(self, dyn: RobotDynamics, torque_limits: np.ndarray, cfg: WeightedIDConfig | None = None,
                 backend: str = "daqp"):
        self.dyn, self.cfg = dyn, cfg or WeightedIDConfig()
        self.limits = np.asarray(torque_limits, dtype=float)
        self._contacts = ContactForceSolver(self.cfg.contact)
        self._solver = make_solver(backend)
        self._last: WeightedIDResult | None = None
        nv, nj, nF = dyn.nv, dyn.nj, 12
        self._n = n = nv + nj + nF
        self._iq, self._it, self._iF = slice(0, nv), slice(nv, nv + nj), slice(nv + nj, n)
        w = self.cfg.weights
        # objective rows (Eq. 7.10): [DYN (nv), CON (12)] if soft, COM 3, ANG 3, HIP 3, TOR nj, COP 2
        soft = 0 if self.cfg.hard else nv + 12
        self._r0 = soft
        weights = ([w["DYN"]] * nv + [w["CON"]] * 12 if soft else []) + list(w["COM"]) + [w["ANG"]] * 3 \
            + [w["HIP"]] * 3 + [w["TOR"]] * nj + [w["COP"]] * 2
        self._W2 = np.asarray(weights, float) ** 2
        self._A = np.zeros((len(weights), n))
        self._b = np.zeros(len(weights))
        r_tor = soft + 9
        self._A[r_tor:r_tor + nj, self._it] = np.eye(nj)
        # constraints: contact (per foot), torque limits, then (hard) floating-base DYN rows and CON
        nc = 2 * self._contacts._local.shape[0]
        self._nc = nc
        self._C = np.zeros((nc + nj + (18 if self.cfg.hard else 0), n))
        self._C[nc:nc + nj, self._it] = np.eye(nj)
        self._lo = np.concatenate([np.full(nc, -np.inf), -self.limits, np.zeros(18 if self.cfg.hard else 0)])
        self._hi = np.concatenate([np.zeros(nc), self.limits, np.zeros(18 if self.cfg.hard else 0)])
        self._P = np.eye(n)[:, np.r_[0:nv, nv + nj:n]].copy() if self.cfg.hard else np.eye(n)
        self._p0 = np.zeros(n)

    def solve(self, com_acc_des: np.ndarray, hdot_des: np.ndarray, cop_des: np.ndarray,
              torso_acc_des: np.ndarray) -> WeightedIDResult:
        """All arguments world frame: C̈_des (m/s²), Ḣ_des (N·m), COP_des (x, y) (m), torso ω̇_des (rad/s²)."""
        d = self.dyn
        nv, nj = d.nv, d.nj
        iq, it, iF = self._iq, self._it, self._iF
        J = np.vstack(d.J_feet)
        Jdv = np.concatenate(d.Jdv_feet)
        K = ContactForceSolver.matrix(d.foot_pos, d.com)
        A, b, r = self._A, self._b, self._r0
        if not self.cfg.hard:
            A[:nv, iq], A[:nv, it], A[:nv, iF], b[:nv] = d.M, -d.S, -J.T, -d.N
            A[nv:nv + 12, iq], b[nv:nv + 12] = J, -Jdv
        A[r:r + 3, iF], b[r:r + 3] = K[:3], d.mass * np.asarray(com_acc_des) + [0, 0, d.mass * GRAVITY]
        A[r + 3:r + 6, iF], b[r + 3:r + 6] = K[3:], hdot_des
        A[r + 6:r + 9, iq] = d.frame_jacobian(d.torso)[3:]
        b[r + 6:r + 9] = np.asarray(torso_acc_des) - d.frame_drift(d.torso)[3:]
        rc = r + 9 + nj
        Dc = np.zeros((2, 12))
        for i, p in enumerate(d.foot_pos):  # Eq. (7.11)
            Dc[0, 6 * i + 2], Dc[0, 6 * i + 4] = p[0] - cop_des[0], -1.0
            Dc[1, 6 * i + 2], Dc[1, 6 * i + 3] = p[1] - cop_des[1], 1.0
        A[rc:rc + 2, iF] = Dc
        C, nc = self._C, self._nc
        B, c = self._contacts.inequalities(d.foot_rot)
        C[:nc, iF] = B
        self._hi[:nc] = c
        P, p0 = self._P, self._p0
        if self.cfg.hard:  # τ = M_j q̈ + N_j − J_jᵀ F substituted out: x = P y + p0, y = (q̈, F)
            P[it, :nv], P[it, nv:] = d.M[6:], -J[:, 6:].T
            p0[it] = d.N[6:]
            e = nc + nj
            C[e:e + 6, iq], C[e:e + 6, iF] = d.M[:6], -J[:, :6].T  # floating-base rows of DYN
            self._lo[e:e + 6] = self._hi[e:e + 6] = -d.N[:6]
            C[e + 6:e + 18, iq] = J  # CON
            self._lo[e + 6:e + 18] = self._hi[e + 6:e + 18] = -Jdv
        Ay, by = A @ P, b - A @ p0
        Cy, off = C @ P, C @ p0
        H = 2 * Ay.T @ (self._W2[:, None] * Ay)
        H[np.diag_indices_from(H)] += 1e-9
        f = -2 * Ay.T @ (self._W2 * by)
        res = self._solver.solve(QPProblem.trusted(H, f, Cy, self._lo - off, self._hi - off))
        if res.ok:
            res.x = P @ res.x + p0
        if res.ok:
            out = WeightedIDResult(res.x[it], res.x[iq], res.x[iF].reshape(2, 6), res.status.value, True)
            self._last = out
            return out
        if self._last is not None:  # documented fallback: the last good torques
            return WeightedIDResult(self._last.tau, self._last.qdd, self._last.F, res.status.value, False)
        return WeightedIDResult(np.zeros(nj), np.zeros(nv), np.zeros((2, 6)), res.status.value, False)
