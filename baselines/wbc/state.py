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

import numpy as np

from hpe_baselines.wbc.dynamics import RobotDynamics, mujoco_to_pin_q, mujoco_velocity_to_pin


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


class SensorState:
    name = "estimated"

    def __init__(self, env, **estimator_kwargs):
        from hpe_baselines.estimation.robot import StateEstimator

        u = env.unwrapped
        self.layout, self.dt = u.obs_layout, u.control_dt
        self.estimator = StateEstimator(env, **estimator_kwargs)
        self._prev_q: np.ndarray | None = None

    def reset(self, obs) -> None:
        self.estimator.reset(np.asarray(obs, float))
        self._prev_q = None

    def read(self, obs, dyn: RobotDynamics) -> RobotState:
        L = self.layout
        obs = np.asarray(obs, float)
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
        # base linear velocity from the no-slip feet: J_b,lin v_lin = −(J v)|_{v_lin = 0}
        J = np.vstack(dyn.foot_jacobians(q))
        v[:3] = np.linalg.lstsq(J[:, :3], -J @ v, rcond=None)[0]
        dyn.update(q, v)
        est = self.estimator.update(obs)
        origin = 0.5 * (dyn.foot_pos[0, :2] + dyn.foot_pos[1, :2])  # the estimator's support frame origin
        return RobotState(q, v, est.com_pos + origin, est.com_vel, updated=True)
