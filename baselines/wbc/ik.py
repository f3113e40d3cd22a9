"""Optimization-based inverse kinematics with joint limits (thesis 7.2.1, Eqs. 7.1-7.8).

One step solves, over the free-floating velocity ẋ = (ẋ_b, q̇) (Pinocchio's v),

    min ‖W_IK (A_IK ẋ − b_IK)‖²   s.t.  q_min ≤ q + T q̇ ≤ q_max                  (7.7)-(7.8)

with the objective rows of Eq. (7.4): both feet (6-D, LOCAL_WORLD_ALIGNED), the COM (3), the torso
orientation (3), joint velocities toward a reference pose, and a small q̇ = 0 regularizer. The desired
feature velocities carry the drift correction of Eq. (7.3): Ẋ_des = Ẋ_plan + K_pf (X_plan − X_int), with
orientation errors as rotation vectors. The solution is integrated with step T on the configuration
manifold (Pinocchio's ``integrate``), so ``q`` is the reference pose and ``v`` the reference velocity for
joint PD (5.24) or for DBFC's bias.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from hpe_baselines.qp import QPProblem, QPSolveError, make_solver
from hpe_baselines.robot_model import RobotModel
from humanoid_push_envs.core.errors import ConfigError, check_range
from humanoid_push_envs.models import HumanoidDescription

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@dataclass
class FeatureTarget:
    """A planned feature: position (m) and/or rotation, with their planned velocities (world frame)."""

    position: np.ndarray | None = None
    velocity: np.ndarray | None = None
    rotation: np.ndarray | None = None
    angular_velocity: np.ndarray | None = None


@dataclass
class PointTarget:
    """A point on a robot frame (``offset`` in the frame, m) to bring to ``position`` (m, world): a motion-capture
    marker's row of Eq. (7.9)."""

    frame: int
    position: np.ndarray
    offset: np.ndarray | None = None


IK_WEIGHTS = {"foot": 1.0, "com": 1.0, "torso": 0.3, "reference": 0.03, "regularization": 1e-3, "marker": 0.3}


@dataclass
class IKConfig:
    weights: dict = field(default_factory=lambda: dict(IK_WEIGHTS))
    gain: float = 20.0  # K_pf of Eq. (7.3) (1/s)
    reference_gain: float = 2.0  # toward q_ref (1/s)
    marker_gain: float = 50.0  # K_mocap of Eq. (7.9) (1/s)

    def __post_init__(self) -> None:
        base = dict(IK_WEIGHTS)
        unknown = set(self.weights) - set(base)
        if unknown:
            raise ConfigError(f"IK weights has unknown objectives {sorted(unknown)}; allowed {sorted(base)}")
        self.weights = {**base, **self.weights}
        check_range("gain", self.gain, 0.0, 1e4)
        check_range("reference_gain", self.reference_gain, 0.0, 1e4)
        check_range("marker_gain", self.marker_gain, 0.0, 1e4)


class InverseKinematics:
    """Eq. (7.1)-(7.8). ``q`` (Pinocchio configuration) is the integrated solution X_int of Eq. (7.3)."""

    def __init__(self, desc: HumanoidDescription, q0: np.ndarray, cfg: IKConfig | None = None,
                 q_ref: np.ndarray | None = None):
        self.cfg = cfg or IKConfig()
        self.robot = RobotModel(desc)
        self.model, self.data = self.robot.model, self.robot.model.createData()
        self.q = np.asarray(q0, dtype=float).copy()
        self.q_ref = self.q[7:].copy() if q_ref is None else np.asarray(q_ref, float)
        ranges = np.asarray(desc.joint_ranges, dtype=float)
        self.q_min, self.q_max = ranges[:, 0], ranges[:, 1]
        if np.any(self.q[7:] < self.q_min - 1e-9) or np.any(self.q[7:] > self.q_max + 1e-9):
            raise ConfigError("IK start configuration q0 violates the joint limits")
        self.torso = self.model.getFrameId("torso")
        self.v = np.zeros(self.model.nv)
        self._solver = make_solver("daqp", unconstrained_first=True)  # the limits bind on few ticks
        nj = self.model.nv - 6
        self._sel = np.hstack([np.zeros((nj, 6)), np.eye(nj)])  # the joint rows of ẋ (the limit constraints)

    def features(self, q: np.ndarray | None = None) -> dict:
        """Current sole poses, COM and torso rotation of configuration q (default: the IK state)."""
        q = self.q if q is None else q
        pin.framesForwardKinematics(self.model, self.data, q)
        com = pin.centerOfMass(self.model, self.data, q, False)
        feet = [self.data.oMf[f] for f in self.robot.sole]
        return {"left": feet[0].copy(), "right": feet[1].copy(), "com": com.copy(),
                "torso": self.data.oMf[self.torso].rotation.copy()}

    def _pose_rows(self, frame: int, target: FeatureTarget, K: float, A: np.ndarray, b: np.ndarray, k: int) -> int:
        """Write the rows of a frame's feature (position: 3, rotation: 3; LOCAL_WORLD_ALIGNED) into A[k:], b[k:];
        returns the next free row."""
        current = self.data.oMf[frame]
        J = pin.getFrameJacobian(self.model, self.data, frame, LWA)
        if target.position is not None:
            A[k:k + 3] = J[:3]
            b[k:k + 3] = K * (target.position - current.translation)
            if target.velocity is not None:
                b[k:k + 3] += target.velocity
            k += 3
        if target.rotation is not None:
            R = current.rotation
            A[k:k + 3] = J[3:]
            b[k:k + 3] = K * (R @ pin.log3(R.T @ target.rotation))
            if target.angular_velocity is not None:
                b[k:k + 3] += target.angular_velocity
            k += 3
        return k

    def point(self, target: PointTarget) -> tuple[np.ndarray, np.ndarray]:
        """World position (m) of a frame point and its LOCAL_WORLD_ALIGNED linear Jacobian (3 × nv), at the IK
        state (after :meth:`step`'s kinematics update)."""
        pose = self.data.oMf[target.frame]
        J = pin.getFrameJacobian(self.model, self.data, target.frame, LWA)
        if target.offset is None:
            return pose.translation.copy(), J[:3]
        r = pose.rotation @ np.asarray(target.offset, float)
        skew = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
        return pose.translation + r, J[:3] - skew @ J[3:]

    def step(self, dt: float, left: FeatureTarget, right: FeatureTarget, com: FeatureTarget | None = None,
             torso: FeatureTarget | None = None, markers: tuple[PointTarget, ...] = ()
             ) -> tuple[np.ndarray, np.ndarray]:
        """One IK step of length T = dt; returns the new reference (q, v). ``markers``: the motion-capture rows
        of Eq. (7.9), J_i ẋ = K_mocap (X_i^mocap − X_i^IK), weighted by ``weights["marker"]``."""
        dt = check_range("dt", dt, 1e-5, 1.0)
        c, w, K = self.cfg, self.cfg.weights, self.cfg.gain
        m, d = self.model, self.data
        pin.computeJointJacobians(m, d, self.q)
        pin.updateFramePlacements(m, d)
        com = com if com is not None and com.position is not None else None
        torso = torso if torso is not None and torso.rotation is not None else None
        rows = sum(3 * ((t.position is not None) + (t.rotation is not None)) for t in (left, right)) \
            + 3 * ((com is not None) + (torso is not None) + len(markers))
        A, b, W = np.empty((rows, m.nv)), np.empty(rows), np.empty(rows)
        k = 0
        for frame, tgt in zip(self.robot.sole, (left, right)):
            k0, k = k, self._pose_rows(frame, tgt, K, A, b, k)
            W[k0:k] = w["foot"]
        if com is not None:
            A[k:k + 3] = pin.jacobianCenterOfMass(m, d, self.q, False)  # also computes the COM (data.com[0])
            b[k:k + 3] = K * (com.position - d.com[0])
            if com.velocity is not None:
                b[k:k + 3] += com.velocity
            W[k:k + 3], k = w["com"], k + 3
        if torso is not None:
            k0, k = k, self._pose_rows(self.torso, FeatureTarget(rotation=torso.rotation,
                                                                 angular_velocity=torso.angular_velocity), K, A, b, k)
            W[k0:k] = w["torso"]
        for mk in markers:
            x, A[k:k + 3] = self.point(mk)
            b[k:k + 3] = c.marker_gain * (np.asarray(mk.position, float) - x)
            W[k:k + 3], k = w["marker"], k + 3
        W2 = W * W
        H = 2 * A.T @ (W2[:, None] * A)
        f = -2 * A.T @ (W2 * b)
        # The joint-reference rows (q̇ = K_ref (q_ref − q)) and the q̇ = 0 regularizer are identity rows: their
        # AᵀW²A and AᵀW²b terms are diagonal, added in place (cheaper than stacking 2 nv rows).
        wr2, wg2 = w["reference"] ** 2, w["regularization"] ** 2
        diag = np.einsum("ii->i", H)  # a writable view of H's diagonal
        diag += 2 * wg2
        diag[6:] += 2 * wr2
        f[6:] -= 2 * wr2 * c.reference_gain * (self.q_ref - self.q[7:])
        lo = (self.q_min - self.q[7:]) / dt  # Eq. (7.8) on the joint rows
        hi = (self.q_max - self.q[7:]) / dt
        res = self._solver.solve(QPProblem.trusted(H, f, self._sel, np.minimum(lo, 0.0), np.maximum(hi, 0.0)))
        if not res.ok:
            raise QPSolveError(res)
        self.v = res.x
        self.q = pin.integrate(m, self.q, self.v * dt)
        self.q[7:] = np.clip(self.q[7:], self.q_min, self.q_max)
        return self.q.copy(), self.v.copy()
