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
        self._solver = make_solver("daqp")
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

    def _pose_rows(self, frame: int, target: FeatureTarget, current: pin.SE3, K: float):
        J = pin.getFrameJacobian(self.model, self.data, frame, LWA)
        b = np.zeros(6)
        rows = []
        if target.position is not None:
            vel = np.zeros(3) if target.velocity is None else np.asarray(target.velocity, float)
            b[:3] = vel + K * (np.asarray(target.position, float) - current.translation)
            rows += [0, 1, 2]
        if target.rotation is not None:
            w = np.zeros(3) if target.angular_velocity is None else np.asarray(target.angular_velocity, float)
            b[3:] = w + K * (current.rotation @ pin.log3(current.rotation.T @ np.asarray(target.rotation, float)))
            rows += [3, 4, 5]
        return J[rows], b[rows]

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
        feats = {"left": d.oMf[self.robot.sole[0]], "right": d.oMf[self.robot.sole[1]]}
        A, b, W = [], [], []
        for name, frame, tgt in (("left", self.robot.sole[0], left), ("right", self.robot.sole[1], right)):
            Ji, bi = self._pose_rows(frame, tgt, feats[name], K)
            A.append(Ji), b.append(bi), W.append(np.full(len(bi), w["foot"]))
        if com is not None and com.position is not None:
            cpos = pin.centerOfMass(m, d, self.q, False)
            Jc = pin.jacobianCenterOfMass(m, d, self.q, False)
            vel = np.zeros(3) if com.velocity is None else np.asarray(com.velocity, float)
            A.append(Jc), b.append(vel + K * (np.asarray(com.position, float) - cpos)), W.append(np.full(3, w["com"]))
        if torso is not None and torso.rotation is not None:
            Jt, bt = self._pose_rows(self.torso, FeatureTarget(rotation=torso.rotation,
                                                               angular_velocity=torso.angular_velocity),
                                     d.oMf[self.torso], K)
            A.append(Jt), b.append(bt), W.append(np.full(3, w["torso"]))
        for mk in markers:
            x, Jm = self.point(mk)
            A.append(Jm), b.append(c.marker_gain * (np.asarray(mk.position, float) - x))
            W.append(np.full(3, w["marker"]))
        A, b, W = np.vstack(A), np.concatenate(b), np.concatenate(W)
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
