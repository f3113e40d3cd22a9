"""COM and feet estimation while walking (thesis 6.6 on the robot's sensors): the feet-extension EKF of
:mod:`hpe_baselines.estimation.feet` fed by the kinematic / IMU / F-T measurements of 6.5.1.

The standing estimator (:class:`~hpe_baselines.estimation.robot.StateEstimator`) works in a support frame at the
middle of the soles, which moves with the swing foot; walking needs a world frame in which the loaded foot
stays put. Here the EKF state (Eq. 6.39) holds the COM, both feet, their COPs, the load share α and an external
force in a world frame whose origin is the middle of the soles at reset (world-aligned axes from the IMU), and
its α-dependent foot process noise (Fig. 6.14) nails a loaded foot to the ground while an unloaded one moves:

* measurements (6.40), every control tick: each sole relative to the COM (forward kinematics of the joint angles
  and the IMU orientation, Eqs. 6.29-6.31), each foot's COP offset from its sole (ankle F/T, Eq. 6.33) and
  α = F_L / (F_L + F_R) from the vertical loads; with ``accel_std`` the pelvis IMU's horizontal acceleration
  (world axes) as the COM's, and with ``force_input`` the F/T sensors' horizontal ground force over the mass
  as the process's contact acceleration (:func:`~hpe_baselines.estimation.feet.make_feet_ekf`);
* outputs: the COM position and velocity (world), the feet, α, and the pelvis position that places the
  kinematic model on the estimated COM (the policies' world frame: the swing foot's trajectory and the
  footsteps stay fixed on the ground while the robot walks).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from hpe_baselines.estimation.feet import (
    IA,
    IFX,
    IFY,
    IVX,
    IVY,
    IX,
    IXCL,
    IXCR,
    IXL,
    IXR,
    IY,
    IYCL,
    IYCR,
    IYL,
    IYR,
    check_feet_ekf_options,
    make_feet_ekf,
)
from hpe_baselines.estimation.feet import N as NX
from hpe_baselines.estimation.robot import FootMeasurements, StateEstimator
from humanoid_push_envs.core.capture import lipm_omega

_FEET = ((IXL, IYL, IXCL, IYCL), (IXR, IYR, IXCR, IYCR))


@dataclass
class WalkingEstimate:
    """World frame (origin: the middle of the soles at reset), m and m/s."""

    com_pos: np.ndarray  # (2,)
    com_vel: np.ndarray  # (2,)
    feet: np.ndarray  # (2, 2) sole centres, left first
    alpha: float  # left foot's share of the vertical load
    external: np.ndarray  # (2,) the EKF's external-force state (N/kg)
    pelvis: np.ndarray  # (3,) pelvis position that puts the kinematic COM on the estimate (z: soles on z = 0)


class WalkingStateEstimator:
    """``reset(obs)``, then ``update(obs) -> WalkingEstimate`` once per control tick (see the module docstring).

    ``ekf_kwargs`` go to :func:`~hpe_baselines.estimation.feet.make_feet_ekf` (process and measurement noise).
    """

    def __init__(self, env, **ekf_kwargs):
        self.sensors = StateEstimator(env)  # its kinematics and F/T measurement (the filters are not used)
        self.dt = env.unwrapped.control_dt
        check_feet_ekf_options(ekf_kwargs)
        self._ekf_kwargs = ekf_kwargs
        self._force = bool(ekf_kwargs.get("force_input", False))
        u = env.unwrapped
        accel_rows = ekf_kwargs.get("accel_std") is not None
        self._imu = (u.obs_layout["imu_quat"], u.obs_layout["imu_accel"]) if accel_rows else None
        self._mass = float(u.desc.total_mass)
        self.ekf = None
        #: the last tick's kinematics and F/T data (pelvis-origin world-aligned frame)
        self.measurement: FootMeasurements | None = None

    @staticmethod
    def _alpha(m: FootMeasurements) -> float:
        total = float(m.loads.sum())
        return 0.5 if total < 1e-6 else float(m.loads[0] / total)

    def _y(self, m: FootMeasurements, obs: np.ndarray, u: np.ndarray | None) -> np.ndarray:
        """The measurement vector of Eq. (6.40), then the IMU's rows when on (less the input u when given)."""
        rel = m.soles[:, :2] - m.com[:2]
        off = m.cops - m.soles[:, :2]
        y = [rel[0, 0], off[0, 0], rel[0, 1], off[0, 1], rel[1, 0], off[1, 0], rel[1, 1], off[1, 1], self._alpha(m)]
        if self._imu is not None:  # proper acceleration in the pelvis frame -> world axes (gravity is vertical)
            qw, qx, qy, qz = (float(c) for c in obs[self._imu[0]])
            acc = (pin.Quaternion(qw, qx, qy, qz).normalized().toRotationMatrix() @ obs[self._imu[1]])[:2]
            y += list(acc if u is None else acc - u)
        return np.array(y)

    def _input(self, m: FootMeasurements) -> np.ndarray | None:
        """The process input of ``force_input``: the horizontal ground force over the mass (m/s², world axes)."""
        return m.force / self._mass if self._force else None

    def reset(self, obs: np.ndarray) -> WalkingEstimate:
        m = self.sensors.measure_feet(np.asarray(obs, float))
        origin = m.soles[:, :2].mean(axis=0)  # the world origin, in the pelvis frame
        x0 = np.zeros(NX)
        x0[[IX, IY]] = m.com[:2] - origin
        for i, (ix, iy, icx, icy) in enumerate(_FEET):
            x0[[ix, iy]] = m.soles[i, :2] - origin
            x0[[icx, icy]] = m.cops[i] - m.soles[i, :2]
        x0[IA] = self._alpha(m)
        omega = lipm_omega(float(m.com[2] - m.soles[:, 2].min()))
        self.ekf = make_feet_ekf(omega, self.dt, x0, **self._ekf_kwargs)
        return self._estimate(m)

    def update(self, obs: np.ndarray) -> WalkingEstimate:
        if self.ekf is None:
            return self.reset(obs)
        obs = np.asarray(obs, float)
        m = self.sensors.measure_feet(obs)
        u = self._input(m)
        self.ekf.step(self._y(m, obs, u), u)
        return self._estimate(m)

    def _estimate(self, m: FootMeasurements) -> WalkingEstimate:
        assert self.ekf is not None
        self.measurement = m
        X = self.ekf.x
        com = X[[IX, IY]].copy()
        pelvis = np.array([*(com - m.com[:2]), -float(m.soles[:, 2].min())])
        return WalkingEstimate(com, X[[IVX, IVY]].copy(), np.array([X[[f[0], f[1]]] for f in _FEET]),
                               float(X[IA]), X[[IFX, IFY]].copy(), pelvis)
