"""Where the reference policy gets the robot's state from: the simulator's truth or the robot's sensors.

Both return Pinocchio (q, v) and the horizontal COM state the balance feedback uses, in one frame:

* :class:`PrivilegedState`: qpos/qvel of the MuJoCo model (the env's privileged truth), world frame.
* :class:`SensorState`: joint angles and speeds, IMU orientation and gyro (what the robot has). The pelvis
  is put at the origin (Eq. 6.29); its linear velocity comes from the feet, which are assumed not to slip
  (least squares of J_feet v = 0 over the base velocity); the COM position and velocity fed back are the
  Kalman-filtered ones of :class:`hpe_baselines.estimation.robot.StateEstimator` (F_{12|2}), shifted from its
  support frame into this one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin
from scipy.linalg.lapack import dposv

from hpe_baselines.wbc.dynamics import RobotDynamics, mujoco_to_pin_q, mujoco_velocity_to_pin
from humanoid_push_envs.core.errors import check_choice
from humanoid_push_envs.core.geometry import skew


@dataclass
class RobotState:
    q: np.ndarray
    v: np.ndarray
    com: np.ndarray | None = None  # (2,) horizontal COM for the feedback; None: from the dynamics model
    com_vel: np.ndarray | None = None
    updated: bool = False  # the source already ran ``dyn.update(q, v)`` (no second update needed)


class PrivilegedState:
    name = "privileged"

    def __init__(self, env):
        self.data = env.unwrapped.data

    def reset(self, obs) -> None:
        pass

    def read(self, obs, dyn: RobotDynamics) -> RobotState:
        return RobotState(mujoco_to_pin_q(self.data.qpos), mujoco_velocity_to_pin(self.data.qpos, self.data.qvel))


class _SensorQV:
    """Configuration and velocity from the robot's sensors: joint angles and speeds (differenced when the
    robot has no joint-speed sensing), IMU orientation and gyro; the base position and linear velocity are
    left to the subclass."""

    estimator: Any  # the subclass's estimator, with reset(obs) and update(obs)

    def __init__(self, env):
        u = env.unwrapped
        self.layout, self.dt = u.obs_layout, u.control_dt
        self._prev_q: np.ndarray | None = None

    def reset(self, obs) -> None:
        self.estimator.reset(np.asarray(obs, float))
        self._prev_q = None

    def _qv(self, obs: np.ndarray, dyn: RobotDynamics) -> tuple[np.ndarray, np.ndarray]:
        L = self.layout
        qj = obs[L["joint_pos"]]
        w, x, y, z = obs[L["imu_quat"]] / np.linalg.norm(obs[L["imu_quat"]])
        q = np.zeros(dyn.model.nq)
        q[3:7] = [x, y, z, w]
        q[7:] = qj
        if "joint_vel" in L:
            qdj = obs[L["joint_vel"]]
        else:
            qdj = np.zeros_like(qj) if self._prev_q is None else (qj - self._prev_q) / self.dt
            self._prev_q = qj.copy()
        v = np.zeros(dyn.nv)
        v[3:6] = obs[L["imu_gyro"]]
        v[6:] = qdj
        return q, v

    @staticmethod
    def _no_slip_velocity(dyn: RobotDynamics, q: np.ndarray, v: np.ndarray, weights=(1.0, 1.0),
                          contacts: np.ndarray | None = None) -> np.ndarray:
        """Base linear velocity from feet that do not slip: weighted least squares of J_b,lin v_lin = −(J v)|_{v_lin
        = 0} over the feet (``weights``: per foot, 0 drops it). The point that does not move is each sole's centre,
        or with ``contacts`` ((2, 3), world axes, m) the point at that offset from it (the foot's COP: a foot that
        rolls on an edge turns about it, and its centre moves)."""
        Js = dyn.foot_jacobians(q)
        if contacts is not None:  # v_point = v_sole + ω × r = (J_lin − [r]ₓ J_ang) v
            Js = [Ji[:3] - skew(r) @ Ji[3:] for Ji, r in zip(Js, contacts)]
        rows = [w * Ji for w, Ji in zip(weights, Js) if w != 0.0]  # a dropped foot's rows would be zeros
        J = rows[0] if len(rows) == 1 else np.vstack(rows)
        Jb = J[:, :3]
        _, x, info = dposv(Jb.T @ Jb, -(Jb.T @ (J @ v)))  # the normal equations: JbᵀJb = Σ wᵢ² I here (well posed)
        return x if info == 0 else np.linalg.lstsq(Jb, -J @ v, rcond=None)[0]


class SensorState(_SensorQV):
    name = "estimated"

    def __init__(self, env, **estimator_kwargs):
        from hpe_baselines.estimation.robot import StateEstimator

        super().__init__(env)
        self.estimator = StateEstimator(env, **estimator_kwargs)

    def read(self, obs, dyn: RobotDynamics) -> RobotState:
        obs = np.asarray(obs, float)
        q, v = self._qv(obs, dyn)
        v[:3] = self._no_slip_velocity(dyn, q, v)
        dyn.update(q, v)
        est = self.estimator.update(obs)
        origin = 0.5 * (dyn.foot_pos[0, :2] + dyn.foot_pos[1, :2])  # the estimator's support frame origin
        return RobotState(q, v, est.com_pos + origin, est.com_vel, updated=True)


class FeetEKFState(_SensorQV):
    """The robot's sensors through the walking estimator (6.6, :mod:`hpe_baselines.estimation.walking`): the
    pelvis placed where the feet EKF puts the COM (a world frame in which the loaded foot stays put), the base
    linear velocity from the loaded feet (each foot weighted by its load share; an unloaded foot swings), the
    COM position fed back from the EKF.

    ``velocity`` is where the fed-back COM velocity comes from: ``"fused"`` (the default) the whole-body COM
    velocity J_com v with the base velocity of the feet's kinematics fused with the pelvis accelerometer
    (:class:`~hpe_baselines.estimation.inertial.InertialVelocityFilter`, time constant ``fusion_time`` s, slips
    beyond ``slip_speed`` m/s cut down: right also while a stance foot slides); ``"kinematic"`` J_com v with the
    no-slip base velocity alone, what the kinematics say at this tick (wrong by the slip while a loaded foot
    slides); ``"ekf"`` the EKF's LIPM state (Eq. 6.39), which lags a push by about its duration (README:
    estimation).
    ``contact_point`` is the point of a loaded foot taken not to move: ``"sole"`` (the default) its sole's centre,
    ``"cop"`` its COP from the F/T sensor (right also for a foot that rolls on an edge). The other keywords go to
    the EKF (:func:`~hpe_baselines.estimation.feet.make_feet_ekf`).
    """

    name = "feet_ekf"
    MIN_LOAD_SHARE = 0.1  # a foot carrying less of the weight is not used for the no-slip velocity

    def __init__(self, env, velocity: str = "fused", contact_point: str = "sole", fusion_time: float = 0.2,
                 slip_speed: float | None = 0.1, **ekf_kwargs):
        from hpe_baselines.estimation.inertial import InertialVelocityFilter
        from hpe_baselines.estimation.walking import WalkingStateEstimator

        super().__init__(env)
        self.velocity = check_choice("velocity", velocity, ("ekf", "fused", "kinematic"))
        self.contact_point = check_choice("contact_point", contact_point, ("cop", "sole"))
        self.inertial = InertialVelocityFilter(fusion_time, self.dt, slip_speed)
        self._accel = self.layout["imu_accel"]
        self.estimator = WalkingStateEstimator(env, **ekf_kwargs)

    def reset(self, obs) -> None:
        super().reset(obs)
        self.inertial.reset()

    def read(self, obs, dyn: RobotDynamics) -> RobotState:
        obs = np.asarray(obs, float)
        est = self.estimator.update(obs)
        q, v = self._qv(obs, dyn)
        q[:3] = est.pelvis
        a = min(1.0, max(0.0, est.alpha))
        weights = tuple(w if w >= self.MIN_LOAD_SHARE else 0.0 for w in (a, 1.0 - a))
        contacts = None
        if self.contact_point == "cop":
            m = self.estimator.measurement
            assert m is not None  # the update above set it
            contacts = np.c_[m.cops - m.soles[:, :2], np.zeros(2)]
        v[:3] = self._no_slip_velocity(dyn, q, v, weights, contacts)
        if self.velocity == "fused":  # Pinocchio's base velocity is in the pelvis frame, the filter's in the world
            R = pin.Quaternion(q[6], q[3], q[4], q[5]).toRotationMatrix()  # q[3:7]: the IMU's, x y z w, unit
            v[:3] = R.T @ self.inertial.update(R @ v[:3], R, obs[self._accel])
        dyn.update(q, v)
        com_vel = est.com_vel if self.velocity == "ekf" else dyn.com_vel[:2].copy()
        return RobotState(q, v, est.com_pos, com_vel, updated=True)
