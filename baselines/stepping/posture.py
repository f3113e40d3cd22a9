"""The legs' joint posture reference from inverse kinematics (thesis 7.2.1) for the stepping force controller.

The force controller's posture task (:mod:`hpe_baselines.stepping.tasks`) pulls the joints toward a reference
q_ref with q̈_des = K_p (q_ref − q) + K_d (q̇_ref − q̇). With ``SteppingConfig.leg_posture="ik"`` the legs' q_ref and
q̇_ref come from one step per tick of :class:`~hpe_baselines.wbc.ik.InverseKinematics` (Eqs. 7.1-7.8) on the
planned features, as the thesis generates its desired joint trajectories:

* the stance feet held where they touched down (position and orientation),
* the swing foot on its trajectory (the swing task's target, velocity and flat orientation),
* the COM on the plan (PR-MPC's COM trajectory; its height the force controller's desired height),
* the torso upright at the controller's heading,

with the IK's joint-limit rows (7.8). The IK integrates its own configuration (X_int of Eq. 7.3, drift-corrected
toward the features); at the first step and at each touchdown it is reset to the measured configuration, so it
never wanders from the robot over more than one step. World frame, SI units.
"""

from __future__ import annotations

import numpy as np

from hpe_baselines.wbc.ik import FeatureTarget, InverseKinematics
from humanoid_push_envs.models import HumanoidDescription


class IKPosture:
    """``resync(d)`` at the first step and each touchdown, then ``update(...)`` once per tick."""

    def __init__(self, desc: HumanoidDescription, home: np.ndarray, dt: float):
        q0 = np.zeros(7 + len(home))
        q0[6] = 1.0  # identity base orientation (Pinocchio's x, y, z, w)
        q0[7:] = home
        self.ik = InverseKinematics(desc, q0, q_ref=np.asarray(home, float))
        self.dt = dt
        self._hold: list[FeatureTarget] | None = None

    def resync(self, d) -> None:
        """The IK state becomes the measured configuration (``d``: the controller's RobotDynamics, updated), its
        joints clipped into their ranges; the feet's current poses become the held stance targets."""
        q = np.array(d.q, dtype=float)
        q[7:] = np.clip(q[7:], self.ik.q_min, self.ik.q_max)
        self.ik.q = q
        self._hold = [FeatureTarget(position=d.foot_pos[i].copy(), rotation=d.foot_rot[i].copy()) for i in (0, 1)]

    def update(self, swing: tuple | None, com: np.ndarray, com_vel: np.ndarray, torso_rot: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray]:
        """One IK step; returns the joint reference (rad) and its velocity (rad/s), in joint order.

        ``swing``: ``(foot, position, velocity, rotation)`` of the swinging foot's target, or None in double
        support; ``com``, ``com_vel``: the planned COM (3,) m and m/s; ``torso_rot``: the torso's target (3, 3).
        """
        assert self._hold is not None, "resync() first"
        feet = list(self._hold)
        if swing is not None:
            i, pos, vel, rot = swing
            feet[i] = FeatureTarget(position=pos, velocity=vel, rotation=rot)
        q, v = self.ik.step(self.dt, feet[0], feet[1], com=FeatureTarget(position=com, velocity=com_vel),
                            torso=FeatureTarget(rotation=torso_rot))
        return q[7:], v[6:]
