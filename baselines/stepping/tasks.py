"""The stepping policy's force controller: the tasks of 5.6.5 in the weighted-objective inverse dynamics (7.3).

Per tick, given the desired COM acceleration and the feet in contact:

* COM: C̈_des (all three axes; its horizontal part from the plan's capture point, see the policy);
* angular momentum: Ḣ_des = −K_H L (``momentum_damping``; weight 0 when it is 0);
* torso (5.25's role): ω̇_des = K_p e_R − K_d ω toward upright at the feet's mean heading (or ``heading``);
* swing foot (Eq. 5.34): P̈_des = P̈_traj + K_p (P_traj − P) + K_d (Ṗ_traj − Ṗ), the sole kept flat at its
  lift-off heading (or ``heading``); past the planned touchdown the target keeps descending (late touchdown);
* posture (5.24's role, as an acceleration task): q̈_des = K_p (q_ref − q) − K_d q̇, the upper body toward the
  home pose, the legs (weighted ``leg_posture_weight``) toward the joint angles of the last touchdown, so
  the legs are free to do what the COM and the swing foot ask, or (``leg_posture="ik"``) toward the IK's
  reference of 7.2.1 on the planned features, with its velocity (:mod:`hpe_baselines.stepping.posture`); with
  ``hip_yaw_weight`` the hip-yaw joints instead toward home at that weight (the free pelvis is otherwise the
  force controller's yaw reaction wheel).

**Decision.** Once a step is planned the torques come from the weighted-objective inverse
dynamics of 7.3 (:class:`~hpe_baselines.wbc.weighted_id.WeightedInverseDynamics`: one QP over q̈, τ and the
stance wrenches, with the stance contact, friction, COP and torque limits as constraints) rather than from
DBFC's fixed-wrench pseudo-inverse (5.6.5). DBFC distributes the COM wrench first and cannot trade the torso,
COM and swing tasks against each other on one foot; measured, the DBFC version pitched the torso or slid the
stance foot after every step and recovered nothing beyond the ankle strategy, while this QP stands on one foot
with the swing foot on its trajectory to the millimetre. Same tasks as 5.6.5: the COM (5.33's role), the
torso (5.25), the swing foot (5.34), a joint posture (5.24's role, toward the IK reference of 7.2.1).

Output: τ (N·m) within the torque limits; never NaN (a failed QP returns its last good solution, flagged in
``diag["wid_ok"]``, and the joint posture PD alone before any success).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pinocchio as pin

from hpe_baselines.stepping.posture import IKPosture
from hpe_baselines.wbc.swing import SwingTrajectory
from hpe_baselines.wbc.weighted_id import WeightedIDConfig, WeightedInverseDynamics


def _heading(R: np.ndarray) -> float:
    return float(np.arctan2(R[1, 0], R[0, 0]))


class StepTasks:
    """Builds the rows for :class:`WeightedInverseDynamics` and solves them (see the module docstring)."""

    def __init__(self, stand, cfg):
        self.cfg = cfg
        self.dyn, self.limits = stand.dyn, stand.limits
        self.task_residual = stand.task_residual  # the caller's offset to C̈_des and Ḣ_des (wbc.task_residual)
        self.home = stand.home
        c = stand.cfg.contact
        self.wid = WeightedInverseDynamics(stand.dyn, stand.limits, WeightedIDConfig(
            weights=dict(cfg.weights, ANG=cfg.weights["ANG"] if cfg.momentum_damping else 0.0),
            contact=dataclasses.replace(stand.cfg.contact, foot_half_length=cfg.support_scale * c.foot_half_length,
                                        foot_half_width=cfg.support_scale * c.foot_half_width,
                                        corner=2.0)))  # SteppingConfig.corner cuts the standing phase's only
        names = stand.desc.joint_names
        self.legs = np.array([any(k in n for k in ("hip", "knee", "ankle")) for n in names])
        #: the hip-yaw joints: with ``hip_yaw_weight`` set, held at their home angle (the pelvis faces the feet)
        self.hip_yaw = np.array(["hip_yaw" in n for n in names])
        self.posture_weights = np.where(self.legs, cfg.leg_posture_weight, 1.0)
        self._touchdown_ref = self.legs.copy()
        if cfg.hip_yaw_weight is not None:
            self.posture_weights[self.hip_yaw] = cfg.hip_yaw_weight
            self._touchdown_ref &= ~self.hip_yaw
        self.q_min, self.q_max = np.asarray(stand.desc.joint_ranges, float).T
        self.ik = IKPosture(stand.desc, self.home, stand.dt) if cfg.leg_posture == "ik" else None
        m = stand.dyn.model
        self._hips = [m.frames[m.getFrameId(f"{s}_thigh")].parentJoint for s in ("l", "r")]
        self._ankles = [m.frames[m.getFrameId(f"{s}_foot")].parentJoint for s in ("l", "r")]
        knee = m.frames[m.getFrameId("l_shank")].parentJoint
        a = float(np.linalg.norm(m.jointPlacements[knee].translation))  # thigh: hip -> knee (m)
        b = float(np.linalg.norm(m.jointPlacements[self._ankles[0]].translation))  # shank: knee -> ankle
        #: hip-to-ankle distance with the knee bent by ``min_knee_bend`` (m): the longest leg the COM height uses
        self.leg_reach = float(np.sqrt(a * a + b * b + 2 * a * b * np.cos(cfg.min_knee_bend)))
        self.reset()

    def max_com_height(self, d, soles: np.ndarray, hip_shift: np.ndarray | None = None) -> float:
        """Highest COM z (m, world) that keeps every hip within ``leg_reach`` of its ankle, for the sole
        centres ``soles`` (2 × 3: left, right; NaN rows are skipped) with the hips moved horizontally by
        ``hip_shift`` (m) — the LIPM's constant height would straighten the back leg of a long step."""
        best = math.inf
        sx, sy = (0.0, 0.0) if hip_shift is None else (float(hip_shift[0]), float(hip_shift[1]))
        oMi, r2 = d.data.oMi, self.leg_reach ** 2
        for i in range(2):
            px, py, pz = soles[i].tolist()
            if math.isnan(px):
                continue
            hx, hy, hz = oMi[self._hips[i]].translation.tolist()
            ankle_height = float(oMi[self._ankles[i]].translation[2] - d.foot_pos[i, 2])
            dxy = float(np.hypot(hx + sx - px, hy + sy - py))
            reach = math.sqrt(max(r2 - dxy ** 2, 0.0))
            best = min(best, pz + ankle_height + reach - (hz - float(d.com[2])))
        return best

    def reset(self) -> None:
        #: a fixed heading (rad, world yaw) for the torso and the swing foot (the walker's walking direction);
        #: ``None``: the torso follows the feet's mean heading and a swing foot keeps its lift-off heading
        self.heading: float | None = None
        self.started = False
        self.q_ref = self.home.copy()
        self.v_ref = np.zeros_like(self.home)  # the posture task's reference joint velocity (the IK's; else 0)
        self.last_swing_target: np.ndarray | None = None
        self._swing_ik: tuple | None = None  # (foot, position, velocity, rotation) of this tick's swing target
        self._swing_rot: np.ndarray | None = None

    def start(self, d) -> None:
        """The first step of an episode: the legs' reference becomes their current angles."""
        self.started = True
        self.touchdown(d)

    def touchdown(self, d) -> None:
        self.q_ref[self._touchdown_ref] = d.q[7:][self._touchdown_ref]
        self.v_ref[:] = 0.0
        self._swing_rot = None
        if self.ik is not None:
            self.ik.resync(d)

    def swing_row(self, d, i: int, traj: SwingTrajectory, t: float, late: float) -> tuple[int, np.ndarray]:
        """(foot, P̈_des (6,)) of Eq. (5.34) for the swinging foot ``i`` (world frame, m/s² and rad/s²)."""
        c = self.cfg
        pd, vd, ad = traj.at(t)
        if late > 0.0:
            pd = pd - [0.0, 0.0, c.landing_speed * late]
            vd = vd - [0.0, 0.0, c.landing_speed]
        if self._swing_rot is None:
            yaw = _heading(d.foot_rot[i]) if self.heading is None else self.heading
            self._swing_rot = pin.rpy.rpyToMatrix(0.0, 0.0, yaw)
        v6 = d.J_feet[i] @ d.v
        R = d.foot_rot[i]
        err = pd - d.foot_pos[i]
        norm = float(np.linalg.norm(err))
        if norm > c.swing_max_error:  # a foot far off its path is pulled back at a bounded rate, not flung
            err *= c.swing_max_error / norm
        lin = ad + c.swing_kp * err + c.swing_kd * (vd - v6[:3])
        ang = c.swing_kp * (R @ pin.log3(R.T @ self._swing_rot)) - c.swing_kd * v6[3:]
        self.last_swing_target = pd
        self._swing_ik = (i, pd, vd, self._swing_rot)
        return i, np.concatenate([lin, ang])

    def torques(self, d, st, acc: np.ndarray, contacts, swing, cop: np.ndarray, diag: dict,
                com_ref: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
        """τ for this tick; ``com_ref``: the planned COM position and velocity (3,) (m, m/s), which the IK posture
        (``leg_posture="ik"``) tracks."""
        c = self.cfg
        yaw = 0.5 * (_heading(d.foot_rot[0]) + _heading(d.foot_rot[1])) if self.heading is None else self.heading
        R = d.frame_pose(d.torso).rotation
        R_des = pin.rpy.rpyToMatrix(0.0, 0.0, yaw)
        err = R @ pin.log3(R.T @ R_des)
        torso_acc = c.torso_kp * err - c.torso_kd * d.frame_velocity(d.torso)[3:]
        q, qd = st.q[7:], st.v[6:]
        if self.ik is not None and com_ref is not None:
            q_ik, v_ik = self.ik.update(self._swing_ik if swing is not None else None, *com_ref, R_des)
            rows = self._touchdown_ref
            self.q_ref[rows], self.v_ref[rows] = q_ik[rows], v_ik[rows]
            diag["ik_posture"] = q_ik
        self._swing_ik = None
        posture = c.posture_kp * (self.q_ref - q) + c.posture_kd * (self.v_ref - qd)
        acc, hdot = self.task_residual.apply(acc, -c.momentum_damping * d.h[3:])
        res = self.wid.solve(acc, hdot, None, torso_acc, contacts, swing, posture,
                             self.posture_weights, (self.q_min, self.q_max, c.limit_horizon))
        tau = res.tau
        if not res.ok and self.wid._last is None:  # nothing solved yet: the joint PD toward the reference
            tau = 0.1 * self.limits / 0.15 * (self.q_ref - q) - 0.01 * self.limits / 0.15 * qd
        if not np.isfinite(tau).all():
            tau = np.zeros_like(tau)
            diag["nan_fallback"] = True
        diag.update(com_acc_des=acc, cop_des=cop, contacts=tuple(contacts), contact_forces=res.F, wid_ok=res.ok,
                    wid_status=res.status, wrench_solved=res.wrench)
        return np.minimum(np.maximum(tau, -self.limits), self.limits)  # np.clip's result, fewer calls
