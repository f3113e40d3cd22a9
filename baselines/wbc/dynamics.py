"""Whole-body dynamics for control (thesis 5.3), from Pinocchio on the same generated MJCF as the simulator.

Frames and units: world frame z up; generalized velocity v = Pinocchio's (free-flyer linear and angular
velocity in the *pelvis* frame, then the 21 joint speeds, rad/s). Foot Jacobians are 6 × nv at the sole
centre in LOCAL_WORLD_ALIGNED: rows (ṗ of the sole centre in the world, ω in the world). Their drift J̇v is
the *classical* acceleration of the sole centre (Pinocchio's getFrameClassicalAcceleration with q̈ = 0) —
the LOCAL spatial drift would differ by ω × v. Contact wrenches are (force, moment about the sole centre),
world-aligned, so the generalized contact force is Jᵀ F (Eq. 5.15).

``N(q, v)`` is Pinocchio's non-linear effects plus the joints' viscous damping (MuJoCo applies −d q̇);
``M(q)`` includes the rotor armature, as MuJoCo's does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from hpe_baselines.robot_model import SIDES, RobotModel, mujoco_to_pin_q
from humanoid_push_envs.core.errors import check_range
from humanoid_push_envs.models import HumanoidDescription

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@dataclass(frozen=True)
class ModelMismatch:
    """Errors of the controller's model against the simulated robot (robustness studies).

    Attributes:
        mass_scale_std: relative standard deviation of every link mass (inertia scaled with it).
        com_offset_std: standard deviation of every link's COM offset (m).
        seed: seed of the generator that draws the errors.
    """

    mass_scale_std: float = 0.0
    com_offset_std: float = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        check_range("mass_scale_std", self.mass_scale_std, 0.0, 0.5)
        check_range("com_offset_std", self.com_offset_std, 0.0, 0.2)

    def apply(self, model: pin.Model) -> None:
        rng = np.random.default_rng(self.seed)
        for j in range(1, model.njoints):
            I = model.inertias[j]
            s = max(0.05, 1.0 + self.mass_scale_std * rng.standard_normal())
            lever = np.array(I.lever) + self.com_offset_std * rng.standard_normal(3)
            model.inertias[j] = pin.Inertia(I.mass * s, lever, np.array(I.inertia) * s)


def mujoco_velocity_to_pin(qpos: np.ndarray, qvel: np.ndarray) -> np.ndarray:
    """MuJoCo qvel (free joint: linear in the world, angular in the body) -> Pinocchio v (both in the body)."""
    w, x, y, z = qpos[3:7]
    R = pin.Quaternion(w, x, y, z).normalized().toRotationMatrix()
    v = np.array(qvel, dtype=float)
    v[:3] = R.T @ v[:3]
    return v


class RobotDynamics:
    """M, N, foot Jacobians and drifts, COM and its Jacobian, centroidal momentum at one (q, v).

    Call :meth:`update` (Pinocchio q, v) or :meth:`update_mujoco` (qpos, qvel) once per control tick; the
    quantities are then attributes (``M``, ``N``, ``J_feet``, ``Jdv_feet``, ``com``, ``com_vel``, ``J_com``,
    ``h`` = centroidal momentum (linear, angular about the COM), ``Ag``, ``foot_pos``, ``foot_rot``, ``feet_mid`` =
    the midpoint of the two sole centres (3,), m, world: its z is the ground height the COM height is taken from).
    """

    def __init__(self, desc: HumanoidDescription, mismatch: ModelMismatch | None = None):
        self.robot = RobotModel(desc)
        self.model = self.robot.model
        if mismatch is not None:
            mismatch.apply(self.model)
        self.data = self.model.createData()
        self.mass = float(pin.computeTotalMass(self.model))
        self.nv, self.nj = self.model.nv, self.model.nv - 6
        self.damping = np.array(self.model.damping)
        self.S = np.vstack([np.zeros((6, self.nj)), np.eye(self.nj)])  # Eq. (5.13): τ acts on the joints
        self.sole = self.robot.sole
        self.torso = self.model.getFrameId("torso")
        self.hands = [self.model.getFrameId(f"{s}_forearm") for s in SIDES]
        self._zero = np.zeros(self.nv)
        self._lower = np.tri(self.nv, k=-1, dtype=bool)  # Pinocchio fills M's upper triangle only

    def update_mujoco(self, qpos: np.ndarray, qvel: np.ndarray) -> RobotDynamics:
        return self.update(mujoco_to_pin_q(qpos), mujoco_velocity_to_pin(qpos, qvel))

    def update(self, q: np.ndarray, v: np.ndarray) -> RobotDynamics:
        m, d = self.model, self.data
        self.q, self.v = np.asarray(q, float), np.asarray(v, float)
        # one pass for M, nle, the joint Jacobians, COM, its velocity and Jacobian, Ag and h
        pin.computeAllTerms(m, d, self.q, self.v)
        self.M = d.M.copy()
        np.copyto(self.M, self.M.T, where=self._lower)
        self.N = d.nle + self.damping * self.v
        self.com, self.com_vel = d.com[0].copy(), d.vcom[0].copy()
        self.J_com, self.Ag, self.h = d.Jcom.copy(), d.Ag.copy(), np.array(d.hg.vector)
        # drifts: kinematics with q̈ = 0
        pin.forwardKinematics(m, d, self.q, self.v, self._zero)
        pin.updateFramePlacements(m, d)
        pin.centerOfMass(m, d, pin.KinematicLevel.ACCELERATION, False)
        self.com_drift = d.acom[0].copy()  # J̇_com v
        self.J_feet, self.Jdv_feet = [], []
        self.foot_pos, self.foot_rot = np.empty((2, 3)), np.empty((2, 3, 3))
        for i, f in enumerate(self.sole):
            self.J_feet.append(pin.getFrameJacobian(m, d, f, LWA))
            acc = pin.getFrameClassicalAcceleration(m, d, f, LWA)
            self.Jdv_feet.append(np.array(acc.vector))  # (linear, angular); copied while ``acc`` lives (a view)
            X = d.oMf[f]
            self.foot_pos[i], self.foot_rot[i] = X.translation, X.rotation
        self.feet_mid = 0.5 * (self.foot_pos[0] + self.foot_pos[1])
        return self

    def foot_jacobians(self, q: np.ndarray) -> list[np.ndarray]:
        """The sole Jacobians at q alone (kinematics only, no dynamics), LOCAL_WORLD_ALIGNED."""
        pin.computeJointJacobians(self.model, self.data, np.asarray(q, float))
        pin.updateFramePlacements(self.model, self.data)
        return [pin.getFrameJacobian(self.model, self.data, f, LWA) for f in self.sole]

    def frame_jacobian(self, frame: int) -> np.ndarray:
        """6 × nv Jacobian of a frame origin, LOCAL_WORLD_ALIGNED (after :meth:`update`)."""
        return pin.getFrameJacobian(self.model, self.data, frame, LWA)

    def frame_drift(self, frame: int) -> np.ndarray:
        """Classical J̇v of a frame origin (linear, angular), world-aligned."""
        acc = pin.getFrameClassicalAcceleration(self.model, self.data, frame, LWA)
        return np.array(acc.vector)  # Motion.vector is a view into ``acc``: copied while it lives

    def frame_pose(self, frame: int) -> pin.SE3:
        return self.data.oMf[frame]

    def frame_velocity(self, frame: int) -> np.ndarray:
        vel = pin.getFrameVelocity(self.model, self.data, frame, LWA)
        return np.array(vel.vector)  # copied while ``vel`` lives: Motion.vector is a view into it
