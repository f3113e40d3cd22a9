"""COM inverse dynamics: contact wrenches from a desired COM acceleration and momentum rate (thesis 5.2).

    K F = u,  K = [D1; D2] (Eq. 5.1-5.2),  u = (m C̈_des + F_g + ΣF_task,  Ḣ_des + Σ(P − C) × F_task + M_task)

F stacks one wrench per foot in contact: (force, moment about the sole centre), world-aligned (N, N·m).
Double support solves the QP (5.3)-(5.5): min FᵀWF s.t. KF = u, COP inside each foot (5.6-5.7), the
linearized friction cone (5.9-5.10) and a minimum normal force. When that QP is infeasible, the constrained
least squares (5.11)-(5.12) — min ‖KF − u‖² + FᵀWF s.t. the same inequalities — always returns a wrench
(the desired accelerations are then not met). Single support is a direct solve of the 6 × 6 system; if the
result leaves the foot or the cone, the same constrained least squares is used.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np

from hpe_baselines.qp import QPStatus, make_solver
from hpe_baselines.qp.problem import QPProblem
from humanoid_push_envs.core.errors import ConfigError, check_choice, check_range
from humanoid_push_envs.core.geometry import skew


class ContactSolve(enum.Enum):
    QP = "qp"  # (5.3)-(5.5) solved: K F = u exactly
    DIRECT = "direct"  # single support, 6 × 6 solve inside the constraints
    LEAST_SQUARES = "least_squares"  # (5.11)-(5.12): the request was infeasible; closest feasible wrench
    FAILED = "failed"  # no solver succeeded: the gravity-only distribution is returned


#: the yaw-moment bounds of :class:`ContactForceConfig` (``torsion``)
TORSION_BOUNDS = ("half_size", "cwc")

#: K of Eq. (5.2) without the moment arms, for 1 and 2 feet: the identity blocks (ΣF rows, moment columns)
_K_IDENTITY = {n: np.vstack([np.tile(np.eye(3, 6), n), np.tile(np.eye(3, 6, 3), n)]) for n in (1, 2)}


@dataclass(frozen=True)
class ContactForceConfig:
    """Attributes:
        foot_half_length, foot_half_width: COP limits d± of Eqs. (5.6)-(5.7) about the sole centre (m).
        friction: μ of Eq. (5.8); the pyramid uses μ/√2 (5.9-5.10).
        min_normal_force: smallest F_z per foot in contact (N).
        weights: W = diag over (f_x, f_y, f_z, m_x, m_y, m_z) of each foot (5.3).
        lsq_residual_weight: weight of ‖KF − u‖² against FᵀWF in (5.11).
        corner: the COP is also kept inside |x|/d_x + |y|/d_y ≤ ``corner`` (sole-centre frame): 2 (default) adds
            nothing (the rectangle's corners have |x|/d_x + |y|/d_y = 2); below 2 the corners are cut off (1: the
            inscribed diamond). Not in the thesis: a rigid sole loaded at a corner rests on one contact point,
            with no torsional friction (see the stepping policy's notes).
        torsion: the yaw-moment bound (neither is in the thesis). ``"half_size"`` (default): |m_z| ≤ μ'
            min(d_x, d_y) f_z, whatever the COP and the tangential force. ``"cwc"``: the exact contact wrench
            cone of the rectangle (Caron, Pham and Nakamura, "Stability of surface contacts for humanoid robots:
            closed-form formulae of the contact wrench cone for rectangular support areas", ICRA 2015): the
            wrenches four corner forces within the friction pyramid μ' can give, which adds to the COP and
            friction rows  τ_min ≤ m_z ≤ τ_max,  τ_max = μ'(d_x + d_y) f_z − |d_y f_x + μ' m_x| − |d_x f_y + μ'
            m_y|,  τ_min = −μ'(d_x + d_y) f_z + |d_y f_x − μ' m_x| + |d_x f_y − μ' m_y|  (the moments about the
            sole centre, m_x = f_z · COP_y, m_y = −f_z · COP_x): the yaw moment the sole can carry falls to
            μ' d f_z at an edge and to 0 at a corner, and with the tangential force used. It is MuJoCo's own
            model of a flat box sole (a contact point per corner, tangential friction only, ``condim=3``).
            μ' = μ/√2, the pyramid of the friction rows.
    """

    foot_half_length: float = 0.1
    foot_half_width: float = 0.05
    friction: float = 0.8
    min_normal_force: float = 5.0
    weights: tuple[float, ...] = (1e-3, 1e-3, 1e-4, 1e-2, 1e-2, 1e-2)
    lsq_residual_weight: float = 1.0
    corner: float = 2.0
    torsion: str = "half_size"

    def __post_init__(self) -> None:
        check_range("foot_half_length", self.foot_half_length, 0.0, 1.0, lo_open=True)
        check_range("foot_half_width", self.foot_half_width, 0.0, 1.0, lo_open=True)
        check_range("friction", self.friction, 0.0, 5.0, lo_open=True)
        check_range("min_normal_force", self.min_normal_force, 0.0, 1e4)
        if len(self.weights) != 6 or min(self.weights) <= 0:
            raise ConfigError("weights must be 6 positive values (f_x, f_y, f_z, m_x, m_y, m_z)")
        check_range("lsq_residual_weight", self.lsq_residual_weight, 0.0, 1e9, lo_open=True)
        check_range("corner", self.corner, 1.0, 2.0)
        check_choice("torsion", self.torsion, TORSION_BOUNDS)


def _cwc_torsion_rows(lx: float, ly: float, mu: float) -> list[list[float]]:
    """The yaw rows of the rectangle's contact wrench cone (``torsion="cwc"``), each row · (f, m) ≤ 0: for the four
    sign pairs (s1, s2),  m_z + s1 (d_y f_x + μ m_x) + s2 (d_x f_y + μ m_y) ≤ μ (d_x + d_y) f_z  and
    −m_z + s1 (d_y f_x − μ m_x) + s2 (d_x f_y − μ m_y) ≤ μ (d_x + d_y) f_z."""
    rows = []
    for s1 in (1.0, -1.0):
        for s2 in (1.0, -1.0):
            rows.append([s1 * ly, s2 * lx, -mu * (lx + ly), s1 * mu, s2 * mu, 1.0])
            rows.append([s1 * ly, s2 * lx, -mu * (lx + ly), -s1 * mu, -s2 * mu, -1.0])
    return rows


def robot_feet(params, **changes) -> ContactForceConfig:
    """The contact config of a robot's feet (``HumanoidParams``): COP limits at the sole's edges, μ = 0.8, and
    ``changes`` (other :class:`ContactForceConfig` fields)."""
    return ContactForceConfig(**{"foot_half_length": params.foot_length / 2, "foot_half_width": params.foot_width / 2,
                                 **changes})


@dataclass
class ContactForces:
    F: np.ndarray  # (n_feet, 6) wrenches, world-aligned, about each sole centre
    solve: ContactSolve
    residual: float  # ‖KF − u‖∞ (N or N·m)
    qp_status: QPStatus | None
    wrench: np.ndarray | None = None  # K F: the total (force, moment about the COM) the wrenches give


class ContactForceSolver:
    """Distribute a desired total wrench on the COM over the feet in contact."""

    def __init__(self, cfg: ContactForceConfig | None = None, backend: str = "daqp"):
        self.cfg = cfg or ContactForceConfig()
        self._solver = make_solver(backend)
        self._lsq = make_solver(backend)
        c = self.cfg
        mu = c.friction / np.sqrt(2.0)
        lx, ly = c.foot_half_length, c.foot_half_width
        # rows on the local wrench (f, m), each ≤ 0 except the last (−f_z ≤ −f_min)
        self._local = np.array([
            [0, 0, -ly, 1, 0, 0], [0, 0, -ly, -1, 0, 0],  # −d_y ≤ m_x / f_z ≤ d_y
            [0, 0, -lx, 0, -1, 0], [0, 0, -lx, 0, 1, 0],  # −d_x ≤ −m_y / f_z ≤ d_x
            [1, 0, -mu, 0, 0, 0], [-1, 0, -mu, 0, 0, 0], [0, 1, -mu, 0, 0, 0], [0, -1, -mu, 0, 0, 0],
            *(_cwc_torsion_rows(lx, ly, mu) if c.torsion == "cwc" else
              [[0, 0, -mu * min(lx, ly), 0, 0, 1], [0, 0, -mu * min(lx, ly), 0, 0, -1]]),
            [0, 0, -1, 0, 0, 0]], dtype=float)
        if c.corner < 2.0:  # sx (−m_y)/d_x + sy m_x/d_y ≤ corner f_z: the COP's corners cut off
            cut = [[0, 0, -c.corner, sy / ly, -sx / lx, 0] for sx in (1, -1) for sy in (1, -1)]
            self._local = np.vstack([np.array(cut, dtype=float), self._local])
        k = self._local.shape[0]
        self._Rt = np.eye(6)
        self._c = np.tile(np.concatenate([np.zeros(k - 1), [-c.min_normal_force]]), 2)
        self._W = {n: np.diag(np.tile(c.weights, n)) for n in (1, 2)}

    @staticmethod
    def matrix(foot_pos: np.ndarray, com: np.ndarray) -> np.ndarray:
        """K of Eq. (5.2) for feet at ``foot_pos`` (n × 3): rows ΣF and Σ(P − C) × F + M."""
        r = np.asarray(foot_pos, float) - com  # (n, 3): P − C of each foot
        n = len(r)
        K = _K_IDENTITY[n].copy()
        for i in range(n):
            K[3:, 6 * i:6 * i + 3] = skew(r[i])
        return K

    def inequalities(self, foot_rot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """B, c with B F ≤ c: COP (5.6-5.7), friction (5.9-5.10), F_z ≥ f_min and a torsional friction bound
        (``ContactForceConfig.torsion``; not in the thesis: without it the QP may trade an unbounded yaw moment
        against the tilt of a foot), in each foot's *yaw* frame (the contact is flat on the ground)."""
        n, k = len(foot_rot), self._local.shape[0]
        B = np.zeros((k * n, 6 * n))
        Rt = self._Rt  # blockdiag(Rzᵀ, Rzᵀ): local wrench = Rt · world wrench
        for i, R in enumerate(foot_rot):
            c, s = float(R[0, 0]), float(R[1, 0])
            h = math.hypot(c, s)
            cz, sz = (c / h, s / h) if h > 1e-12 else (1.0, 0.0)
            Rt[0, 0] = Rt[1, 1] = Rt[3, 3] = Rt[4, 4] = cz
            Rt[0, 1] = Rt[3, 4] = sz
            Rt[1, 0] = Rt[4, 3] = -sz
            np.matmul(self._local, Rt, out=B[k * i:k * i + k, 6 * i:6 * i + 6])
        return B, self._c[:k * n]

    def solve(self, u: np.ndarray, foot_pos: np.ndarray, foot_rot: np.ndarray, com: np.ndarray) -> ContactForces:
        """Wrenches (n_feet × 6) for the desired total ``u`` = (force, moment about the COM) of Eq. (5.1)."""
        out = self._solve(u, foot_pos, foot_rot, com)
        out.wrench = self.matrix(foot_pos, com) @ out.F.ravel()
        return out

    def _solve(self, u, foot_pos, foot_rot, com) -> ContactForces:
        u = np.asarray(u, dtype=float)
        if u.shape != (6,) or not np.all(np.isfinite(u)):
            raise ConfigError(f"desired COM wrench u must be 6 finite values, got {u}")
        n = len(foot_pos)
        if n not in (1, 2):
            raise ConfigError(f"contact force solve needs 1 or 2 feet in contact, got {n}")
        K = self.matrix(foot_pos, com)
        B, c = self.inequalities(foot_rot)
        W = self._W[n]
        if n == 1:
            F = np.linalg.solve(K, u)
            if np.all(B @ F <= c + 1e-9):
                return ContactForces(F.reshape(1, 6), ContactSolve.DIRECT, 0.0, None)
        else:
            p = QPProblem.trusted(2 * W, np.zeros(6 * n), np.vstack([K, B]),
                                  np.concatenate([u, np.full(len(c), -np.inf)]), np.concatenate([u, c]))
            res = self._solver.solve(p)
            if res.ok:
                return ContactForces(res.x.reshape(n, 6), ContactSolve.QP, float(np.abs(K @ res.x - u).max()),
                                     res.status)
        return self._least_squares(K, u, B, c, W, n)

    def _least_squares(self, K, u, B, c, W, n) -> ContactForces:
        """Eqs. (5.11)-(5.12)."""
        r = self.cfg.lsq_residual_weight
        p = QPProblem.trusted(2 * (r * K.T @ K + W), -2 * r * K.T @ u, B, np.full(len(c), -np.inf), c)
        res = self._lsq.solve(p)
        if res.ok:
            return ContactForces(res.x.reshape(n, 6), ContactSolve.LEAST_SQUARES, float(np.abs(K @ res.x - u).max()),
                                 res.status)
        F = np.zeros((n, 6))  # last resort: support the weight evenly, no moments (inside every constraint)
        F[:, 2] = max(u[2], self.cfg.min_normal_force * n) / n
        return ContactForces(F, ContactSolve.FAILED, float(np.abs(K @ F.ravel() - u).max()), res.status)
