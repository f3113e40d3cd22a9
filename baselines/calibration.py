"""Automatic calibration (thesis 7.6): joint zero offsets from known foot poses (7.6.1) and dynamic sensor
offsets by regularized least squares (7.6.2).

Offsets follow the thesis's convention x = x_obs − x_off (the env's ``model_error.sensor_offsets`` adds
x_off to the true readings).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from hpe_baselines.robot_model import RobotModel
from humanoid_push_envs.core.constants import GRAVITY
from humanoid_push_envs.core.errors import ConfigError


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


@dataclass
class DynamicCalibration:
    """Offsets x_off (observed − true) of the joint torque sensors (n, N·m), the foot F/T sensors (6 each, force
    N then torque N·m, sensor frame), and the hose force on the pelvis (3, N, world frame); the rank of the
    stacked system and its size."""

    joint_torque: np.ndarray
    ft_l: np.ndarray
    ft_r: np.ndarray
    hose_force: np.ndarray
    rank: int
    unknowns: int


def dynamic_offset_system(robot: RobotModel, joint_pos: np.ndarray, imu_quat: np.ndarray, joint_torque: np.ndarray,
                          ft_l: np.ndarray, ft_r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A z = b of Eq. (7.21) for one static sample, z = (τ_off, W_off,L, W_off,R, F_H).

    Static balance of the whole robot: g(q) = S τ + Σ J_ftᵀ W_ground + J_Hᵀ F_H, where the ground wrench on each
    foot, expressed at its F/T site, is −W_ft − W_foot weight (the sensor reads the shin's wrench on the foot),
    τ = τ_obs − τ_off and W_ft = W_obs − W_off. (q̈ = 0: the robot is held still, the thesis's large weights.)
    """
    m, d = robot.model, robot.data
    q = robot.q_from_sensors(joint_pos, imu_quat)
    pin.forwardKinematics(m, d, q)
    pin.updateFramePlacements(m, d)
    pin.computeJointJacobians(m, d, q)
    g = pin.computeGeneralizedGravity(m, d, q)
    nv, n = m.nv, m.nv - 6
    S = np.zeros((nv, n))
    S[6:] = np.eye(n)
    A = [-S]
    b = g - S @ joint_torque
    for fid, w_obs in zip(robot.ft, (ft_l, ft_r)):
        J = pin.getFrameJacobian(m, d, fid, pin.LOCAL)
        R = d.oMf[fid].rotation
        f_g = R.T @ np.array([0.0, 0.0, -robot.foot_mass * GRAVITY])
        w_g = np.concatenate([f_g, np.cross(robot.foot_com, f_g)])
        A.append(J.T)
        b = b + J.T @ (w_obs + w_g)
    JH = pin.getFrameJacobian(m, d, robot.pelvis, pin.LOCAL_WORLD_ALIGNED)[:3]
    A.append(JH.T)
    return np.hstack(A), b


OFFSET_GROUPS = ("joint_torque", "ft_force", "ft_torque", "hose")


def _group_mask(n: int, groups) -> np.ndarray:
    k = n + 15
    idx = {"joint_torque": list(range(n)), "ft_force": [n, n + 1, n + 2, n + 6, n + 7, n + 8],
           "ft_torque": [n + 3, n + 4, n + 5, n + 9, n + 10, n + 11], "hose": [n + 12, n + 13, n + 14]}
    mask = np.zeros(k, dtype=bool)
    for g in groups:
        if g not in idx:
            raise ConfigError(f"offset group {g!r} is unknown; choose from {OFFSET_GROUPS}")
        mask[idx[g]] = True
    return mask


def calibrate_dynamic_offsets(robot: RobotModel, samples: list[tuple[np.ndarray, ...]],
                              estimate=OFFSET_GROUPS, weight: float = 1e-6, fixed_weight: float = 1e8
                              ) -> DynamicCalibration:
    """Regularized least squares of Eq. (7.22), (AᵀA + diag(w)) z = Aᵀ b, over static samples of
    (joint angles, IMU quaternion, joint torques, left F/T, right F/T).

    The weights bias each offset to zero: ``weight`` for the groups in ``estimate``, ``fixed_weight`` (in effect
    "known to be zero") for the others. The thesis solves every timestep for 100 steps and averages; with a
    static robot that equals one solve of the stacked system, done here.

    Identifiability (measured, tests/test_calibration.py): the ankle joints' torque sensors and the F/T torque
    components about the same axes enter the equations identically, and the F/T force offsets trade against the
    hose force up to posture-dependent moment arms, so estimating every group at once from standing postures is
    ill-conditioned (smallest singular values ~1e-5 of the largest); estimate the groups that are unknown.
    """
    rows = [dynamic_offset_system(robot, *s) for s in samples]
    A = np.vstack([r[0] for r in rows])
    b = np.concatenate([r[1] for r in rows])
    n = robot.model.nv - 6
    w = np.where(_group_mask(n, estimate), weight, fixed_weight)
    z = np.linalg.solve(A.T @ A + np.diag(w), A.T @ b)
    rank = int(np.linalg.matrix_rank(A[:, w < fixed_weight], tol=1e-8 * np.abs(A).max()))
    return DynamicCalibration(joint_torque=z[:n], ft_l=z[n:n + 6], ft_r=z[n + 6:n + 12], hose_force=z[n + 12:],
                              rank=rank, unknowns=int(np.sum(w < fixed_weight)))
