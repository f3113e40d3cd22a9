"""COM state estimation from the humanoid's own sensors (thesis 6.5.1): forward kinematics of joint angles
and IMU orientation for the COM (Eqs. 6.29-6.32), foot force/torque sensors for the COP (Eq. 6.33), and one
Kalman filter F_{i|j} per horizontal axis.

Frame: the *support frame* has its origin at the mid-point of the two sole centres (from kinematics,
whether or not a foot is loaded) and world-aligned axes (the IMU gives the orientation). Standing, it is
fixed to the ground; the thesis references the left foot instead (Eq. 6.32), which differs only by a
constant. (A walking estimator needs the feet EKF of 6.6 instead, :mod:`hpe_baselines.estimation.feet`.) The
filters take u = 0 (the COP as a random walk, its rate unmeasured).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hpe_baselines.estimation.kalman import KalmanFilter
from hpe_baselines.estimation.models import build_model
from hpe_baselines.robot_model import RobotModel
from humanoid_push_envs.core.capture import lipm_omega
from humanoid_push_envs.core.constants import GRAVITY


@dataclass
class EstimatedState:
    """Estimate in the support frame (m, m/s); ``disturbance`` is the filter's u_x (m/s²) or Δx (m) per axis."""

    com_pos: np.ndarray  # (2,) horizontal, from the filter
    com_vel: np.ndarray  # (2,)
    cop: np.ndarray  # (2,)
    com_height: float  # from kinematics (m above the soles)
    disturbance: dict
    measured_com: np.ndarray  # (2,) raw kinematic COM
    measured_cop: np.ndarray  # (2,) raw COP from the F/T sensors
    support_origin: np.ndarray  # (3,) in the pelvis-origin frame


@dataclass
class FootMeasurements:
    """One observation's kinematics and F/T data, in the pelvis-origin world-aligned frame (m, N)."""

    com: np.ndarray  # (3,) COM from forward kinematics
    soles: np.ndarray  # (2, 3) sole centres, left first
    cops: np.ndarray  # (2, 2) each foot's COP (the ankle's projection when unloaded)
    loads: np.ndarray  # (2,) vertical ground loads (N, ≥ 0)
    force: np.ndarray  # (2,) total horizontal ground force (N)


class StateEstimator:
    """One interface for the reference policies: ``reset(obs)``, then ``update(obs) -> EstimatedState``.

    Args:
        env: a HumanoidPush MuJoCo env (for its layout, model description and control period).
        process, sensors: the filter F_{sensors|process} of Table 6.1 (default F_{12|2}, the thesis's choice
            on the robot, 6.7).
    """

    def __init__(self, env, process: str = "A2", sensors: str = "S12", **model_kwargs):
        u = env.unwrapped
        self.layout, self.desc, self.dt = u.obs_layout, u.desc, u.control_dt
        self.robot = RobotModel(self.desc)
        self.process, self.sensors = process, sensors
        self._model_kwargs = model_kwargs
        model = self.robot.model
        self._foot_mass = float(model.inertias[model.frames[self.robot.ankle[0]].parentJoint].mass)
        self._filters: list[KalmanFilter] = []
        self._ft = np.r_[self.layout["ft_l"], self.layout["ft_r"]]  # the observation indices of both F/T wrenches

    # --- measurements -----------------------------------------------------------------------------
    def measure_feet(self, obs: np.ndarray) -> FootMeasurements:
        """Kinematics (Eqs. 6.29-6.31) and the per-foot F/T COPs and loads (Eq. 6.33) of one observation."""
        L = self.layout
        q = self.robot.q_from_sensors(obs[L["joint_pos"]], obs[L["imu_quat"]])
        k = self.robot.kinematics(q)
        R = k["ankle_rot"]  # (2, 3, 3) foot frames, left first
        w = obs[self._ft].reshape(2, 6).astype(float)  # each ankle's F/T wrench (force, torque), left first
        # Ground reaction on each foot in its foot frame (the sensor reads shin-on-foot; foot mass neglected
        # except for its weight, Rᵀ m_f g = m_f g R[2, :]): f = -f_s + m_f g, n = -n_s about the ankle.
        f, n = self._foot_mass * GRAVITY * R[:, 2, :] - w[:, :3], -w[:, 3:]
        h = self.desc.segments.ankle_height
        loaded = f[:, 2] > 1e-6
        fz_safe = np.where(loaded, f[:, 2], 1.0)
        p_local = np.empty((2, 3))
        p_local[:, 0] = np.where(loaded, (-n[:, 1] - h * f[:, 0]) / fz_safe, 0.0)
        p_local[:, 1] = np.where(loaded, (n[:, 0] - h * f[:, 1]) / fz_safe, 0.0)
        p_local[:, 2] = -h
        cops = k["ankle_pos"] + np.einsum("ijk,ik->ij", R, p_local)
        fw = np.einsum("ijk,ik->ij", R, f)  # the ground reactions in the world frame
        return FootMeasurements(k["com"], k["soles"], cops[:, :2], np.maximum(fw[:, 2], 0.0), fw[0, :2] + fw[1, :2])

    def _measure(self, obs: np.ndarray):
        m = self.measure_feet(obs)
        origin = m.soles.mean(axis=0)
        total = m.loads.sum()
        cop = (m.cops * m.loads[:, None]).sum(axis=0) / total if total > 1e-6 else origin[:2]
        return m.com - origin, cop - origin[:2], m.force, origin

    # --- filter ------------------------------------------------------------------------------------
    def reset(self, obs: np.ndarray) -> EstimatedState:
        com, cop, force, origin = self._measure(obs)
        omega = lipm_omega(com[2])
        self._filters = []
        for axis in (0, 1):
            m = build_model(self.process, self.sensors, dt=self.dt, omega=omega, mass=self.desc.total_mass,
                            **self._model_kwargs)
            x0 = np.zeros(m.A.shape[0])
            x0[0], x0[2] = com[axis], cop[axis]
            self._filters.append(KalmanFilter(m, x0=x0, P0=1e-4))
        return self._state(com, cop, origin)

    def update(self, obs: np.ndarray) -> EstimatedState:
        if not self._filters:
            return self.reset(obs)
        com, cop, force, origin = self._measure(obs)
        for axis, kf in enumerate(self._filters):
            y = {"S1": com[axis], "S2": cop[axis], "S3": force[axis]}
            kf.step(0.0, [y[s] for s in kf.model.sensors])
        return self._state(com, cop, origin)

    def _state(self, com, cop, origin) -> EstimatedState:
        f = self._filters
        dist = {}
        for name in ("ux", "dx"):
            if name in f[0].model.state_names:
                dist[name] = np.array([kf.get(name) for kf in f])
        return EstimatedState(com_pos=np.array([kf.x[0] for kf in f]), com_vel=np.array([kf.x[1] for kf in f]),
                              cop=np.array([kf.x[2] for kf in f]), com_height=float(com[2]), disturbance=dist,
                              measured_com=com[:2].copy(), measured_cop=cop.copy(), support_origin=origin)


def truth_in_support_frame(info: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Privileged COM position, velocity and COP in the same support frame (origin between the soles)."""
    origin = info["foot_pos"].mean(axis=0)
    return info["com_pos"][:2] - origin[:2], info["com_vel"][:2], info["cop"] - origin[:2]
