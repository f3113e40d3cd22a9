"""The PR-MPC + DBFC stepping policy (thesis 4.4, 4.6.1, 5.6.5): stand, and step when a push leaves the feet
unable to hold the capture point.

**Status: experimental, not yet a reference policy.** It stands exactly like the standing ankle policy below
its trigger, plans with Multi-Strategy PR-MPC, swings the foot onto the planned footstep (within a few cm)
and detects touchdown from the F/T sensors; but on thesis72 it does not yet recover forward pushes beyond
the ankle strategy's (~20 N·s): the torso pitches after single support, where the contact wrench (COM task +
torso task) is infeasible on one foot. See the stepping issue for what is measured and what is left.

    observation -> state (privileged | estimator)            (the standing policy's, ch. 6)
                -> trigger: capture point beyond the support -> Multi-Strategy PR-MPC (4.4): NS / L / R, 1-2 steps
                -> contact phase from the F/T sensors (lift-off, touchdown)
                -> COM: the plan's capture point tracked with a clamped COP (Eq. 5.33's role); swing foot: a
                   quintic to the footstep
                -> DBFC-VMC on the feet in contact, with the swing foot's acceleration row (Eq. 5.34)
                -> joint PD bias (5.24), low on the swing leg -> torque-mode action

Phases: ``stand`` (the standing ankle strategy; nothing changes for pushes it can hold), ``shift`` (double
support, following the plan), ``swing`` (single support; ends at the F/T touchdown after half the planned
swing, early or late). At touchdown PR-MPC replans from the new feet (4.3.6): another step, or ``settle`` —
the no-step plan tracked on both feet until the COM is at rest — and then ``stand``.

**Angular momentum (8.1's missing piece, an option).** A push high on the torso gives the body centroidal
angular momentum L that PR-MPC's point mass does not see. Two uses, each switchable: the force controller
damps it, Ḣ_des = −K_H L (``momentum_damping``); and the plan starts from the momentum-adjusted COM velocity
ẋ + L_y / (m z) (ẏ − L_x / (m z)): stopping the body's rotation with ground moments hands that momentum to the
COM, so the step goes where the capture point *will* be (``momentum_in_plan``).
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from hpe_baselines.mpc import PRMPCConfig, lipm_state
from hpe_baselines.mpc.multi_strategy import STRATEGIES, MultiStrategyPRMPC
from hpe_baselines.mpc.plan import MPCPlan
from hpe_baselines.stepping.contact import ContactDetectorConfig, FootContactDetector
from hpe_baselines.wbc.standing import StandingBalancePolicy, StandingConfig
from hpe_baselines.wbc.swing import SwingTrajectory
from humanoid_push_envs.core.capture import capture_point, lipm_omega
from humanoid_push_envs.core.errors import ConfigError, check_range
from humanoid_push_envs.models.simple import simple_params

SIDES = ("left", "right")


@dataclass
class SteppingConfig:
    """Settings of :class:`SteppingPolicy` (SI units)."""

    standing: StandingConfig = field(default_factory=StandingConfig)
    strategies: tuple[str, ...] = tuple(STRATEGIES)  # Multi-Strategy PR-MPC's set: NS, LS1, RS1, LS2, RS2
    mpc: dict = field(default_factory=dict)  # PRMPCConfig overrides (step_time, shift_time, weights, ...)
    trigger_margin: float = 0.0  # m: plan when ξ is farther than this outside the support polygon
    xi_gain: float = 1.5  # k_ξ of the plan's capture-point tracking (see SteppingPolicy._track)
    momentum_damping: float = 5.0  # K_H (1/s) of Ḣ_des = −K_H L while stepping; 0 disables
    momentum_in_plan: bool = True
    swing_clearance: float = 0.05  # m, apex of the swing (5.6.5: "a predefined height of 5cm")
    swing_kp: float = 400.0  # swing-foot task gains (1/s², 1/s)
    swing_kd: float = 40.0
    swing_leg_gain: float = 0.05  # joint-bias scale on the swing leg (the foot task drives it)
    leg_gain: float = 0.2  # joint-bias scale on both legs while stepping: the bias toward the home pose (5.24)
    #                        fights any COM shift over one foot (measured: on one foot with the full bias the
    #                        robot falls within 2 s; at 0.1-0.3 it stands)
    touchdown_after: float = 0.5  # fraction of the planned swing before an F/T touchdown counts
    yaw_friction_limit: bool = True  # clamp the desired yaw moment to the feet's torsional friction while stepping
    settle_speed: float = 0.05  # m/s: after a touchdown, the no-step plan is tracked until the COM is this slow
    contact: ContactDetectorConfig = field(default_factory=ContactDetectorConfig)

    def __post_init__(self) -> None:
        unknown = set(self.strategies) - set(STRATEGIES)
        if unknown or not self.strategies:
            raise ConfigError(f"strategies={self.strategies!r}; choose from {list(STRATEGIES)}")
        fields = {f.name for f in dataclasses.fields(PRMPCConfig)} - {"n_steps", "first_swing"}
        bad = set(self.mpc) - fields
        if bad:
            raise ConfigError(f"mpc has unknown keys {sorted(bad)}; allowed {sorted(fields)}")
        check_range("trigger_margin", self.trigger_margin, -0.1, 0.5)
        for name in ("xi_gain", "momentum_damping", "swing_kp", "swing_kd"):
            check_range(name, getattr(self, name), 0.0, 1e5)
        check_range("swing_clearance", self.swing_clearance, 0.0, 0.3)
        check_range("swing_leg_gain", self.swing_leg_gain, 0.0, 1.0)
        check_range("leg_gain", self.leg_gain, 0.0, 1.0)
        check_range("touchdown_after", self.touchdown_after, 0.0, 1.0)


class SteppingPolicy:
    """PR-MPC + DBFC stepping push recovery on a ``"torque"``-mode HumanoidPush env (SB3 ``predict``).

    ``last`` holds the latest tick's diagnostics (phase, strategy, footsteps, contact state, timings by stage);
    ``steps`` counts the steps taken since the last reset.
    """

    def __init__(self, env, cfg: SteppingConfig | None = None):
        self.cfg = cfg or SteppingConfig()
        self.stand = StandingBalancePolicy(env, self.cfg.standing)
        u = env.unwrapped
        self.dt = u.control_dt
        p = simple_params(u.desc.params)
        self.mpc = MultiStrategyPRMPC(PRMPCConfig(replan="touchdown", **self.cfg.mpc), params=p,
                                      strategies=self.cfg.strategies)
        self.mpc_cfg = next(iter(self.mpc.controllers.values())).cfg  # resolved for the robot's feet
        self.contact = FootContactDetector.from_env(env, self.cfg.contact)
        names = u.joint_names
        self._leg = [np.array([i for i, n in enumerate(names) if n.startswith(s[0] + "_")
                               and any(k in n for k in ("hip", "knee", "ankle"))]) for s in SIDES]
        self.reset()

    @classmethod
    def from_env(cls, env, **kwargs) -> SteppingPolicy:
        return cls(env, SteppingConfig(**kwargs))

    def reset(self) -> None:
        self.stand.reset()
        self.phase, self.t, self.t0 = "stand", 0.0, 0.0
        self.plan_: MPCPlan | None = None
        self.swing_foot: int | None = None
        self.traj: SwingTrajectory | None = None
        self.steps = 0
        self.last: dict = {}
        self._started = False

    # -- decisions --------------------------------------------------------------------------------------
    def _support_violation(self, d, xi: np.ndarray) -> float:
        """How far (m) ξ lies outside the box around the feet in contact (negative inside)."""
        hl, hw = self.mpc_cfg.foot_half_length, self.mpc_cfg.foot_half_width
        lo = d.foot_pos[:, :2].min(axis=0) - [hl, hw]
        hi = d.foot_pos[:, :2].max(axis=0) + [hl, hw]
        return float(np.max(np.concatenate([lo - xi, xi - hi])))

    def _plan_state(self, d, com, com_vel, cop) -> np.ndarray:
        vel = com_vel[:2].copy()
        if self.cfg.momentum_in_plan:
            z = max(com[2] - d.foot_pos[:, 2].mean(), 0.05)
            L = d.h[3:]
            vel += np.array([L[1], -L[0]]) / (d.mass * z)
        return lipm_state(com[:2], vel, cop)

    def _replan(self, d, com, com_vel, cop, touchdown: bool) -> None:
        """Multi-Strategy PR-MPC from the current state and feet. A step: ``shift``. No step: at the first
        trigger the standing policy keeps the push (``stand``); after a touchdown the no-step plan is tracked
        on the new feet (``settle``) until the COM is at rest."""
        cop = np.clip(cop, d.foot_pos[:, :2].min(axis=0), d.foot_pos[:, :2].max(axis=0))
        plan = self.mpc.plan(self._plan_state(d, com, com_vel, cop), tuple(d.foot_pos[0, :2]),
                             tuple(d.foot_pos[1, :2]))
        self.plan_, self.t0 = plan, self.t
        if plan.strategy != "NS" and len(plan.footsteps):
            self.phase, self.swing_foot = "shift", SIDES.index(plan.footstep_feet[0])
        else:
            self.phase, self.swing_foot = ("settle" if touchdown else "stand"), None
            if not touchdown:
                self.plan_ = None

    # -- one tick -------------------------------------------------------------------------------------
    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        obs = np.asarray(observation, dtype=float)
        if obs.ndim != 1:
            raise ConfigError("SteppingPolicy controls one env; pass a single observation")
        t_start = time.perf_counter()
        s = self.stand
        if (episode_start is not None and np.any(episode_start)) or not self._started:
            self.reset()
            s.source.reset(obs)
            self.contact.reset(obs)
            s._started = self._started = True
        st = s.source.read(obs, s.dyn)
        d = s.dyn if st.updated else s.dyn.update(st.q, st.v)
        if s._height is None:
            s._height = d.com[2]
        com, com_vel = d.com.copy(), d.com_vel.copy()
        if st.com is not None:
            com[:2], com_vel[:2] = st.com, st.com_vel
        ev = self.contact.update(obs)
        t_state = time.perf_counter()
        ground = d.foot_pos[:, 2].mean()
        height = com[2] - ground
        xi = capture_point(com[:2], com_vel[:2], lipm_omega(height))
        if self.phase == "stand" and self._support_violation(d, xi) > self.cfg.trigger_margin:
            self._replan(d, com, com_vel, s.last.get("cop_des", com[:2]), touchdown=False)
        t_plan = time.perf_counter()
        diag: dict = {"phase": self.phase, "contact": ev.contact, "capture_point": xi}
        contacts, swing, hdot = (0, 1), None, -self.cfg.momentum_damping * d.h[3:]
        if self.phase == "stand":
            acc, cop = s.com_feedback(com, com_vel, d.foot_pos[:, :2].mean(axis=0), height)
            hdot = -s.cfg.momentum_damping * d.h[3:]
            diag["cop_des"] = cop
        else:
            acc, contacts, swing = self._step_tick(d, com, com_vel, ev, diag)
        yaw = None
        if self.phase != "stand" and self.cfg.yaw_friction_limit:  # μ min(Δx, Δy) F_z of the feet in contact
            c = s.contacts.cfg
            yaw = c.friction * min(c.foot_half_length, c.foot_half_width) * d.mass * 9.81
        tau = s.force_control(d, acc, hdot, contacts, swing, diag, yaw_limit=yaw)
        diag.pop("_t_qp")
        t_force = time.perf_counter()
        scale = None
        if self.phase != "stand":  # the home-pose bias would pull the COM back between the feet (see config)
            scale = np.ones_like(s.kq)
            scale[np.concatenate(self._leg)] = self.cfg.leg_gain
            if self.phase == "swing" and self.swing_foot is not None:
                scale[self._leg[self.swing_foot]] = self.cfg.swing_leg_gain
        tau = s.with_joint_bias(tau, st.q[7:], st.v[6:], diag, scale)
        self.t += self.dt
        t_end = time.perf_counter()
        diag.update(com_acc_des=acc, tau=tau, steps=self.steps, strategy=getattr(self.plan_, "strategy", "NS"),
                    footsteps=None if self.plan_ is None else self.plan_.footsteps.copy(),
                    timing={"state": t_state - t_start, "plan": t_plan - t_state, "force": t_force - t_plan,
                            "total": t_end - t_start})
        s.last = self.last = diag
        return (tau / s.limits).astype(np.float32), state

    def _track(self, d, plan: MPCPlan, e: float, com, com_vel, feet: list[int]):
        """Follow the plan's capture point with the COP, clamped to the feet in contact; C̈ from the LIPM.

        COP = COP_plan(t) + (1 + k_ξ)(ξ − ξ_plan(t)) makes the capture-point error decay at k_ξ ω (ξ̇ =
        ω (ξ − COP)); C̈ = ω² (C − COP). Unlike the COM PD of Eq. (5.33), which asks for a COP outside the foot
        as soon as the state leaves the plan, this is feasible by construction once the COP is clamped.
        """
        omega = lipm_omega(com[2] - d.foot_pos[:, 2].mean())
        p, v, _ = plan.com_at(e)
        xi, xi_plan = capture_point(com[:2], com_vel[:2], omega), capture_point(p, v, omega)
        cop = plan.cop_at(e) + (1.0 + self.cfg.xi_gain) * (xi - xi_plan)
        half = np.array([self.mpc_cfg.foot_half_length, self.mpc_cfg.foot_half_width])
        lo, hi = d.foot_pos[feet, :2].min(axis=0) - half, d.foot_pos[feet, :2].max(axis=0) + half
        cop = np.clip(cop, lo, hi)
        return omega ** 2 * (com[:2] - cop), cop

    def _step_tick(self, d, com, com_vel, ev, diag):
        """COM plan tracking (5.33), the swing phase and its touchdown; returns (C̈_des, contacts, swing row)."""
        c, plan = self.cfg, self.plan_
        assert plan is not None
        e = self.t - self.t0
        acc = np.empty(3)
        acc[2] = self.stand.cfg.height_kp * (self.stand._height - com[2]) - self.stand.cfg.height_kd * com_vel[2]
        in_contact = [1 - self.swing_foot] if self.phase == "swing" and self.swing_foot is not None else [0, 1]
        acc[:2], cop = self._track(d, plan, e, com, com_vel, in_contact)
        diag["cop_des"] = cop
        if self.phase == "settle":
            if e >= plan.t[-1] - 1e-9 or (e > 0.3 and float(np.hypot(*com_vel[:2])) < c.settle_speed):
                self.phase, self.plan_ = "stand", None
            return acc, (0, 1), None
        assert self.swing_foot is not None
        i = self.swing_foot
        t_shift, t_down = self.mpc_cfg.shift_time, float(plan.touchdown_times[0])
        if self.phase == "shift" and e >= t_shift - 1e-9:
            self.phase = "swing"
            end = np.array([*plan.footsteps[0], d.foot_pos[1 - i, 2]])
            self.traj = SwingTrajectory(d.foot_pos[i].copy(), end, self.t, max(t_down - e, 0.05),
                                        clearance=c.swing_clearance)
        if self.phase != "swing":
            return acc, (0, 1), None
        assert self.traj is not None
        if e >= t_shift + c.touchdown_after * (t_down - t_shift) and ev.contact[i]:
            # Touchdown (early or late, from the F/T sensors): replan from the new feet (4.3.6).
            self.steps += 1
            diag.update(touchdown=SIDES[i], landed=d.foot_pos[i, :2].copy(), planned=plan.footsteps[0].copy())
            self._replan(d, com, com_vel, plan.cop_at(e), touchdown=True)
            return acc, (0, 1), None
        pd, vd, ad = self.traj.at(self.t)
        v6 = d.J_feet[i] @ d.v
        R = d.foot_rot[i]
        lin = ad + c.swing_kp * (pd - d.foot_pos[i]) + c.swing_kd * (vd - v6[:3])
        ang = c.swing_kp * (R @ pin.log3(R.T)) - c.swing_kd * v6[3:]  # keep the foot flat, heading forward
        diag["swing_target"] = pd
        return acc, (1 - i,), (i, np.concatenate([lin, ang]))


def prmpc_dbfc(env) -> SteppingPolicy:
    """PR-MPC + DBFC stepping, every strategy (no step, 1 or 2 steps with either foot), privileged state."""
    return SteppingPolicy(env)


def prmpc_dbfc_one_step(env) -> SteppingPolicy:
    """At most one step (NS, LS1, RS1)."""
    return SteppingPolicy(env, SteppingConfig(strategies=("NS", "LS1", "RS1")))


def prmpc_dbfc_no_momentum(env) -> SteppingPolicy:
    """Without the angular-momentum additions (no Ḣ damping while stepping, the plain COM velocity in PR-MPC)."""
    return SteppingPolicy(env, SteppingConfig(momentum_damping=0.0, momentum_in_plan=False))


def prmpc_dbfc_estimated(env) -> SteppingPolicy:
    """The same on the ch. 6 state estimator instead of the privileged state."""
    return SteppingPolicy(env, SteppingConfig(standing=StandingConfig(state="estimated")))
