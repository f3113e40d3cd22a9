"""The standing push-recovery reference policy (thesis 5.6.1-5.6.2, Fig. 5.1, and 7.3 for the hip strategy).

    COM state → COM feedback → COM wrench → contact wrenches → DBFC(-VMC) torques + joint PD bias → action

* COM feedback: capture-point feedback (default) — COP_des = ξ + k_ξ (ξ − ξ_des), C̈_des = ω² (C − COP_des)
  — or the COM PD of Eq. (5.23), C̈_des = K_p (C_des − C) − K_d Ċ (the printed sign is a slip: as printed
  it is unstable). Height: PD to the initial COM height. ξ_des is the centre of the feet, shifted by the
  COP integral of Eq. (5.31) when ``cop_ki`` > 0.
* ``strategy="ankle"``: Ḣ_des = −K_H H (the dissipating form of 5.7), contact QP (5.3-5.12), torso posture
  task (5.25-5.27), DBFC (5.18-5.19).
* ``strategy="hip"``: the weighted-objective inverse dynamics of Eqs. (7.10)-(7.12), fed by the momentum
  plan of :mod:`hpe_baselines.wbc.hip` — by default the LIPM + flywheel MPC (3.27-3.28) with the robot
  description's flywheel (``HumanoidParams.flywheel_*``: Table 4.1's τ_max = 40 N·m, I = 4 kg·m², θ_max = 0.5 rad
  for the presets), whose COP, CMP shift and flywheel torque become the COP, COM and angular-momentum
  objectives (Fig. 5.16). Table 7.1's weights, except that the COM x/y weights are not zero:
  with zero weights nothing asks for more horizontal force than the ankle strategy's (see README).

``predict`` has the stable-baselines3 signature and returns a ``"torque"``-mode action (τ / τ_max).
``last`` holds the diagnostics of the latest tick (desired and solved wrenches, solver statuses, timings).
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

import numpy as np

from hpe_baselines.wbc.contact_forces import ContactForceConfig, ContactForceSolver, robot_feet
from hpe_baselines.wbc.dbfc import DBFC, CopIntegral, task_com_wrench, torso_posture
from hpe_baselines.wbc.dynamics import ModelMismatch, RobotDynamics
from hpe_baselines.wbc.hip import HipStrategy
from hpe_baselines.wbc.state import FeetEKFState, PrivilegedState, SensorState
from hpe_baselines.wbc.task_residual import TaskResidual
from hpe_baselines.wbc.weighted_id import WeightedIDConfig, WeightedInverseDynamics
from humanoid_push_envs.core.capture import capture_point, lipm_omega
from humanoid_push_envs.core.constants import GRAVITY
from humanoid_push_envs.core.errors import ConfigError, check_choice, check_range

HIP_WEIGHTS = {"COM": (1e-2, 1e-2, 1e-2), "ANG": 1e-4, "HIP": 1e-3, "TOR": 1e-4, "COP": 1e-2}


@dataclass
class StandingConfig:
    strategy: str = "ankle"
    feedback: str = "capture_point"
    k_xi: float = 1.5  # capture-point feedback gain (1/1)
    com_kp: float = 40.0  # Eq. (5.23) gains (1/s², 1/s)
    com_kd: float = 12.0
    height_kp: float = 100.0
    height_kd: float = 20.0
    momentum_damping: float = 0.0  # K_H of Ḣ_des = −K_H H (1/s)
    torso_kp: float = 150.0  # Eq. (5.25) (N·m/rad, N·m·s/rad); hip strategy: torso acceleration gains
    torso_kd: float = 150.0
    joint_kp_scale: float = 0.1  # Eq. (5.24): K_qp = scale · τ_max / 0.15 rad
    joint_kd_ratio: float = 0.1  # K_qd = ratio · K_qp (s)
    cop_ki: float = 0.0  # Eq. (5.31) K_i, and T_0
    cop_t0: float = 700.0
    state: str = "privileged"
    #: keyword options of the state source: "estimated", StateEstimator's (process, sensors, ...); "feet_ekf",
    #: FeetEKFState's (velocity, contact_point, fusion_time, slip_speed) and make_feet_ekf's (noise variances,
    #: accel_std, force_input)
    state_options: dict = field(default_factory=dict)
    mismatch: ModelMismatch | None = None
    contact: ContactForceConfig | None = None  # None: the env model's feet (half length and width), μ = 0.8
    hip_weights: dict = field(default_factory=lambda: dict(HIP_WEIGHTS))
    hip_plan: str = "flywheel"  # hpe_baselines.wbc.hip: "flywheel" (3.27-3.28 MPC) or "capture_point"
    flywheel: dict = field(default_factory=dict)  # HipPlanner kwargs: inertia, tau_max, theta_max, horizon, ...

    def __post_init__(self) -> None:
        check_choice("strategy", self.strategy, ("ankle", "hip"))
        check_choice("feedback", self.feedback, ("capture_point", "com_pd"))
        check_choice("state", self.state, ("privileged", "estimated", "feet_ekf"))
        if self.state == "privileged" and self.state_options:
            raise ConfigError(f"state_options={self.state_options!r}: the privileged state takes no options")
        check_choice("hip_plan", self.hip_plan, ("flywheel", "capture_point"))
        for name in ("k_xi", "com_kp", "com_kd", "height_kp", "height_kd", "momentum_damping", "torso_kp",
                     "torso_kd", "joint_kp_scale", "joint_kd_ratio", "cop_ki"):
            check_range(name, getattr(self, name), 0.0, 1e5)
        check_range("cop_t0", self.cop_t0, 0.0, 1e6, lo_open=True)


class StandingBalancePolicy:
    """Model-based standing balance. Build with :meth:`from_env` (it needs the env's model and layout)."""

    def __init__(self, env, cfg: StandingConfig | None = None):
        cfg = cfg or StandingConfig()
        u = env.unwrapped
        if cfg.contact is None:
            cfg = dataclasses.replace(cfg, contact=robot_feet(u.desc.params))
        self.cfg = cfg
        if getattr(u, "action_mode", "torque") != "torque":
            raise ConfigError("StandingBalancePolicy outputs torque-mode actions; make the env with "
                              "action_mode='torque'; for 'hydraulic' use humanoid_push_envs.adapter.adapted(factory) "
                              "or hpe-eval --adapter hydraulic")
        self.desc, self.dt = u.desc, u.control_dt
        self.limits = np.asarray(u.desc.torque_limits, float)
        self.home = np.asarray(u.desc.home_qpos[7:], float)
        #: The joint reference of the bias (5.24): the home pose unless a caller (IK, motion capture) sets it.
        self.posture = self.home.copy()
        #: Optional posture-acceleration task for DBFC: joint indices, and the reference velocity and
        #: acceleration of ``posture`` there (q̈_des = q̈_ref + K_p (q_ref − q) + K_d (q̇_ref − q̇); see ``track``).
        self.tracked: np.ndarray | None = None
        self.posture_velocity: np.ndarray | None = None
        self.posture_acceleration: np.ndarray | None = None
        self.posture_gains = (400.0, 40.0, 1.0)  # K_p (1/s²), K_d (1/s), row weight
        self.kq = cfg.joint_kp_scale * self.limits / 0.15
        self.dyn = RobotDynamics(u.desc, cfg.mismatch)
        assert cfg.contact is not None  # filled from the robot's feet above
        self.contacts = ContactForceSolver(cfg.contact)
        self.dbfc = DBFC(self.dyn)
        self.wid = WeightedInverseDynamics(self.dyn, self.limits, WeightedIDConfig(
            weights=cfg.hip_weights, contact=cfg.contact)) if cfg.strategy == "hip" else None
        self.hip = HipStrategy(cfg, self.com_feedback, u.desc.params) if cfg.strategy == "hip" else None
        sources = {"privileged": PrivilegedState, "estimated": SensorState, "feet_ekf": FeetEKFState}
        self.source = sources[cfg.state](env, **cfg.state_options)
        self.cop_integral = CopIntegral(cfg.cop_ki, cfg.cop_t0)
        #: An offset to C̈_des and Ḣ_des set by a caller (a task-space RL residual); zero unless set.
        self.task_residual = TaskResidual()
        self.last: dict = {}
        self._height: float | None = None
        self._started = False

    @classmethod
    def from_env(cls, env, **kwargs) -> StandingBalancePolicy:
        return cls(env, StandingConfig(**kwargs))

    def reset(self) -> None:
        self._height = None
        self._started = False
        self.cop_integral.reset()
        if self.hip is not None:
            self.hip.reset()

    # -- one control tick ---------------------------------------------------------------------------
    def com_feedback(self, com, com_vel, feet_center, height) -> tuple[np.ndarray, np.ndarray]:
        """(C̈_des (3,), COP_des (2,)) in the world frame."""
        c = self.cfg
        omega = lipm_omega(height)
        target = feet_center + self.cop_integral.integral * (c.cop_ki / c.cop_t0)
        if c.feedback == "capture_point":
            xi = capture_point(com[:2], com_vel[:2], omega)
            cop = xi + c.k_xi * (xi - target)
            acc_xy = omega ** 2 * (com[:2] - cop)
        else:
            acc_xy = c.com_kp * (target - com[:2]) - c.com_kd * com_vel[:2]
            cop = com[:2] - acc_xy / omega ** 2
        az = c.height_kp * (self._height - com[2]) - c.height_kd * com_vel[2]
        return np.array([acc_xy[0], acc_xy[1], az]), cop

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        obs = np.asarray(observation, dtype=float)
        if obs.ndim != 1:
            raise ConfigError("StandingBalancePolicy controls one env; pass a single observation")
        t0 = time.perf_counter()
        if (episode_start is not None and np.any(episode_start)) or not self._started:
            self.reset()
            self.source.reset(obs)
            self._started = True
        st = self.source.read(obs, self.dyn)
        d = self.dyn if st.updated else self.dyn.update(st.q, st.v)
        t_model = time.perf_counter()
        ground = d.feet_mid[2]
        if self._height is None:
            self._height = d.com[2]
        com, com_vel = d.com.copy(), d.com_vel.copy()
        if st.com is not None:
            com[:2], com_vel[:2] = st.com, st.com_vel
        feet_center = d.feet_mid[:2]
        acc, cop_des = self.com_feedback(com, com_vel, feet_center, com[2] - ground)
        hdot = -self.cfg.momentum_damping * d.h[3:]
        diag = {"com": com, "com_vel": com_vel, "com_acc_des": acc, "cop_des": cop_des}
        if self.cfg.strategy == "ankle":
            acc, hdot = self.task_residual.apply(acc, hdot)
            tau = self.force_control(d, acc, hdot, (0, 1), None, diag, self._joint_task(st.q[7:], st.v[6:]))
            t_qp = diag.pop("_t_qp")
        else:
            hip, wid = self.hip, self.wid
            assert hip is not None and wid is not None  # built for strategy="hip"
            acc, hdot, cop_des, torso_acc = hip.objectives(d, com, com_vel, feet_center, self._height)
            acc, hdot = self.task_residual.apply(acc, hdot)
            res = wid.solve(acc, hdot, cop_des, torso_acc)
            t_qp = time.perf_counter()
            tau = res.tau
            u = np.concatenate([d.mass * acc + [0, 0, d.mass * GRAVITY], hdot])
            diag.update(com_acc_des=acc, cop_des=cop_des, hdot_des=hdot, contact_forces=res.F, wrench_des=u,
                        wrench_solved=res.wrench,
                        contact_solve=res.status, wid_ok=res.ok, flywheel_status=hip.statuses)
        tau = self.with_joint_bias(tau, st.q[7:], st.v[6:], diag)
        if self.cfg.cop_ki:
            self.cop_integral.update(feet_center, self._measured_cop(d, diag), self.dt)
        t_end = time.perf_counter()
        diag.update(tau=tau, timing={"model": t_model - t0, "qp": t_qp - t_model, "torque": t_end - t_qp,
                                     "total": t_end - t0})
        self.last = diag
        return (tau / self.limits).astype(np.float32), state

    def force_control(self, d: RobotDynamics, acc: np.ndarray, hdot: np.ndarray, contacts=(0, 1),
                      swing: tuple[int, np.ndarray] | None = None, diag: dict | None = None,
                      joints: tuple[np.ndarray, np.ndarray, float] | None = None,
                      yaw_limit: float | None = None) -> np.ndarray:
        """DBFC-VMC joint torques (N·m, before the joint bias) for a desired COM acceleration (m/s²) and rate of
        centroidal angular momentum Ḣ (N·m), with the feet ``contacts`` (0 left, 1 right) on the ground and
        optionally a swinging foot's desired 6-D acceleration (Eq. 5.34): the contact QP (5.3-5.12) on the
        feet in contact, the torso posture task (5.25-5.27), then DBFC (5.18-5.19)."""
        contacts = list(contacts)
        tasks = [torso_posture(d, kp=self.cfg.torso_kp, kd=self.cfg.torso_kd)] if self.cfg.torso_kp else []
        u = np.concatenate([d.mass * acc + [0, 0, d.mass * GRAVITY], hdot]) + task_com_wrench(d, tasks)
        if yaw_limit is not None:  # what the feet's torsional friction can carry (N·m)
            u[5] = min(yaw_limit, max(-yaw_limit, u[5]))
        cf = self.contacts.solve(u, d.foot_pos[contacts], d.foot_rot[contacts], d.com)
        t_qp = time.perf_counter()
        tau, _ = self.dbfc.solve(contacts, cf.F, tasks, swing=swing, joints=joints)
        if diag is not None:
            diag.update(wrench_des=u, contact_forces=cf.F, contact_solve=cf.solve.value, residual=cf.residual,
                        wrench_solved=cf.wrench, contacts=tuple(contacts), _t_qp=t_qp)
        return tau

    def _joint_task(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray, float] | None:
        if self.tracked is None:
            return None
        i, (kp, kd, w) = self.tracked, self.posture_gains
        vel = np.zeros(len(i)) if self.posture_velocity is None else self.posture_velocity[i]
        acc = np.zeros(len(i)) if self.posture_acceleration is None else self.posture_acceleration[i]
        return i, acc + kp * (self.posture[i] - q[i]) + kd * (vel - qd[i]), w

    def with_joint_bias(self, tau: np.ndarray, q: np.ndarray, qd: np.ndarray, diag: dict,
                        gain_scale: np.ndarray | None = None) -> np.ndarray:
        """τ + the low-gain joint PD toward the reference posture (Eq. 5.24; ``gain_scale`` per joint), clipped to
        the torque limits; never NaN (a non-finite τ falls back to the bias alone, flagged in ``diag``)."""
        kq = self.kq if gain_scale is None else self.kq * gain_scale
        bias = kq * (self.posture - q) - self.cfg.joint_kd_ratio * kq * qd
        out = tau + bias
        if not np.all(np.isfinite(out)):
            out = np.nan_to_num(bias)
            diag["nan_fallback"] = True
        return np.clip(out, -self.limits, self.limits)

    @staticmethod
    def _measured_cop(d: RobotDynamics, diag: dict) -> np.ndarray:
        F = diag["contact_forces"]
        fz = max(F[:, 2].sum(), 1e-6)
        return np.array([(d.foot_pos[:, 0] * F[:, 2] - F[:, 4]).sum(),
                         (d.foot_pos[:, 1] * F[:, 2] + F[:, 3]).sum()]) / fz

    __call__ = lambda self, obs: self.predict(obs)[0]


def ankle(env) -> StandingBalancePolicy:
    """DBFC-VMC standing balance, ankle strategy (privileged COM state)."""
    return StandingBalancePolicy(env, StandingConfig(strategy="ankle"))


def hip(env) -> StandingBalancePolicy:
    """Weighted-objective inverse dynamics with the flywheel-MPC momentum plan, hip strategy (privileged
    state). The joint bias is 5x weaker than the ankle strategy's: it would fight the hip bend."""
    return StandingBalancePolicy(env, StandingConfig(strategy="hip", joint_kp_scale=0.02))


def ankle_estimated(env) -> StandingBalancePolicy:
    """Ankle strategy with the COM state from the robot's sensors (StateEstimator, F_{12|2})."""
    return StandingBalancePolicy(env, StandingConfig(strategy="ankle", state="estimated"))


def ankle_feet_ekf(env) -> StandingBalancePolicy:
    """Ankle strategy on the feet-extension EKF (6.6): the stepping policy's estimated state, standing still."""
    return StandingBalancePolicy(env, StandingConfig(strategy="ankle", state="feet_ekf"))
