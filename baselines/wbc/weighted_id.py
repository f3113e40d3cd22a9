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

from baselines.qp import QPProblem, make_solver
from baselines.wbc.contact_forces import GRAVITY, ContactForceConfig, ContactForceSolver
from baselines.wbc.dynamics import RobotDynamics
from humanoid_push_envs.errors import ConfigError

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

    def solve(self, com_acc_des: np.ndarray, hdot_des: np.ndarray, cop_des: np.ndarray,
              torso_acc_des: np.ndarray) -> WeightedIDResult:
        """All arguments world frame: C̈_des (m/s²), Ḣ_des (N·m), COP_des (x, y) (m), torso ω̇_des (rad/s²)."""
        d, w = self.dyn, self.cfg.weights
        nv, nj, nF = d.nv, d.nj, 12
        n = nv + nj + nF
        iq, it, iF = slice(0, nv), slice(nv, nv + nj), slice(nv + nj, n)
        J = np.vstack(d.J_feet)
        Jdv = np.concatenate(d.Jdv_feet)
        K = ContactForceSolver.matrix(d.foot_pos, d.com)
        rows, rhs, wts = [], [], []

        def add(A_blocks, b, weight):
            A = np.zeros((len(b), n))
            for sl, blk in A_blocks:
                A[:, sl] = blk
            rows.append(A)
            rhs.append(np.asarray(b, float))
            wts.append(np.broadcast_to(np.asarray(weight, float), (len(b),)))

        dyn_rows = ([(iq, d.M), (it, -d.S), (iF, -J.T)], -d.N)
        con_rows = ([(iq, J)], -Jdv)
        if not self.cfg.hard:
            add(*dyn_rows, w["DYN"])
            add(*con_rows, w["CON"])
        add([(iF, K[:3])], d.mass * np.asarray(com_acc_des) + [0, 0, d.mass * GRAVITY], w["COM"])
        add([(iF, K[3:])], hdot_des, w["ANG"])
        J_T = d.frame_jacobian(d.torso)[3:]
        add([(iq, J_T)], np.asarray(torso_acc_des) - d.frame_drift(d.torso)[3:], w["HIP"])
        add([(it, np.eye(nj))], np.zeros(nj), w["TOR"])
        Dc = np.zeros((2, nF))
        for i, p in enumerate(d.foot_pos):  # Eq. (7.11)
            Dc[0, 6 * i + 2], Dc[0, 6 * i + 4] = p[0] - cop_des[0], -1.0
            Dc[1, 6 * i + 2], Dc[1, 6 * i + 3] = p[1] - cop_des[1], 1.0
        add([(iF, Dc)], np.zeros(2), w["COP"])
        A, b, W = np.vstack(rows), np.concatenate(rhs), np.concatenate(wts)
        H = 2 * A.T @ (W[:, None] ** 2 * A) + 1e-9 * np.eye(n)
        f = -2 * A.T @ (W ** 2 * b)
        B, c = self._contacts.inequalities(d.foot_rot)
        cons = [np.hstack([np.zeros((len(c), nv + nj)), B])]
        lo, hi = [np.full(len(c), -np.inf)], [c]
        cons.append(np.hstack([np.zeros((nj, nv)), np.eye(nj), np.zeros((nj, nF))]))
        lo.append(-self.limits)
        hi.append(self.limits)
        if self.cfg.hard:
            for blocks, bb in (dyn_rows, con_rows):
                Aeq = np.zeros((len(bb), n))
                for sl, blk in blocks:
                    Aeq[:, sl] = blk
                cons.append(Aeq)
                lo.append(bb)
                hi.append(bb)
        res = self._solver.solve(QPProblem.trusted(H, f, np.vstack(cons), np.concatenate(lo), np.concatenate(hi)))
        if res.ok:
            out = WeightedIDResult(res.x[it], res.x[iq], res.x[iF].reshape(2, 6), res.status.value, True)
            self._last = out
            return out
        if self._last is not None:  # documented fallback: the last good torques
            return WeightedIDResult(self._last.tau, self._last.qdd, self._last.F, res.status.value, False)
        return WeightedIDResult(np.zeros(nj), np.zeros(nv), np.zeros((2, 6)), res.status.value, False)
