"""Automatic calibration (thesis 7.6): joint zero offsets from known foot poses (7.6.1) and dynamic sensor
offsets by regularized least squares (7.6.2).

Offsets follow the thesis's convention x = x_obs − x_off (the env's ``model_error.sensor_offsets`` adds
x_off to the true readings).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from baselines.wbc.robot_model import RobotModel
from humanoid_push_envs.errors import ConfigError


@dataclass
class KinematicCalibration:
    """Estimated joint zero offsets (rad), the residual before/after (rad or m), and the unobservable
    directions: unit vectors of joint-offset space that no foot-pose measurement can see (the fit leaves
    them at zero, as the regularizer of Eq. 7.22 biases them)."""

    offsets: np.ndarray
    joints: np.ndarray
    residual_before: float
    residual_after: float
    unobservable: np.ndarray  # (k, n_joints)


@dataclass
class FootPoseSample:
    """One calibration sample: measured joint angles (rad), IMU quaternion (w x y z), and the known foot
    placement: world orientations of both feet (3 x 3 each) and the right sole's position from the left (m)."""

    joint_pos: np.ndarray
    imu_quat: np.ndarray
    left_rotation: np.ndarray
    right_rotation: np.ndarray
    feet_delta: np.ndarray


def _foot_residual(robot: RobotModel, joint_pos: np.ndarray, s: FootPoseSample) -> np.ndarray:
    """9 residuals: each foot's orientation error log(R_known^T R_kinematic) and the sole-to-sole vector error."""
    q = robot.q_from_sensors(joint_pos, s.imu_quat)
    pin.forwardKinematics(robot.model, robot.data, q)
    pin.updateFramePlacements(robot.model, robot.data)
    L, R = (robot.data.oMf[i] for i in robot.sole)
    return np.concatenate([pin.log3(s.left_rotation.T @ L.rotation), pin.log3(s.right_rotation.T @ R.rotation),
                           (R.translation - L.translation) - s.feet_delta])


def calibrate_joint_offsets(robot: RobotModel, samples: list[FootPoseSample], joints: np.ndarray,
                            iterations: int = 30, regularization: float = 1e-8) -> KinematicCalibration:
    """Joint zero offsets from known foot placements (7.6.1): Levenberg-Marquardt on the stacked residuals.

    ``joints`` are the indices of the joints to calibrate (the legs); Jacobians by central differences; the
    small ``regularization`` biases unobservable offset combinations to zero (as diag(w) in Eq. 7.22).
    """
    joints = np.asarray(joints)
    if not samples:
        raise ConfigError("calibrate_joint_offsets needs at least one sample")
    n = robot.model.nq - 7
    delta = np.zeros(n)

    def stacked(d):
        return np.concatenate([_foot_residual(robot, s.joint_pos - d, s) for s in samples])

    def jac(d):
        J = np.zeros((9 * len(samples), joints.size))
        for k, j in enumerate(joints):
            e = np.zeros(n)
            e[j] = 1e-6
            J[:, k] = (stacked(d + e) - stacked(d - e)) / 2e-6
        return J

    r0 = stacked(delta)
    cost, lam = float(r0 @ r0), 1e-6
    for _ in range(iterations):
        r, J = stacked(delta), jac(delta)
        H, g = J.T @ J, J.T @ r
        while True:
            step = np.linalg.solve(H + (lam + regularization) * np.eye(joints.size), -g)
            trial = delta.copy()
            trial[joints] += step
            rt = stacked(trial)
            if float(rt @ rt) < cost or lam > 1e6:
                break
            lam *= 10
        if float(rt @ rt) >= cost:
            break
        delta, cost, lam = trial, float(rt @ rt), max(lam / 10, 1e-9)
        if np.abs(step).max() < 1e-10:
            break
    J = jac(delta)
    _, sv, vt = np.linalg.svd(J, full_matrices=True)
    sv = np.concatenate([sv, np.zeros(joints.size - sv.size)]) if sv.size < joints.size else sv
    null = vt[sv < 1e-6 * sv[0]]
    return KinematicCalibration(offsets=delta, joints=joints, residual_before=float(np.abs(r0).max()),
                                residual_after=float(np.abs(stacked(delta)).max()), unobservable=null)
