"""Dynamic Balance Force Control (thesis 5.4-5.5): full-body torques from contact wrenches, with VMC tasks.

With the contact wrenches F* fixed (from :mod:`hpe_baselines.wbc.contact_forces`), Eq. (5.18)

    [M  −S] [q̈]   [−N + JᵀF* + Σ J_taskᵀ W_task]
    [J   0] [τ] = [P̈_des − J̇q̇               ]          (G z = f, Eq. 5.21 / 5.34)

is solved by the regularized pseudo-inverse z* = (GᵀG + W)⁻¹Gᵀf (Eq. 5.19). J stacks the 6-D Jacobians of
the feet in contact (P̈_des = 0) and of a swinging foot following a trajectory (P̈_des from it, Eq. 5.34).

Task wrenches (VMC, 5.5): ``W_task = (F, M)`` at a point P is the virtual wrench the actuation should apply
to the body there; the contact forces compensate it through Eq. (5.20). Provided:

* torso posture, Eq. (5.25): M_torso = K_θp (θ_des − θ) − K_θd ω, the orientation error as a rotation
  vector (log map), thesis gains K_θp = K_θd = 150;
* a held object, Eq. (5.28): F_lift = K_op (P_des − P) (+ m_obj g feed-forward) at a hand point, with the
  moment (P − C) × F_lift about the COM (5.29);
* COP integral force feedback, Eq. (5.31): C_des shifted by K_i / T_0 ∫ (COP_des − COP) dt.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from hpe_baselines.wbc.dynamics import RobotDynamics
from humanoid_push_envs.core.constants import GRAVITY
from humanoid_push_envs.core.errors import NumericalError, check_range
from humanoid_push_envs.core.geometry import cross, skew


@dataclass
class TaskWrench:
    """A virtual wrench (N, N·m, world-aligned) at a frame's origin (or ``offset`` from it, world frame)."""

    frame: int
    force: np.ndarray
    moment: np.ndarray
    offset: np.ndarray | None = None

    def point(self, dyn: RobotDynamics) -> np.ndarray:
        p = dyn.frame_pose(self.frame).translation
        return p if self.offset is None else p + self.offset

    def jacobian(self, dyn: RobotDynamics) -> np.ndarray:
        J = dyn.frame_jacobian(self.frame)
        if self.offset is not None:  # shift the linear rows to the offset point: v_P = v_O + ω × r
            J = J.copy()
            J[:3] -= skew(self.offset) @ J[3:]
        return J


def torso_posture(dyn: RobotDynamics, R_des: np.ndarray | None = None, kp: float = 150.0, kd: float = 150.0
                  ) -> TaskWrench:
    """Eq. (5.25): a virtual torque on the torso toward R_des (default upright, current heading kept)."""
    pose = dyn.frame_pose(dyn.torso)
    R = pose.rotation
    if R_des is None:
        yaw = np.arctan2(R[1, 0], R[0, 0])
        R_des = pin.rpy.rpyToMatrix(0.0, 0.0, yaw)
    err = R @ pin.log3(R.T @ R_des)  # rotation vector from R to R_des, world frame
    omega = dyn.frame_velocity(dyn.torso)[3:]
    return TaskWrench(dyn.torso, np.zeros(3), kp * err - kd * omega)


def lift_task(dyn: RobotDynamics, frame: int, p_des: np.ndarray, kop: float, object_mass: float = 0.0,
              offset: np.ndarray | None = None) -> TaskWrench:
    """Eq. (5.28), with the optional feed-forward m_obj g: the force the hand applies to hold the object."""
    task = TaskWrench(frame, np.zeros(3), np.zeros(3), offset)
    F = kop * (np.asarray(p_des) - task.point(dyn)) + np.array([0.0, 0.0, object_mass * GRAVITY])
    task.force = F
    return task


class CopIntegral:
    """Eq. (5.31): C_des offset = K_i / T_0 ∫ (COP_des − COP) dt (per horizontal axis, m)."""

    def __init__(self, ki: float, t0: float, limit: float = 0.1):
        self.ki, self.t0 = check_range("ki", ki, 0.0, 1e6), check_range("t0", t0, 0.0, 1e6, lo_open=True)
        self.limit = check_range("limit", limit, 0.0, 1.0)
        self.integral = np.zeros(2)

    def reset(self) -> None:
        self.integral[:] = 0.0

    def update(self, cop_des: np.ndarray, cop: np.ndarray, dt: float) -> np.ndarray:
        self.integral += (np.asarray(cop_des)[:2] - np.asarray(cop)[:2]) * dt
        off = self.ki / self.t0 * self.integral
        return np.clip(off, -self.limit, self.limit)


def task_com_wrench(dyn: RobotDynamics, tasks: list[TaskWrench]) -> np.ndarray:
    """Σ (F_task, (P − C) × F_task + M_task) for Eq. (5.20)."""
    out = np.zeros(6)
    for t in tasks:
        out[:3] += t.force
        out[3:] += cross(t.point(dyn) - dyn.com, t.force) + t.moment
    return out


class DBFC:
    """Eq. (5.18)-(5.19) (and 5.21, 5.34). ``regularization`` is the diagonal of W (q̈ part, τ part)."""

    def __init__(self, dyn: RobotDynamics, regularization: tuple[float, float] = (1e-6, 1e-6)):
        self.dyn = dyn
        check_range("regularization", regularization[0], 0.0, 1.0)
        check_range("regularization", regularization[1], 0.0, 1.0)
        self.Wdiag = np.concatenate([np.full(dyn.nv, regularization[0]), np.full(dyn.nj, regularization[1])])

    def solve(self, contacts: list[int], F: np.ndarray, tasks: Sequence[TaskWrench] = (),
              swing: tuple[int, np.ndarray] | None = None,
              joints: tuple[np.ndarray, np.ndarray, float] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Joint torques τ (nj,) and the accelerations q̈ (nv,) of the solution.

        ``contacts``: indices (0 left, 1 right) of the feet in contact, matching the rows of F (n × 6).
        ``swing``: (foot index, P̈_des (6,)) for a swinging foot following a trajectory (Eq. 5.34).
        ``joints``: (joint indices, q̈_des, weight): soft rows q̈_j = q̈_des,j (a posture-tracking task, e.g. the
        upper body following motion capture), so DBFC supplies the feed-forward torques of that motion.
        """
        d = self.dyn
        F = np.asarray(F, dtype=float).reshape(len(contacts), 6)
        if not np.all(np.isfinite(F)):
            raise NumericalError("DBFC contact wrenches contain NaN or inf")
        rhs_dyn = -d.N.copy()
        Jc = [d.J_feet[i] for i in contacts]
        for J, Fi in zip(Jc, F):
            rhs_dyn += J.T @ Fi
        for t in tasks:
            rhs_dyn += t.jacobian(d).T @ np.concatenate([t.force, t.moment])
        feet = list(contacts) + ([swing[0]] if swing is not None else [])
        nv, nj = d.nv, d.nj
        nq_rows = 0 if joints is None else len(joints[0])
        G = np.zeros((nv + 6 * len(feet) + nq_rows, nv + nj))
        G[:nv, :nv] = d.M
        G[6:nv, nv:] = -np.eye(nj)  # −S
        f = np.empty(G.shape[0])
        f[:nv] = rhs_dyn
        for k, i in enumerate(feet):
            r = nv + 6 * k
            G[r:r + 6, :nv] = d.J_feet[i]
            f[r:r + 6] = -d.Jdv_feet[i]
        if swing is not None:
            r = nv + 6 * (len(feet) - 1)
            f[r:r + 6] += np.asarray(swing[1], float)
        if joints is not None:
            idx, qdd, weight = joints
            r = nv + 6 * len(feet)
            G[r + np.arange(nq_rows), 6 + np.asarray(idx)] = weight
            f[r:] = weight * np.asarray(qdd, float)
        GtG = G.T @ G
        GtG[np.diag_indices_from(GtG)] += self.Wdiag
        z = np.linalg.solve(GtG, G.T @ f)
        return z[d.nv:], z[:d.nv]
