"""The PR-MPC + DBFC stepping policy (thesis 4.4, 4.6.1, 5.6.5, 7.2.1, 7.3): stand, and step when a push leaves
the feet unable to hold the capture point.

    observation -> state (privileged | estimator)            (the standing policy's, ch. 6)
                -> trigger: capture point beyond the support, held at its edge, or the ankle strategy stalled
                   inside it -> Multi-Strategy PR-MPC (4.4): NS / L / R, 1-2 steps
                -> contact phase from the F/T sensors (lift-off, touchdown; early and late)
                -> COM: the plan's capture point tracked with a clamped COP; swing foot: a quintic to the
                   footstep (re-targeted when a replan moves it)
                -> force control on the feet in contact with the swing foot's acceleration row (5.34) and a
                   posture row toward the IK pose (7.2.1) -> torque-mode action

The README's stepping section has the measured tables (thesis72: 45-59 N·s with 0.25 s steps, the ankle
strategy 20-34) and what is still weak.

Phases: ``stand`` (the standing DBFC-VMC ankle policy with the corners of the feet cut from its COP region,
``SteppingConfig.corner``; a step is also planned when its contact solve has missed its wrench for ``stall_time``
with ξ still inside the support, ``stall_residual``, or ξ has stayed at the support's edge for ``edge_time``),
``shift`` (double support, the COP moves onto the stance foot), ``swing`` (single support, until the F/T
touchdown) and ``balance`` (double support on the new feet, capture-point regulation to their centre; a
new trigger plans again). Replanning at touchdown (4.3.6) by default; ``replan="every_tick"`` re-optimizes
the chosen strategy every tick of the swing and re-targets the foot. **Decision:** the chosen strategy is also
re-optimized on every tick of the double-support weight shift, before the foot lifts: the trigger fires while
the push is still acting (its end is not observable), and a footstep fixed at the trigger was measured to be
too short for every push above ~25 N·s; from lift-off to touchdown the footstep is fixed. The tracking reads each
re-optimized plan's COP ``cop_lead`` ahead, so that the shift applies PR-MPC's COP motion (decision there).

**Force controller (decision):** the weighted-objective inverse dynamics of 7.3 rather than DBFC's pseudo-inverse
(:mod:`hpe_baselines.stepping.tasks` says why and what was measured).

**Angular momentum (8.1's missing piece, an option):** the force controller damps the centroidal angular momentum
(``momentum_damping``), and the policy reads the momentum-adjusted COM velocity (``momentum_in_plan``;
:mod:`hpe_baselines.stepping.momentum`). See the README for the measured rows.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from hpe_baselines.mpc import PRMPCConfig, lipm_state
from hpe_baselines.mpc.multi_strategy import MultiStrategyPRMPC
from hpe_baselines.mpc.plan import MPCPlan
from hpe_baselines.stepping.config import SteppingConfig, earlier_stepping, held_cop_stepping
from hpe_baselines.stepping.momentum import momentum_velocity
from hpe_baselines.stepping.support import lowest_corner, support_box, support_violation
from hpe_baselines.stepping.tasks import StepTasks
from hpe_baselines.stepping.tracking import track_capture_point
from hpe_baselines.wbc.contact_forces import robot_feet
from hpe_baselines.wbc.standing import StandingBalancePolicy, StandingConfig
from hpe_baselines.wbc.swing import SwingTrajectory, landing_height
from humanoid_push_envs.contact import FootContactDetector
from humanoid_push_envs.core.capture import capture_point, lipm_omega
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.models.simple import simple_params

SIDES = ("left", "right")


class SteppingPolicy:
    """PR-MPC + DBFC stepping push recovery on a ``"torque"``-mode HumanoidPush env (SB3 ``predict``).

    ``last`` holds the latest tick's diagnostics (phase, strategy, plan status, footsteps, contact state,
    timings by stage); ``steps`` counts the steps taken since the last reset; ``landings`` lists
    (planned, landed) footsteps (m, world) of each touchdown.
    """

    def __init__(self, env, cfg: SteppingConfig | None = None):
        self.cfg = cfg or SteppingConfig()
        u = env.unwrapped
        standing = self.cfg.standing
        contact = standing.contact or robot_feet(u.desc.params)
        self.stand = StandingBalancePolicy(env, dataclasses.replace(
            standing, contact=dataclasses.replace(contact, corner=self.cfg.corner, torsion=self.cfg.torsion)))
        self.task_residual = self.stand.task_residual  # a caller's offset to C̈_des, Ḣ_des (wbc.task_residual)
        self.dt = u.control_dt
        actuation = getattr(u, "actuation", u.action_mode)
        #: the stall trigger is on under this env's actuation (``SteppingConfig.stall_actuations``)
        self.stall_on = self.cfg.stall_residual is not None and actuation in self.cfg.stall_actuations
        #: and the edge trigger (``SteppingConfig.edge_time``), under the same actuations
        self.edge_on = self.cfg.edge_time is not None and actuation in self.cfg.stall_actuations
        #: the momentum-adjusted COM velocity is read under it (``momentum_in_plan``, ``momentum_actuations``)
        self.momentum_on = self.cfg.momentum_in_plan and actuation in self.cfg.momentum_actuations
        p = simple_params(u.desc.params)
        full = PRMPCConfig().for_robot(p)
        #: the feet's COP half-sizes about the sole centre (m): the trigger's support
        self.foot_half = np.array([full.foot_half_length, full.foot_half_width])
        k = self.cfg.support_scale if self.cfg.plan_support_scale is None else self.cfg.plan_support_scale
        feet = {"foot_half_length": float(k * self.foot_half[0]), "foot_half_width": float(k * self.foot_half[1])}
        self.mpc = MultiStrategyPRMPC(PRMPCConfig(replan="touchdown", step_time=self.cfg.step_time,
                                                  **{**feet, **self.cfg.mpc}),
                                      params=p,
                                      strategies=self.cfg.strategies)
        self.mpc_cfg = next(iter(self.mpc.controllers.values())).cfg
        self.contact = FootContactDetector.from_env(env, self.cfg.contact)
        self.tasks = StepTasks(self.stand, self.cfg)
        self.reset()

    @classmethod
    def from_env(cls, env, **kwargs) -> SteppingPolicy:
        return cls(env, SteppingConfig(**kwargs))

    def reset(self) -> None:
        self.stand.reset()
        self.tasks.reset()
        self.phase, self.t, self.t0 = "stand", 0.0, 0.0
        self.plan_: MPCPlan | None = None
        self.swing_foot: int | None = None
        self.traj: SwingTrajectory | None = None
        self.steps = 0
        self.landings: list[tuple[np.ndarray, np.ndarray]] = []
        self.last: dict = {}
        self._started = False
        self._t_touch = 0.0
        self._stall_ticks = self._edge_ticks = 0
        #: what started the latest plan: ``"capture_point"`` (ξ left the support), ``"liftoff"``, ``"stall"`` (the
        #: ankle strategy's contact solve stalled), ``"edge"`` (ξ held at the support's edge) or ``"touchdown"``
        #: (ξ outside the new feet); None before
        self.trigger: str | None = None

    # -- decisions --------------------------------------------------------------------------------------
    def _support_violation(self, d, xi: np.ndarray, feet=(0, 1)) -> float:
        """ξ's distance (m) outside the feet's base of support (``SteppingConfig.support_region``; negative inside)."""
        return support_violation(d.foot_pos, xi, feet, self.foot_half, self.cfg.support_region)

    def _replan(self, d, com, com_vel, cop, trigger: str, step: bool = False, first: str | None = None) -> None:
        """Multi-Strategy PR-MPC from the current state and feet. A step: ``shift``; no step: stay. ``step``: the
        best feasible stepping strategy even where the no-step one costs less (a stalled ankle strategy);
        ``first``: the best feasible one that swings that foot first (``"left"``/``"right"``; the edge trigger)."""
        lo, hi = support_box(d.foot_pos, (0, 1), self.foot_half)
        plan = self.mpc.plan(lipm_state(com[:2], com_vel[:2], np.clip(cop, lo, hi)), tuple(d.foot_pos[0, :2]),
                             tuple(d.foot_pos[1, :2]))
        if (step and plan.strategy == "NS") or first is not None:
            steps = [p for name, p in self.mpc.last_plans.items() if name != "NS" and p.ok and len(p.footsteps)
                     and first in (None, p.footstep_feet[0])]
            if first is not None and not steps:
                return
            plan = min(steps, key=lambda p: p.cost) if steps else plan
        if plan.strategy != "NS" and len(plan.footsteps):
            self.trigger = trigger
            self.plan_, self.t0 = plan, self.t
            self.phase, self.swing_foot = "shift", SIDES.index(plan.footstep_feet[0])
            if not self.tasks.started:
                self.tasks.start(d)

    def _reoptimize(self, d, com, com_vel) -> None:
        """The chosen strategy again, from now (the manoeuvre time kept): every tick of the weight shift, and with
        ``replan="every_tick"`` every tick of the swing too (the swing foot re-targeted)."""
        plan = self.plan_
        assert plan is not None and self.swing_foot is not None
        mpc = self._controller(plan.strategy)
        e = self.t - self.t0
        if self.phase == "swing" and e >= float(plan.touchdown_times[0]) - 1e-9:
            return  # a late touchdown: the plan from now on is the next step's, the foot keeps its footstep
        feet = d.foot_pos[:, :2].copy()
        if self.traj is not None:
            feet[self.swing_foot] = self.traj.start[:2]
        cop = self.last.get("cop_des", com[:2])
        new = mpc.plan(lipm_state(com[:2], com_vel[:2], cop), tuple(feet[0]), tuple(feet[1]), e,
                       **self._plan_options())
        # Same number of footsteps left, or the solve fell past the planned touchdown (a late foot) onto the next
        # step's phase, whose first footstep belongs to the other foot. Plan times are manoeuvre times: t0 stays.
        if new.ok and len(new.footsteps) == len(plan.footsteps):
            new.strategy = plan.strategy
            self.plan_ = new
            if self.traj is not None:
                self.traj = self.traj.retarget(self.t, np.array([*new.footsteps[0], self.traj.end[2]]))

    def _stalled(self, violation: float) -> str | None:
        """Count this standing tick; ``"stall"`` when the contact solve (5.11) has missed the wrench its COM and
        torso tasks ask for by more than ``stall_residual`` (‖K F − u‖∞, N or N·m) on every tick of the last
        ``stall_time`` while ξ is more than ``stall_depth`` inside the support (``violation``: ξ's distance
        outside it, m), ``"edge"`` when ξ has stayed inside it but within ``stall_depth`` of its edge for
        ``edge_time``: the ankle strategy is failing where the capture-point trigger does not see it. Else None."""
        c, last = self.cfg, self.last
        if self.edge_on and c.edge_time is not None:
            self._edge_ticks = self._edge_ticks + 1 if violation > -c.stall_depth else 0
        if self.stall_on and c.stall_residual is not None:
            missed = last.get("contact_solve") == "least_squares" and last.get("residual", 0.0) > c.stall_residual
            self._stall_ticks = self._stall_ticks + 1 if missed else 0
        if self.edge_on and c.edge_time is not None and self._edge_ticks * self.dt >= c.edge_time - 1e-9 \
                and violation <= c.trigger_margin:
            return "edge"
        stalled = self.stall_on and self._stall_ticks * self.dt >= c.stall_time - 1e-9 and violation < -c.stall_depth
        return "stall" if stalled else None

    def _controller(self, strategy: str):
        """The PR-MPC that re-optimizes the plan of ``strategy``."""
        return self.mpc.controllers[strategy]

    def _liftoff_time(self, plan: MPCPlan) -> float:
        """Manoeuvre time (s) at which the swing foot lifts off: the end of PR-MPC's shift phase."""
        return self._controller(plan.strategy).cfg.shift_time

    def _plan_options(self) -> dict:
        """Extra keyword arguments of each re-optimization (the walker's desired velocity)."""
        return {}

    def _decide(self, obs, d, com, com_vel, xi, ev) -> None:
        """Plan or re-optimize for this tick (before the phase machine runs): standing or balancing, plan
        when ξ leaves the support (or, with ``liftoff_trigger``, a foot leaves the ground); during the weight
        shift (and every swing tick with ``replan="every_tick"``) re-optimize the chosen strategy."""
        s = self.stand
        lifted = self.cfg.liftoff_trigger and not all(ev.contact)  # a foot stood on left the ground (F/T)
        violation = self._support_violation(d, xi)
        beyond = violation > self.cfg.trigger_margin
        stalled = self._stalled(violation) if self.phase == "stand" else None
        if self.phase in ("stand", "balance") and (lifted or beyond or stalled):
            cop = s.last.get("cop_des", com[:2]) if self.phase == "stand" else self.last.get("cop_des", com[:2])
            trigger = "capture_point" if beyond else "liftoff" if lifted else stalled
            assert trigger is not None
            # ξ held at one foot's edge: that foot steps first
            first = SIDES[int(np.argmin(np.linalg.norm(d.foot_pos[:, :2] - xi, axis=1)))] if trigger == "edge" else None
            self._replan(d, com, com_vel, cop, trigger, step=trigger == "stall", first=first)
        elif (self.phase == "shift" or (self.phase == "swing" and self.cfg.replan == "every_tick")) \
                and round((self.t - self.t0) / self.dt) % self.cfg.replan_period == 0:
            self._reoptimize(d, com, com_vel)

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
        height = com[2] - d.feet_mid[2]
        if self.momentum_on:  # one effective velocity for the trigger, the plan and its tracking
            com_vel[:2] += momentum_velocity(d.h[3:], d.mass, height, self.cfg.momentum_gain)
        ev = self.contact.update(obs)
        t_state = time.perf_counter()
        xi = capture_point(com[:2], com_vel[:2], lipm_omega(height))
        self._decide(obs, d, com, com_vel, xi, ev)
        t_plan = time.perf_counter()
        diag: dict = {"contact": ev.contact, "capture_point": xi}
        if self.phase == "stand":
            acc, cop = s.com_feedback(com, com_vel, d.feet_mid[:2], height)
            tau = s.force_control(d, *s.task_residual.apply(acc, -s.cfg.momentum_damping * d.h[3:]), (0, 1), None,
                                  diag, s._joint_task(st.q[7:], st.v[6:]))
            diag.pop("_t_qp")
            tau = s.with_joint_bias(tau, st.q[7:], st.v[6:], diag)
            diag.update(com_acc_des=acc, cop_des=cop)
        else:
            contacts, swing, acc, cop = self._step_tick(d, com, com_vel, ev, diag)
            com_ref = self._com_ref(com, diag) if self.tasks.ik is not None else None  # only the IK reads it
            tau = self.tasks.torques(d, st, acc, contacts, swing, cop, diag, com_ref)
        t_force = time.perf_counter()
        self.t += self.dt
        diag.update(phase=self.phase, tau=tau, steps=self.steps, strategy=getattr(self.plan_, "strategy", "NS"),
                    plan_status=None if self.plan_ is None else self.plan_.status.value,
                    footsteps=None if self.plan_ is None else self.plan_.footsteps.copy(),
                    timing={"state": t_state - t_start, "plan": t_plan - t_state, "force": t_force - t_plan,
                            "total": t_force - t_start})
        s.last = self.last = diag
        return (tau / s.limits).astype(np.float32), state

    def _track(self, d, plan: MPCPlan | None, e: float, com, com_vel, feet: list[int]):
        """(C̈_des, COP_des): the plan's capture point tracked with a clamped COP (:func:`track_capture_point`)."""
        return track_capture_point(d, plan, e, com, com_vel, feet, self.foot_half, self.cfg)

    def _com_ref(self, com: np.ndarray, diag: dict) -> tuple[np.ndarray, np.ndarray]:
        """The planned COM now, (3,) m and m/s: the plan's horizontal COM (the measured one without a plan) at the
        force controller's desired height."""
        z = diag["com_height_des"]
        if self.plan_ is None:
            return np.array([com[0], com[1], z]), np.zeros(3)
        p, v, _ = self.plan_.com_at(self.t - self.t0)
        return np.array([p[0], p[1], z]), np.array([v[0], v[1], 0.0])

    def _step_tick(self, d, com, com_vel, ev, diag):
        """The phase machine of a step; returns (contacts, swing row, C̈_des, COP_des)."""
        c, plan, s = self.cfg, self.plan_, self.stand
        e = self.t - self.t0
        acc = np.empty(3)
        soles = d.foot_pos.copy()
        z = min(s._height, self.tasks.max_com_height(d, soles))
        if self.phase == "swing" and self.traj is not None and plan is not None:
            soles[self.swing_foot], soles[1 - self.swing_foot] = self.traj.end, np.nan
            shift = plan.com_at(float(plan.touchdown_times[0]))[0] - com[:2]
            z = min(z, self.tasks.max_com_height(d, soles, shift))
        acc[2] = s.cfg.height_kp * (z - com[2]) - s.cfg.height_kd * com_vel[2]
        diag["com_height_des"] = z
        if self.phase == "balance":
            acc[:2], cop = self._track(d, None, e, com, com_vel, [0, 1])
            return (0, 1), None, acc, cop
        assert plan is not None and self.swing_foot is not None
        i = self.swing_foot
        t_shift, t_down = self._liftoff_time(plan), float(plan.touchdown_times[0])
        if self.phase == "shift" and e >= t_shift - 1e-9:
            self.phase = "swing"
            end = np.array([*plan.footsteps[0], landing_height(d.foot_pos[:, 2], ev.contact, 1 - i)])
            self.traj = SwingTrajectory(d.foot_pos[i].copy(), end, self.t, max(t_down - e, 0.05),
                                        clearance=c.swing_clearance)
        if self.phase == "shift":
            acc[:2], cop = self._track(d, plan, e, com, com_vel, [0, 1])
            return (0, 1), None, acc, cop
        assert self.traj is not None
        acc[:2], cop = self._track(d, plan, e, com, com_vel, [1 - i])
        if e >= t_shift + c.touchdown_after * (t_down - t_shift) and ev.contact[i] and self._near_ground(d, i):
            self._touchdown(d, com, com_vel, plan, e, diag)
            acc[:2], cop = self._track(d, self.plan_ if self.phase == "shift" else None, self.t - self.t0,
                                       com, com_vel, [0, 1])
            return (0, 1), None, acc, cop
        late = max(0.0, e - t_down)  # past the planned touchdown: keep lowering the foot until it lands
        swing = self.tasks.swing_row(d, i, self.traj, self.t, late)
        diag["swing_target"] = self.tasks.last_swing_target
        return (1 - i,), swing, acc, cop

    def _near_ground(self, d, i: int) -> bool:
        """Whether foot ``i``'s sole has its lowest corner within ``touchdown_clearance`` of the swing's landing
        height: the kinematic check an F/T contact of the swing foot needs to count as its touchdown."""
        c = self.cfg.touchdown_clearance
        return c is None or self.traj is None or \
            lowest_corner(d.foot_pos[i], d.foot_rot[i], self.foot_half) - self.traj.end[2] <= c

    def _land(self, d, plan: MPCPlan, e: float, diag: dict) -> None:
        """Record an F/T touchdown (early or late) and make the landed foot a stance foot: phase ``balance``."""
        i = self.swing_foot
        assert i is not None
        self.steps += 1
        landed, planned = d.foot_pos[i, :2].copy(), plan.footsteps[0].copy()
        self.landings.append((planned, landed))
        diag.update(touchdown=SIDES[i], landed=landed, planned=planned, touchdown_error=e - float(
            plan.touchdown_times[0]))
        self.phase, self.plan_, self.swing_foot, self.traj = "balance", None, None, None
        self.t0 = self.t
        self.tasks.touchdown(d)

    def _touchdown(self, d, com, com_vel, plan: MPCPlan, e: float, diag: dict) -> None:
        """F/T touchdown: record it, replan from the new feet when ξ is outside them (4.3.6)."""
        self._land(d, plan, e, diag)
        lo, hi = support_box(d.foot_pos, (0, 1), self.foot_half)
        xi = capture_point(com[:2], com_vel[:2], lipm_omega(com[2] - d.feet_mid[2]))
        if self._support_violation(d, xi) > self.cfg.trigger_margin or self.cfg.replan_at_touchdown:
            self._replan(d, com, com_vel, np.clip(plan.cop_at(e), lo, hi), "touchdown")


def prmpc_dbfc(env) -> SteppingPolicy:
    """PR-MPC + DBFC stepping, every strategy (no step, 1 or 2 steps with either foot), privileged state, both
    angular-momentum additions (Ḣ damping and the momentum-adjusted COM velocity)."""
    return SteppingPolicy(env)


def prmpc_dbfc_one_step(env) -> SteppingPolicy:
    """At most one step (NS, LS1, RS1)."""
    return SteppingPolicy(env, SteppingConfig(strategies=("NS", "LS1", "RS1")))


def prmpc_dbfc_no_momentum(env) -> SteppingPolicy:
    """Without the angular-momentum additions (no Ḣ damping while stepping, the plain COM velocity in PR-MPC)."""
    return SteppingPolicy(env, SteppingConfig(momentum_damping=0.0, momentum_in_plan=False))


def prmpc_dbfc_damping_only(env) -> SteppingPolicy:
    """Ḣ damping alone: the plain COM velocity for the trigger, PR-MPC and the tracking (the default before the
    tenth session)."""
    return SteppingPolicy(env, SteppingConfig(momentum_in_plan=False))


def prmpc_dbfc_real_feet(env) -> SteppingPolicy:
    """PR-MPC planning on the real feet (``plan_support_scale=1.0``; the default plans on the force controller's)."""
    return SteppingPolicy(env, SteppingConfig(plan_support_scale=1.0))


def prmpc_dbfc_held_cop(env) -> SteppingPolicy:
    """The default of the thirty-first session: the weight shift's COP held where the trigger left it
    (:func:`~hpe_baselines.stepping.config.held_cop_stepping`, ``cop_lead=0``)."""
    return SteppingPolicy(env, held_cop_stepping())


def prmpc_dbfc_earlier(env) -> SteppingPolicy:
    """The stepping policy before the thirty-first session (:func:`~hpe_baselines.stepping.config.earlier_stepping`:
    the momentum-damping weight 1e-3, PR-MPC on the real feet, the weight shift's COP held), the policy of the
    README's older stepping rows."""
    return SteppingPolicy(env, earlier_stepping())


def prmpc_dbfc_touchdown_posture(env) -> SteppingPolicy:
    """The legs' posture reference held at their touchdown angles instead of the IK's (``leg_posture="touchdown"``,
    the policy before the IK posture)."""
    return SteppingPolicy(env, SteppingConfig(leg_posture="touchdown"))


def prmpc_dbfc_estimated(env) -> SteppingPolicy:
    """The same on the robot's sensors through the feet-extension EKF (6.6;
    :class:`~hpe_baselines.wbc.state.FeetEKFState`). **Decision:** the stepping policy's estimated state is 6.6's
    estimator, not the standing one: a step lifts a foot, which the standing estimator's model (both feet fixed,
    the base velocity from both) does not describe, and 6.6 is the thesis's extension for moving feet (the foot
    positions are states, their process noise set by the load share α). Measured: above the standing estimator
    in every direction (README)."""
    return SteppingPolicy(env, SteppingConfig(standing=StandingConfig(state="feet_ekf")))


def prmpc_dbfc_standing_estimator(env) -> SteppingPolicy:
    """The same on the standing estimator (ch. 6, :class:`~hpe_baselines.wbc.state.SensorState`: both feet assumed
    planted for the base velocity), the estimated variant before the twelfth session."""
    return SteppingPolicy(env, SteppingConfig(standing=StandingConfig(state="estimated")))


def prmpc_dbfc_full_feet(env) -> SteppingPolicy:
    """The standing phase on the feet's whole COP rectangles (``corner=2``; with ``momentum_in_plan=False`` as well,
    below the trigger action for action the DBFC-VMC ankle policy)."""
    return SteppingPolicy(env, SteppingConfig(corner=2.0))


def prmpc_dbfc_no_stall(env) -> SteppingPolicy:
    """Without the stall trigger (``stall_residual=None``): a step only when ξ leaves the support. Through the
    hydraulic adapter this is the default (``SteppingConfig.stall_actuations``)."""
    return SteppingPolicy(env, SteppingConfig(stall_residual=None))
