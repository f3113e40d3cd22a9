"""The controller's robot model: Pinocchio, built from the same generated MJCF the simulator runs.

Conventions bridged here: Pinocchio's quaternions are x, y, z, w (MuJoCo's w, x, y, z); its joint order
is MuJoCo's velocity order (a body with several hinges is one composite joint); its free-flyer velocity
is (linear, angular) both in the body frame, MuJoCo's has the linear part in the world frame.
"""

from __future__ import annotations

import functools
import os
import tempfile

import numpy as np
import pinocchio as pin

from humanoid_push_envs.models import HumanoidDescription

SIDES = ("l", "r")


@functools.lru_cache(maxsize=8)
def _model_from_xml(xml: str) -> pin.Model:
    fd, path = tempfile.mkstemp(suffix=".xml")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(xml)
        return pin.buildModelFromMJCF(path)
    finally:
        os.unlink(path)


def mujoco_to_pin_q(qpos: np.ndarray) -> np.ndarray:
    """MuJoCo qpos (position, quaternion wxyz, joints) -> Pinocchio q (position, quaternion xyzw, joints)."""
    q = np.asarray(qpos, dtype=float).copy()
    q[3:7] = qpos[[4, 5, 6, 3]]
    return q


class RobotModel:
    """Pinocchio model and data of a generated humanoid, with the frames the controllers use."""

    def __init__(self, desc: HumanoidDescription):
        self.desc = desc
        self.model = _model_from_xml(desc.xml).copy()
        self.data = self.model.createData()
        self.sole = [self.model.getFrameId(f"{s}_sole") for s in SIDES]
        self.ankle = [self.model.getFrameId(f"{s}_foot") for s in SIDES]
        self.ft = [self.model.getFrameId(f"{s}_ft") for s in SIDES]
        self.pelvis = self.model.getFrameId("pelvis")
        foot_joint = self.model.frames[self.ankle[0]].parentJoint
        self.foot_mass = float(self.model.inertias[foot_joint].mass)
        # Foot COM in the F/T site frame (the site is at the foot body's origin).
        self.foot_com = np.array(self.model.inertias[foot_joint].lever)
        self.total_mass = float(pin.computeTotalMass(self.model))

    def q_from_sensors(self, joint_pos: np.ndarray, imu_quat_wxyz: np.ndarray) -> np.ndarray:
        """Configuration with the pelvis at the origin (x0 = 0, Eq. 6.29) and its orientation from the IMU."""
        q = np.zeros(self.model.nq)
        w, x, y, z = imu_quat_wxyz
        n = np.sqrt(w * w + x * x + y * y + z * z)
        q[3:7] = np.array([x, y, z, w]) / n
        q[7:] = joint_pos
        return q

    def kinematics(self, q: np.ndarray) -> dict:
        """COM (Eq. 6.31), sole centres and ankle frames (Eqs. 6.29-6.30) in the pelvis-origin world frame."""
        pin.forwardKinematics(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        com = pin.centerOfMass(self.model, self.data, q, False)
        soles = np.array([self.data.oMf[i].translation for i in self.sole])
        ankles = [self.data.oMf[i] for i in self.ankle]
        return {"com": com.copy(), "soles": soles, "ankle_pos": np.array([a.translation for a in ankles]),
                "ankle_rot": np.array([a.rotation for a in ankles])}
