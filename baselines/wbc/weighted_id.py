"""Weighted-objective inverse dynamics (thesis 7.3, Eqs. 7.10-7.12), the alternative to DBFC.

Unknowns x = (q̈, τ, F) with F the wrenches of the feet in contact (world-aligned, about the sole centres).
Objective rows of Eq. (7.10), each multiplied by its weight (Eq. 7.12, Table 7.1):

    DYN  M q̈ − S τ − Jᵀ F = −N                 w_DYN = 1
    CON  J q̈ = −J̇ q̇                            w_CON = 1
    COM  D1 F = m C̈_des + F_g                   w_COM = (0, 0, 1e-2) when a desired COP is controlled
    ANG  D2 F = Ḣ_des                           w_ANG = 1e-4
    HIP  J_T q̈ = K_pθ (θ_des − θ) − K_dθ ω − J̇_T q̇   w_HIP = 1e-2   (torso angular acceleration)
    TOR  τ = 0                                  w_TOR = 1e-4
    COP  D_C F = 0 (Eq. 7.11)                   w_COP = 1e-2

minimized as ‖W (A x − b)‖² by QP subject to the torque limits and, per foot in contact, the COP and friction
limits and a minimum normal force. **Decision:** DYN and CON, "given the highest weight", are imposed as
equalities (the limit of that weighting), so the torques and forces are always physically consistent;
``hard=False`` keeps them as weighted rows exactly as printed. Gravity F_g = (0, 0, m g).

Stepping (5.6.5's single-support controller in this form) adds two objectives, off unless given:

    SWING    J_s q̈ = P̈_des − J̇_s q̇  (the swinging foot's 6-D acceleration, Eq. 5.34)   w_SWING = 1
    POSTURE  q̈_j = q̈_des,j          (a joint-space posture task, e.g. toward an IK pose)  w_POSTURE = 1e-3

and ``contacts`` selects the feet in contact (both, or one: single support has 6 force unknowns).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from hpe_baselines.qp import QPProblem, make_solver
from hpe_baselines.wbc.contact_forces import ContactForceConfig, ContactForceSolver
from hpe_baselines.wbc.dynamics import RobotDynamics
from humanoid_push_envs.core.constants import GRAVITY
from humanoid_push_envs.core.errors import ConfigError

_CONTACT_SETS = {(0, 1), (1, 0), (0,), (1,)}  # valid ``contacts``: one or both feet, each once
TABLE_7_1 = {"DYN": 1.0, "CON": 1.0, "COM": (0.0, 0.0, 1e-2), "ANG": 1e-4, "HIP": 1e-2, "TOR": 1e-4, "COP": 1e-2}
STEPPING_ROWS = {"SWING": 1.0, "POSTURE": 1e-3}


@dataclass
class WeightedIDConfig:
    weights: dict = field(default_factory=lambda: dict(TABLE_7_1))
    torso_kp: float = 150.0
    torso_kd: float = 150.0
    hard: bool = True
    contact: ContactForceConfig = field(default_factory=ContactForceConfig)

    def __post_init__(self) -> None:
        allowed = {**TABLE_7_1, **STEPPING_ROWS}
        unknown = set(self.weights) - set(allowed)
        if unknown:
            raise ConfigError(f"weights has unknown objectives {sorted(unknown)}; allowed {sorted(allowed)}")
        self.weights = {**allowed, **self.weights}
        if len(self.weights["COM"]) != 3:
            raise ConfigError(f"weights['COM'] must be 3 values (x, y, z), got {self.weights['COM']!r}")


@dataclass
class WeightedIDResult:
    tau: np.ndarray
    qdd: np.ndarray
    F: np.ndarray  # (2, 6): both feet, zero for a foot not in contact
    status: str
    ok: bool
    relaxed: bool = False  # solved only without the torque limits (fallback 1; τ may exceed them)
    #: the solved contact wrenches' total (force, moment about the COM) = K F of Eq. (5.2), world frame (6,)
    wrench: np.ndarray = field(default_factory=lambda: np.zeros(6))


class WeightedInverseDynamics:
    """Eq. (7.10)-(7.12) for the feet in contact (both by default), with optional swing and posture rows."""

    def __init__(self, dyn: RobotDynamics, torque_limits: np.ndarray, cfg: WeightedIDConfig | None = None,
                 backend: str = "daqp"):
        self.dyn, self.cfg = dyn, cfg or WeightedIDConfig()
        self.limits = np.asarray(torque_limits, dtype=float)
        self._contacts = ContactForceSolver(self.cfg.contact)
        self._solver = make_solver(backend)
        self._last: WeightedIDResult | None = None
        self._eye_j = np.eye(dyn.nj)
        #: On an infeasible QP, solve again without the torque limits before falling back to the last solution.
        self.relax_torque_limits = True

    def solve(self, com_acc_des: np.ndarray, hdot_des: np.ndarray, cop_des: np.ndarray | None,
              torso_acc_des: np.ndarray, contacts: Sequence[int] = (0, 1),
              swing: tuple[int, np.ndarray] | None = None, posture: np.ndarray | None = None,
              posture_weights: np.ndarray | None = None,
              joint_limits: tuple[np.ndarray, np.ndarray, float] | None = None) -> WeightedIDResult:
        """All arguments world frame: C̈_des (m/s²), Ḣ_des (N·m), COP_des (x, y) (m; ``None``: no COP row),
        torso ω̇_des (rad/s²); ``swing`` = (foot, P̈_des (6,): linear m/s², angular rad/s²) for a foot not in
        ``contacts``; ``posture`` = q̈_des of the joints (nj,) (rad/s²), weighted by w_POSTURE times
        ``posture_weights`` (nj,; default ones). ``joint_limits`` = (q_min, q_max, T) (rad, rad, s): the joint
        accelerations keep q + q̇ T + ½ q̈ T² within the range (the simulator's limit forces are not in the model,
        so a task that drives a joint into its stop is predicted wrongly).

        Fallbacks: an infeasible QP is solved again without the torque limits and joint-range rows
        (``relaxed=True``; switch off with ``relax_torque_limits``); if that fails too, the last good solution
        is returned with ``ok=False`` (zeros before any success) and ``status`` names the solver's status."""
        d, w = self.dyn, self.cfg.weights
        nv, nj = d.nv, d.nj
        contacts = list(contacts)
        if tuple(contacts) not in _CONTACT_SETS:
            raise ConfigError(f"contacts={contacts!r}: one or both of 0 (left), 1 (right)")
        if swing is not None and swing[0] in contacts:
            raise ConfigError(f"swing foot {swing[0]} is also in contacts={contacts!r}")
        hard = self.cfg.hard
        nF, nt = 6 * len(contacts), 0 if hard else nj
        # Unknowns y = (q̈, F) when DYN and CON are hard: τ = M_j q̈ + N_j − J_jᵀ F (the joint rows of DYN) is
        # substituted out and the floating-base rows of DYN and CON stay as equalities; y = x = (q̈, τ, F) else.
        n = nv + nt + nF
        iq, iF = slice(0, nv), slice(nv + nt, n)
        J = np.vstack([d.J_feet[i] for i in contacts]) if len(contacts) == 2 else d.J_feet[contacts[0]]
        Jdv = np.concatenate([d.Jdv_feet[i] for i in contacts]) if len(contacts) == 2 else d.Jdv_feet[contacts[0]]
        # the contact feet's rows of the per-foot arrays: all of them, or a one-foot slice (cheaper than indexing)
        sel = slice(None) if contacts == [0, 1] else slice(contacts[0], contacts[0] + 1) if len(contacts) == 1 \
            else contacts
        feet = d.foot_pos[sel]
        K = ContactForceSolver.matrix(feet, d.com)
        T = np.zeros((nj, n))  # τ = T y + t0
        if hard:
            T[:, iq], T[:, iF], t0 = d.M[6:], -J[:, 6:].T, d.N[6:]
        else:
            T[:, nv:nv + nj], t0 = self._eye_j, np.zeros(nj)
        sizes = [3, 3, 3, nj] + [2] * (cop_des is not None and bool(w["COP"])) + [6] * (swing is not None) \
            + [nj] * (posture is not None) + [nv, nF] * (not hard)
        A, b, W = np.zeros((sum(sizes), n)), np.empty(sum(sizes)), np.empty(sum(sizes))
        k = 0

        def row(m: int, weight, rhs) -> slice:  # the next m objective rows; their A block is filled by the caller
            nonlocal k
            r = slice(k, k + m)
            b[r], W[r], k = rhs, weight, k + m
            return r

        com_rhs = d.mass * np.asarray(com_acc_des, float)
        com_rhs[2] += d.mass * GRAVITY
        A[row(3, w["COM"], com_rhs), iF] = K[:3]
        A[row(3, w["ANG"], hdot_des), iF] = K[3:]
        A[row(3, w["HIP"], np.asarray(torso_acc_des, float) - d.frame_drift(d.torso)[3:]), iq] = \
            d.frame_jacobian(d.torso)[3:]
        A[row(nj, w["TOR"], -t0)] = T
        if cop_des is not None and w["COP"]:
            r = row(2, w["COP"], 0.0)
            for j, p in enumerate(feet):  # Eq. (7.11)
                c0 = iF.start + 6 * j
                A[r.start, c0 + 2], A[r.start, c0 + 4] = p[0] - cop_des[0], -1.0
                A[r.start + 1, c0 + 2], A[r.start + 1, c0 + 3] = p[1] - cop_des[1], 1.0
        if swing is not None:
            i, acc = swing
            A[row(6, w["SWING"], np.asarray(acc, float) - d.Jdv_feet[i]), iq] = d.J_feet[i]
        if posture is not None:
            pw = 1.0 if posture_weights is None else np.asarray(posture_weights, float)
            A[row(nj, w["POSTURE"] * pw, posture), 6:nv] = self._eye_j
        if not hard:
            A[row(nv, w["DYN"], -d.N)] = np.hstack([d.M, -d.S, -J.T])
            A[row(nF, w["CON"], -Jdv), iq] = J
        B, c = self._contacts.inequalities(d.foot_rot[sel])
        nc = len(c)
        n_relax = nj  # rows the relaxed fallback drops: the torque limits, then the joint-range rows
        n_range = nj if joint_limits is not None else 0
        n_eq = 6 + nF if hard else 0
        C, lo, hi = np.zeros((nc + nj + n_range + n_eq, n)), np.empty(nc + nj + n_range + n_eq), \
            np.empty(nc + nj + n_range + n_eq)
        C[:nc, iF], lo[:nc], hi[:nc] = B, -np.inf, c
        C[nc:nc + nj], lo[nc:nc + nj], hi[nc:nc + nj] = T, -self.limits - t0, self.limits - t0
        if joint_limits is not None:
            q_min, q_max, Th = joint_limits
            q, qd = d.q[7:], d.v[6:]
            r = slice(nc + nj, nc + 2 * nj)
            C[r, 6:nv] = self._eye_j
            lo[r] = np.minimum(2.0 * (q_min - q - qd * Th) / Th ** 2, 0.0)
            hi[r] = np.maximum(2.0 * (q_max - q - qd * Th) / Th ** 2, 0.0)
            n_relax += nj
        if hard:
            r, e = slice(nc + nj + n_range, nc + nj + n_range + 6), slice(nc + nj + n_range + 6, None)
            C[r, iq], C[r, iF], lo[r] = d.M[:6], -J[:, :6].T, -d.N[:6]
            C[e, iq], lo[e] = J, -Jdv
            hi[r], hi[e] = lo[r], lo[e]
        W2 = W * W
        H = 2 * A.T @ (W2[:, None] * A)
        np.einsum("ii->i", H)[:] += 1e-9  # on H's diagonal (a writable view): keeps H positive definite
        f = -2 * A.T @ (W2 * b)
        res = self._solver.solve(QPProblem.trusted(H, f, C, lo, hi))
        relaxed = False
        if not res.ok and self.relax_torque_limits:
            # Fallback 1: the same QP without the torque limits and joint-range rows (the caller clips τ).
            # Infeasible with them when a foot must stop at once (an impact: CON with a moving foot) or the
            # stance wrench needs more torque.
            drop = np.s_[nc:nc + n_relax]
            res = self._solver.solve(QPProblem.trusted(H, f, np.delete(C, drop, axis=0), np.delete(lo, drop),
                                                       np.delete(hi, drop)))
            relaxed = res.ok
        if res.ok:
            y = res.x
            F = np.zeros((2, 6))
            for j, i in enumerate(contacts):
                F[i] = y[iF.start + 6 * j:iF.start + 6 * j + 6]
            out = WeightedIDResult(T @ y + t0, y[iq], F, res.status.value, True, relaxed, K @ y[iF])
            self._last = out
            return out
        if self._last is not None:  # documented fallback: the last good torques
            return WeightedIDResult(self._last.tau, self._last.qdd, self._last.F, res.status.value, False,
                                    wrench=self._last.wrench)
        return WeightedIDResult(np.zeros(nj), np.zeros(nv), np.zeros((2, 6)), res.status.value, False)
