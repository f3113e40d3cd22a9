"""The PR-MPC walking policy (thesis 4.3.7, 4.6.2-4.6.3, 5.6.5): continuous footstep planning at a commanded
velocity on the stepping policy's force controller.

    command (obs ``command`` or a fixed speed), ramped (``max_acceleration``) and kept within
        ``max_speed_lead`` / ``max_speed_lag`` of the COM's forward speed -> v_des = v · walk heading
    double support (``shift``, the first ``double_support_time`` of each step period): PR-MPC (Eq. 4.17 with its
        velocity term toward v_des, ``lookahead`` footsteps ahead, fixed timing 4.3.1), re-optimized every tick
    single support (``swing``): the first planned footstep tracked by the swing foot, re-optimized and
        re-targeted every tick (``stepping.replan="every_tick"``: 4.6.3's footsteps moved after a push)
    F/T touchdown -> the next step starts at once, the other foot swinging (the manoeuvre clock restarts)
    quick step: in each double support the same step with the rest of the double support skipped is planned too,
        and taken (lift-off now) when it costs less than ``quick_step_ratio`` (0.5) times the current plan

A walk starts from standing when the command is non-zero (the stance foot is the one nearer the capture point;
a ``start_shift_time`` gait-initiation shift) and stops when it is zero again: at the next touchdown the walker
hands over to the stepping policy's ``balance`` phase (capture point regulated to the centre of the feet; a
push-recovery step when it is outside). ``in_place=True`` walks in place at a zero command instead (4.6.2:
"continuously asking the robot to perform a two-step push recovery").

**Gait clock.** ``gait`` (also ``last["gait"]``): ``support`` (``"double"``, or the stance foot ``"left"`` /
``"right"``), ``stance`` and ``swing`` feet, ``phase`` ∈ [0, 1) through the current step (double support, then
single support, on the planned timing) and ``step`` (steps since the walk began); ``phase`` is ``None`` while
standing. (The env's own clock, ``info["gait"]``, comes from the F/T sensors and times each support phase
separately.)

**Decisions** (see :class:`WalkingConfig` for the objective, the ramp and the timing): the walking plan is
re-optimized on every tick, not only "just after each touchdown" as in 5.6.5 (``stepping.replan="touchdown"`` is
the option): both walk (0.392 m/s for a 0.4 m/s command, thesis72, seeds 0 and 1), but a 30 N·s push to the
right at mid left single support falls when the footstep is fixed at lift-off and is recovered when it is
re-targeted (measured). The walk's direction is its heading at the start, held by the torso and the swing feet.
The quick step leaves 4.3.1's fixed timing where a push makes it pay: pushed toward the foot that stays, the
capture point runs away from the new stance foot through the whole weight shift before the catching step, which
then met its reach (0.5 m, Table 4.1) with the capture point beyond the foot; with the quick step and a 0.6 m reach
the sideways double-support maxima rose from 25 to 35 N·s (README).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from hpe_baselines.mpc import PRMPC, PRMPCConfig, lipm_state
from hpe_baselines.mpc.plan import MPCPlan
from hpe_baselines.stepping.policy import SIDES, SteppingPolicy
from hpe_baselines.stepping.support import support_box
from hpe_baselines.walking.config import WalkingConfig, earlier_walker, walking_stepping
from hpe_baselines.wbc.standing import StandingConfig
from humanoid_push_envs.models.simple import simple_params

#: strategy names of the walking plans, by the foot that swings first
WALK_STRATEGIES = {"left": "WL", "right": "WR"}
#: the first step of a walk (the longer gait-initiation shift)
START_STRATEGIES = {"left": "WL0", "right": "WR0"}
_WALK_NAMES = {**{v: (k, False) for k, v in WALK_STRATEGIES.items()},
               **{v: (k, True) for k, v in START_STRATEGIES.items()}}


class WalkingPolicy(SteppingPolicy):
    """PR-MPC walking on a ``"torque"``-mode HumanoidPush env (SB3 ``predict``); see the module docstring.

    ``walking`` is true from the first walking step until the stop; ``gait`` is the gait clock.
    """

    def __init__(self, env, cfg: WalkingConfig | None = None):
        self.wcfg = cfg or WalkingConfig()
        super().__init__(env, self.wcfg.stepping)
        u = env.unwrapped
        w = self.wcfg
        #: the step period T = double + single support (s); PR-MPC plans steps T apart with the weight moved at
        #: touchdown (4.3.2's instant transfer), and the executed step spends its first ``double_support_time``
        #: of T in double support before lift-off, so plan and execution share one clock
        self.cycle = w.step_time + w.double_support_time
        base = PRMPCConfig(**self.cfg.mpc).replace(
            objective=w.objective, n_steps=w.lookahead, step_time=self.cycle, replan="every_tick",
            w_com=w.w_com, w_vel=w.w_vel, w_input=w.w_input, w_step=w.w_step, w_step_width=w.w_step_width,
            max_stance_width=w.max_stance_width)
        p = simple_params(u.desc.params)
        self.walk = {(side, start): PRMPC(base.replace(first_swing=side, shift_time=w.start_shift_time if start
                                                       else 0.0), params=p)
                     for side in SIDES for start in (False, True)}
        layout = u.obs_layout
        self._cmd = layout["command"].start if "command" in layout else None

    @classmethod
    def from_env(cls, env, **kwargs) -> WalkingPolicy:
        return cls(env, WalkingConfig(**kwargs))

    def reset(self) -> None:
        super().reset()
        self.walking = False
        self.walk_steps = 0
        self._vd = np.zeros(2)
        self._speed = 0.0
        self.foot_switches = 0
        self.quick_steps = 0

    # -- the command --------------------------------------------------------------------------------
    def command(self, obs: np.ndarray) -> float:
        """Commanded forward speed (m/s): the fixed ``speed``, else the observation's ``command``, else 0."""
        if self.wcfg.speed is not None:
            return float(self.wcfg.speed)
        return 0.0 if self._cmd is None else float(obs[self._cmd])

    def _wants_to_walk(self) -> bool:
        return abs(self._speed) >= self.wcfg.stop_speed or self.wcfg.in_place

    @staticmethod
    def _heading(d) -> float:
        R = d.foot_rot
        return float(np.mean([math.atan2(r[1, 0], r[0, 0]) for r in R]))

    # -- decisions ----------------------------------------------------------------------------------
    def _controller(self, strategy: str):
        if strategy in _WALK_NAMES:
            return self.walk[_WALK_NAMES[strategy]]
        return super()._controller(strategy)

    def _liftoff_time(self, plan: MPCPlan) -> float:
        if plan.strategy in WALK_STRATEGIES.values():
            return self.wcfg.double_support_time
        return super()._liftoff_time(plan)

    def _plan_options(self) -> dict:
        if self.plan_ is not None and self.plan_.strategy in _WALK_NAMES:
            return {"desired_velocity": self._vd}
        return {}

    def _decide(self, obs, d, com, com_vel, xi, ev) -> None:
        speed = self.command(obs)
        if not math.isfinite(speed):
            speed = 0.0
        a = self.wcfg.max_acceleration
        if a is not None:  # the desired speed ramps toward the command (4.6.3)
            speed = self._speed + min(max(speed - self._speed, -a * self.dt), a * self.dt)
        h = self._heading(d) if self.tasks.heading is None else self.tasks.heading
        ex, ey = math.cos(h), math.sin(h)
        self._speed = speed
        if self.walking:  # PR-MPC's speed kept near the robot's forward speed (a decision, WalkingConfig)
            u = float(com_vel[0]) * ex + float(com_vel[1]) * ey
            if self.wcfg.max_speed_lead is not None:
                speed = min(speed, u + self.wcfg.max_speed_lead)
            if self.wcfg.max_speed_lag is not None:
                speed = max(speed, u - self.wcfg.max_speed_lag)
        self._vd = np.array([speed * ex, speed * ey])
        if self.phase in ("stand", "balance") and self._wants_to_walk():
            stance = int(np.argmin(np.linalg.norm(d.foot_pos[:, :2] - xi, axis=1)))
            self._start_step(d, com, com_vel, 1 - stance, start=True)
            return
        super()._decide(obs, d, com, com_vel, xi, ev)
        if self.phase == "shift" and self.wcfg.switch_ratio > 0 and self.plan_ is not None \
                and self.plan_.strategy in WALK_STRATEGIES.values():
            self._maybe_switch_foot(d, com, com_vel)
        if self.phase == "shift" and self.wcfg.quick_step_ratio > 0 and self.plan_ is not None \
                and self.plan_.strategy in WALK_STRATEGIES.values() \
                and round((self.t - self.t0) / self.dt) % self.cfg.replan_period == 0:
            self._maybe_quick_step(d, com, com_vel)

    def _alternative(self, mpc, d, com, com_vel, elapsed: float, ratio: float) -> MPCPlan | None:
        """``mpc``'s plan of this step from manoeuvre time ``elapsed`` (s), when it solved, has as many footsteps as
        the current plan and costs less than ``ratio`` times it; else None."""
        plan = self.plan_
        assert plan is not None
        alt = mpc.plan(lipm_state(com[:2], com_vel[:2], self.last.get("cop_des", com[:2])), tuple(d.foot_pos[0, :2]),
                       tuple(d.foot_pos[1, :2]), elapsed, desired_velocity=self._vd)
        return alt if alt.ok and len(alt.footsteps) == len(plan.footsteps) and alt.cost < ratio * plan.cost else None

    def _maybe_switch_foot(self, d, com, com_vel) -> None:
        """Multi-Strategy PR-MPC (4.4) within the walk: before lift-off, plan the step with the other foot too
        (the same manoeuvre time) and swing that one instead when its plan costs less than ``switch_ratio`` times
        the current one's — after a push toward the side of the foot due to stay, it is the foot to move."""
        i = self.swing_foot
        assert i is not None
        other = SIDES[1 - i]
        alt = self._alternative(self.walk[other, False], d, com, com_vel, self.t - self.t0, self.wcfg.switch_ratio)
        if alt is not None:
            alt.strategy = WALK_STRATEGIES[other]
            self.plan_, self.swing_foot = alt, 1 - i
            self.foot_switches += 1

    def _maybe_quick_step(self, d, com, com_vel) -> None:
        """Multi-Strategy PR-MPC over the step timing (a decision beyond 4.3.1's fixed timing): before lift-off, plan
        the same step with the rest of the double support skipped (the foot lifts now and lands that much sooner)
        and take it when it costs less than ``quick_step_ratio`` times the current plan. Pushed toward the foot
        that stays, the capture point runs away from the stance foot through every tick of the weight shift, and
        the catching step, one step later, meets its reach; unpushed the two plans cost about the same."""
        plan = self.plan_
        assert plan is not None
        ds = self.wcfg.double_support_time
        if self.t - self.t0 >= ds - 1e-9:
            return
        mpc = self._controller(plan.strategy)
        kept = mpc.last_plan  # the current plan stays the fallback of the next solve unless the quick one is taken
        alt = self._alternative(mpc, d, com, com_vel, ds, self.wcfg.quick_step_ratio)
        if alt is not None:
            alt.strategy = plan.strategy
            self.plan_, self.t0 = alt, self.t - ds  # manoeuvre time ds: the phase machine lifts the foot this tick
            self.quick_steps += 1
        else:
            mpc.last_plan = kept

    def _start_step(self, d, com, com_vel, swing: int, start: bool = False) -> None:
        """Plan a walking step with foot ``swing`` swinging first, from now (manoeuvre time 0): ``shift``
        (``start``: the first step of a walk, after the longer gait-initiation shift)."""
        lo, hi = support_box(d.foot_pos, (0, 1), self.foot_half)
        cop = np.clip(self.last.get("cop_des", com[:2]), lo, hi)
        plan = self.walk[SIDES[swing], start].plan(lipm_state(com[:2], com_vel[:2], cop), tuple(d.foot_pos[0, :2]),
                                           tuple(d.foot_pos[1, :2]), 0.0, desired_velocity=self._vd)
        if not len(plan.footsteps):  # a HOLD plan has no footsteps: keep the current phase this tick
            return
        plan.strategy = (START_STRATEGIES if start else WALK_STRATEGIES)[SIDES[swing]]
        self.plan_, self.t0 = plan, self.t
        self.phase, self.swing_foot = "shift", swing
        if not self.walking:  # the walk's direction: the heading at its start, held by torso and feet
            self.tasks.heading = self._heading(d)
        self.walking = True
        if not self.tasks.started:
            self.tasks.start(d)

    def _touchdown(self, d, com, com_vel, plan: MPCPlan, e: float, diag: dict) -> None:
        """A walking step's touchdown starts the next step (the other foot) or, at a zero command, the stop."""
        if not (self.walking and plan.strategy in _WALK_NAMES):
            return super()._touchdown(d, com, com_vel, plan, e, diag)
        landed = self.swing_foot
        assert landed is not None
        self.walk_steps += 1
        if self._wants_to_walk():
            self._land(d, plan, e, diag)
            self._start_step(d, com, com_vel, 1 - landed)
        else:
            self.walking = False
            super()._touchdown(d, com, com_vel, plan, e, diag)

    # -- the gait clock -----------------------------------------------------------------------------
    @property
    def gait(self) -> dict:
        """The gait clock (see the module docstring)."""
        if not (self.walking and self.phase in ("shift", "swing") and self.swing_foot is not None):
            return {"support": "double", "stance": None, "swing": None, "phase": None, "step": self.walk_steps}
        assert self.plan_ is not None
        e = self.t - self.t0
        period = float(self.plan_.touchdown_times[0])  # the first step's double support + swing (s)
        stance = SIDES[1 - self.swing_foot]
        return {"support": "double" if self.phase == "shift" else stance, "stance": stance,
                "swing": SIDES[self.swing_foot], "phase": min(max(e / period, 0.0), 1.0 - 1e-9),
                "step": self.walk_steps}

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        action, state = super().predict(observation, state, episode_start, deterministic)
        self.last["gait"] = self.gait
        self.last["desired_velocity"] = self._vd.copy()
        return action, state


def prmpc_walk(env) -> WalkingPolicy:
    """PR-MPC walking at the env's commanded speed (``Walk-v0``'s ``command``), privileged state; stops to stand
    at a zero command."""
    return WalkingPolicy(env)


def prmpc_walk_in_place(env) -> WalkingPolicy:
    """The same, stepping in place at a zero command (4.6.2)."""
    return WalkingPolicy(env, WalkingConfig(in_place=True))


def prmpc_walk_estimated(env) -> WalkingPolicy:
    """The walker on the robot's own sensors: the feet-extension EKF of 6.6 fed by kinematics, IMU and F/T
    (:class:`~hpe_baselines.wbc.state.FeetEKFState`) instead of the privileged state."""
    return WalkingPolicy(env, WalkingConfig(stepping=walking_stepping(StandingConfig(state="feet_ekf"))))


def prmpc_walk_momentum(env) -> WalkingPolicy:
    """The walker planning on the stepping policy's momentum-adjusted COM velocity (``momentum_in_plan=True``:
    ċ + κ (L_y, −L_x)/(m z), what stopping the body's rotation with ground moments adds, for the plan's start and its
    tracking; thesis 8.1's missing angular momentum, as in :func:`hpe_baselines.stepping.policy.prmpc_dbfc`). A push
    at mid torso that pitches the torso then moves the footsteps by the rotation it started too (README)."""
    return WalkingPolicy(env, WalkingConfig(stepping=dataclasses.replace(walking_stepping(), momentum_in_plan=True)))


def prmpc_walk_switch_feet(env) -> WalkingPolicy:
    """The walker with the within-walk foot choice (``switch_ratio=0.5``, Multi-Strategy PR-MPC in each double
    support)."""
    return WalkingPolicy(env, WalkingConfig(switch_ratio=0.5))


def prmpc_walk_fixed_timing(env) -> WalkingPolicy:
    """The walker before the quick step: the thesis's fixed step timing (4.3.1, ``quick_step_ratio=0``),
    Table 4.1's 0.5 m footstep reach (``max_stance_width=0.5``) and the free step width (``w_step_width=None``)."""
    return WalkingPolicy(env, WalkingConfig(quick_step_ratio=0.0, max_stance_width=0.5, w_step_width=None))


def prmpc_walk_free_pelvis(env) -> WalkingPolicy:
    """The walker without the pelvis-yaw hold (``hip_yaw_weight=None``: the hip-yaw references follow each
    touchdown, as in the stepping policy): the pelvis is the force controller's free yaw reaction wheel. It
    recovers larger forward and backward pushes while walking, and fell walking primus at 0.6 m/s (see the
    README's walking decisions)."""
    return WalkingPolicy(env, WalkingConfig(stepping=dataclasses.replace(walking_stepping(), hip_yaw_weight=None)))


def prmpc_walk_half_size(env) -> WalkingPolicy:
    """The walker before the contact wrench cone: the feet's yaw moment bounded by μ' min(d_x, d_y) f_z wherever
    the COP is (``torsion="half_size"``, the stepping policy's default), on the free step width and the 0.6 m
    reach and the stepping policy's momentum-damping weight of then
    (:func:`~hpe_baselines.walking.config.earlier_walker`)."""
    stepping = dataclasses.replace(walking_stepping(), torsion="half_size")
    return WalkingPolicy(env, earlier_walker(WalkingConfig(stepping=stepping)))
