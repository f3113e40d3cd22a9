"""The hip strategy's momentum plans, feeding the weighted-objective inverse dynamics of Eq. (7.10).

``plan="flywheel"`` (default): the LIPM + flywheel MPC of thesis 3.2.3 / Eqs. (3.27)-(3.28), per axis.

The upper body is the flywheel: θ is the torso's pitch (sagittal) or roll (lateral) from vertical, θ̇ its rate.
The MPC returns the COP δ and the flywheel torque τ under |δ| ≤ support, |τ| ≤ τ_max, |θ| ≤ θ_max; they map
to the whole-body objectives of Eq. (7.10) as

    C̈_des = ω² (C − δ) − τ / (m z0)        (Eq. 3.10, the CMP beyond the COP)
    Ḣ_des,y = τ_x-axis,  Ḣ_des,x = −τ_y-axis   (the moment of the ground force about the COM)
    θ̈_des = τ / I                          (the torso carries the momentum)

Re-planned every ``plan_every`` control ticks (zero-order hold in between) to bound the cost per tick.

``plan="capture_point"``: the literal reading of 7.3 — capture-point feedback asks for its full C̈ (the CMP
may leave the feet), the COP objective holds the COP at that point clipped into the support, Ḣ_des = −K_H H
at low weight, the torso row returns the torso upright. It recovers less (see README).
"""

from __future__ import annotations

import numpy as np

from hpe_baselines.simple_models.controllers import FlywheelMPC
from humanoid_push_envs.core.capture import lipm_omega
from humanoid_push_envs.core.errors import check_choice, check_range
from humanoid_push_envs.models.simple import SimpleModelParams


class HipPlanner:
    def __init__(self, mass: float, com_height: float, half_support: tuple[tuple[float, float], tuple[float, float]],
                 inertia: float, tau_max: float, theta_max: float, horizon: float = 0.6,
                 dt: float = 0.04, plan_every: int = 4, Q=(1e3, 10.0, 10.0, 1.0), R=(1e-2, 1e-5)):
        """half_support: ((back, front) along x, (right, left) along y) of the support about its centre (m).
        inertia, tau_max, theta_max: the flywheel (kg·m², N·m, rad); :class:`HipStrategy` takes them from the
        robot description (``HumanoidParams.flywheel_*``, Table 4.1's for the presets).
        Q, R: the MPC weights on [x, θ, ẋ, θ̇] and [δ, τ]; the default penalizes the upper-body angle less than
        the thesis's 3.28 example (1e3 each), so the momentum budget up to θ_max is actually used."""
        self.plan_every = int(check_range("plan_every", plan_every, 1, 100))
        self.params = []
        self.mpc = []
        for lo, hi in half_support:
            p = SimpleModelParams(mass=mass, com_height=com_height, foot_front=hi, foot_back=lo,
                                  foot_width=abs(hi - lo), stance_width=0.0, flywheel_inertia=inertia,
                                  tau_max=tau_max, theta_max=theta_max)  # one axis: width and stance unused
            self.params.append(p)
            self.mpc.append(FlywheelMPC(p, horizon=horizon, dt=dt, Q=Q, R=R))
        self._tick = 0
        self._u = np.zeros((2, 2))

    def reset(self) -> None:
        self._tick = 0
        self._u[:] = 0.0

    def plan(self, com_rel: np.ndarray, com_vel: np.ndarray, theta: np.ndarray, theta_dot: np.ndarray):
        """(δ (2,), τ (2,)) per axis from the COM relative to the support centre and the torso angles."""
        if self._tick % self.plan_every == 0:
            for ax in (0, 1):
                self._u[ax] = self.mpc[ax](np.array([com_rel[ax], theta[ax], com_vel[ax], theta_dot[ax]]))
        self._tick += 1
        return self._u[:, 0].copy(), self._u[:, 1].copy()

    @property
    def statuses(self) -> list[str]:
        return [m.last_status.value for m in self.mpc]


class HipStrategy:
    """Objectives (C̈_des, Ḣ_des, COP_des, torso ω̇_des) of Eq. (7.10) for the hip strategy, world frame.

    Args:
        policy_cfg: the :class:`~hpe_baselines.wbc.standing.StandingConfig` (gains, contact limits, ``hip_plan``,
            ``flywheel`` kwargs of :class:`HipPlanner`).
        feedback: the policy's capture-point feedback, ``(com, com_vel, target, height) -> (C̈_des, COP_des)``.
    """

    def __init__(self, policy_cfg, feedback, robot):
        self.cfg, self.robot = policy_cfg, robot  # robot: the HumanoidParams (flywheel limits)
        self.plan_kind = check_choice("hip_plan", policy_cfg.hip_plan, ("flywheel", "capture_point"))
        self.feedback = feedback
        self.planner: HipPlanner | None = None

    def reset(self) -> None:
        if self.planner is not None:
            self.planner.reset()

    @property
    def statuses(self) -> list[str] | None:
        return None if self.planner is None else self.planner.statuses

    @staticmethod
    def _tilt(d) -> tuple[np.ndarray, np.ndarray]:
        """Torso tilt toward +x and +y (rad) and the torso's angular velocity (world, rad/s)."""
        R = d.frame_pose(d.torso).rotation
        return np.array([np.arctan2(R[0, 2], R[2, 2]), np.arctan2(R[1, 2], R[2, 2])]), d.frame_velocity(d.torso)[3:]

    def objectives(self, d, com, com_vel, feet_center, height_ref: float):
        c = self.cfg
        z0 = com[2] - d.feet_mid[2]
        az = c.height_kp * (height_ref - com[2]) - c.height_kd * com_vel[2]
        theta, w = self._tilt(d)
        if self.plan_kind == "capture_point":
            acc, cmp = self.feedback(com, com_vel, feet_center, z0)
            lo = d.foot_pos[:, :2].min(axis=0) - [c.contact.foot_half_length, c.contact.foot_half_width]
            hi = d.foot_pos[:, :2].max(axis=0) + [c.contact.foot_half_length, c.contact.foot_half_width]
            tilt = np.cross(d.frame_pose(d.torso).rotation[:, 2], [0.0, 0.0, 1.0])
            torso_acc = c.torso_kp / 10 * tilt - c.torso_kd / 10 * w
            return acc, -c.momentum_damping * d.h[3:], np.clip(cmp, lo, hi), torso_acc
        if self.planner is None:
            half_y = 0.5 * abs(d.foot_pos[0, 1] - d.foot_pos[1, 1]) + c.contact.foot_half_width
            hl = c.contact.foot_half_length
            p = self.robot  # the robot description's flywheel, unless the config's ``flywheel`` overrides it
            fw = {"inertia": p.flywheel_inertia, "tau_max": p.flywheel_torque_limit,
                  "theta_max": p.flywheel_angle_limit, **c.flywheel}
            self.planner = HipPlanner(d.mass, z0, ((-hl, hl), (-half_y, half_y)), **fw)
        inertia = self.planner.params[0].flywheel_inertia
        rate = np.array([d.h[4], -d.h[3]]) / inertia  # the flywheel's rate: centroidal momentum / I
        delta, tau = self.planner.plan(com[:2] - feet_center, com_vel[:2], theta, rate)
        acc_xy = lipm_omega(z0) ** 2 * (com[:2] - feet_center - delta) - tau / (d.mass * z0)
        torso_acc = np.array([-tau[1] / inertia, tau[0] / inertia, -c.torso_kd / 10 * w[2]])
        return (np.array([acc_xy[0], acc_xy[1], az]), np.array([-tau[1], tau[0], 0.0]), feet_center + delta,
                torso_acc)
