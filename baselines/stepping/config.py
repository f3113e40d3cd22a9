"""Settings of the PR-MPC + DBFC stepping policy (SI units; see :mod:`hpe_baselines.stepping.policy`)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from hpe_baselines.mpc import PRMPCConfig
from hpe_baselines.mpc.multi_strategy import STRATEGIES
from hpe_baselines.wbc.contact_forces import TORSION_BOUNDS
from hpe_baselines.wbc.standing import StandingConfig
from hpe_baselines.wbc.weighted_id import STEPPING_ROWS, TABLE_7_1
from humanoid_push_envs.actuators import action_modes
from humanoid_push_envs.contact import ContactDetectorConfig
from humanoid_push_envs.core.errors import ConfigError, check_choice, check_range

#: Weights of the stepping force controller's objectives (Eq. 7.12's form). Unlike Table 7.1 (the hip strategy,
#: which lets the COM drift to use the COP row), the COM is the main task in all three axes; the torso follows
#: it, the swing foot is nearly a constraint, the posture is a regularizer. The momentum-damping row (Ḣ_des =
#: −K_H L) weighs 1e-2 (Table 7.1: 1e-4; thirty-first session, 1e-3 before: :func:`earlier_stepping`, decision
#: under ``SteppingConfig.plan_support_scale``).
STEP_WEIGHTS = {"COM": (0.1, 0.1, 0.1), "ANG": 1e-2, "HIP": 1.0, "TOR": 1e-4, "COP": 0.0, "SWING": 10.0,
                "POSTURE": 1e-2}


@dataclass
class SteppingConfig:
    """Attributes (SI units):
        standing: the standing policy used until a step is planned (and its state source, ch. 6).
        strategies: Multi-Strategy PR-MPC's set (4.4): NS, LS1, RS1, LS2, RS2.
        step_time: single-support duration of each planned step (s; PR-MPC's ``step_time``, a multiple of its
            ``dt``). **Decision:** 0.25 s, not the 0.4 s of Table 4.1's model column (the thesis does not give
            its simulation's step time): on the humanoid a 0.4 s swing lets the COM run over and past the
            stance foot (a forward push of 26 N·s reached 0.8 m/s forward and 0.6 m/s sideways by touchdown) and
            every push above ~26 N·s forward fell; 0.3 s and 0.25 s recover up to ~36 and ~40 N·s forward with
            one step (measured, see the stepping issue's notes).
        mpc: other PRMPCConfig overrides (shift_time, weights, ...).
        replan: ``"touchdown"`` (4.3.6) or ``"every_tick"`` (the chosen strategy re-optimized every swing tick,
            the swing foot re-targeted).
        replan_period: re-optimize the chosen strategy (weight shift; swing with ``"every_tick"``) on every
            ``replan_period``-th control tick of its manoeuvre (counted from the plan's start; 1: every tick), the
            plan of the last re-optimization tracked in between.
        replan_at_touchdown: plan again at every touchdown even when the capture point is inside the new
            support (otherwise only when it is outside).
        liftoff_trigger: also plan when the F/T sensors report a foot off the ground while standing (the robot
            tips over a foot edge before its capture point leaves the support). Off: measured, it fires on
            the brief unloading of a foot in pushes the ankle strategy holds, and halves the recoveries.
        trigger_margin: plan when ξ is farther than this outside the support box (m).
        stall_residual, stall_time, stall_depth: also plan a step (the best feasible stepping strategy, even
            where the no-step one costs less) when the standing phase's contact solve (5.11) has missed the wrench
            the COM and torso tasks ask for by more than ``stall_residual`` (‖K F − u‖∞, N or N·m) on every tick
            of ``stall_time`` (s) while ξ is more than ``stall_depth`` (m) inside the support box;
            ``stall_residual=None``: off. **Decision** (not in the thesis, whose Multi-Strategy PR-MPC is the
            only trigger): 150, 0.05 s and 0.02 m. Pushes of 31-41 N·s between the protocol's directions
            (60-70°, 290-300°) left ξ inside the box of both feet, 1 cm behind the toe of the loaded foot, the
            box's front edge carried forward by the other, unloaded foot: the ankle strategy's COP saturated, the
            torso tipped 15-25° and both feet turned and slid for 0.4 s before ξ left the (by then moved) box,
            too late for any step. The depth: nearer the edge the capture-point trigger is about to fire, and
            plans from the state it then has; without it a stall plan made 1 mm inside the edge of a sideways
            push (90°, 40 N·s, still acting) chose the inside foot first and fell, and the sideways maxima
            dropped to 38.75 N·s. See the README's stepping section for the measured sweeps.
        stall_actuations: the actuations (the env's ``action_mode``, or the ``actuation`` of the hydraulic
            adapter's torque view) under which the stall trigger is on. **Decision**: ``("torque",)``. Through
            the hydraulic adapter the stall fires on the same pushes as in torque mode (residuals of 150-170 at
            32.5 N·s, 90°), but the steps it starts fail there while the ankle strategy alone holds them: with
            it the hydraulic maxima at 90°, 135°, 225° and 270° fell 4-7 N·s below the ankle policy's on the same
            adapter (README's stepping section).
        edge_time: also plan a step when ξ has stayed inside the support but within ``stall_depth`` (m) of its
            edge for ``edge_time`` (s) of standing ticks in a row: the best feasible strategy that swings the foot
            nearest ξ first; ``None``: off; on under ``stall_actuations``. **Decision** (not in the thesis): 0.1
            s, the push's duration (the first value tried). Traced (270°, 34.06 N·s, seed 2, at most one step):
            a saturated ankle strategy held ξ 0.2-2.5 cm inside the loaded foot's outer edge for 0.63 s while the
            unloaded foot slid 16 cm inward and turned 27°; when ξ crossed the edge the feet stood 8.5 cm apart
            and the step fell (the ankle policy alone fell on the same push). The stall trigger's depth leaves this
            band to the capture-point trigger, which did not fire. The foot: the best stepping plan there (as for
            a stall) swung the inner, unloaded foot first and fell where the capture-point trigger, 28 ms later,
            stepped out with the loaded one (no momentum handling, 40 N·s at 90°, seed 1; that row lost 7.5 N·s
            sideways); PR-MPC itself, left to choose, kept the no-step strategy at the edge.
        xi_gain: k_ξ of the plan's capture-point tracking.
        cop_lead: the COM tracking reads the plan's COP this far ahead of now (s). A plan re-optimized on every
            tick (the weight shift always, the swing with ``replan="every_tick"``) starts from the COP commanded
            last (the model's COP state), so read at "now" it gives that COP back, and its capture point is the
            measured one: the COP never moves. A lead applies the plan's COP rate (the receding horizon's first
            input). **Decision** (thirty-second session): 0.005 s, the walker's value (two control ticks at
            400 Hz). With 0, the default before (:func:`held_cop_stepping`), the 0.1 s weight shift held the COP
            where the trigger had left it, PR-MPC's planned COP motion was never applied, and the COP jumped onto
            the stance foot at lift-off. Measured (thesis72, 8 directions, README's stepping section): the sums
            of the maxima 395.0 → 407.5 N·s on seeds 0-2, 402.2 → 416.3 on seeds 3-5, 393.1 → 399.7 on seeds
            100-102 (non-monotone pairs 2 → 4, 2 → 1, 4 → 8 of 24); one tick (0.0025) 405.0 and 406.2, 0.01
            400.0 and 409.7 on the first two.
        momentum_damping: K_H (1/s) of Ḣ_des = −K_H L once stepping; 0 disables.
        momentum_in_plan: use the momentum-adjusted COM velocity ċ + κ (L_y, −L_x)/(m z) (L: the centroidal
            angular momentum) everywhere the policy reads the COM velocity: the trigger's capture point,
            PR-MPC's start and the plan's tracking (one velocity: a plan started from it but tracked with the
            plain one pushes the COM toward the virtual velocity; that first version lost 3-12 N·s). On by
            default (decision, tenth session): on the hull support it lifts the forward maximum from 39.69 to
            47.50 N·s and backward from 50.31 to 59.38 (README's stepping section; thesis 8.1 names the missing
            momentum as a reason real pushes failed); False is ``prmpc_dbfc_damping_only``.
        momentum_actuations: the actuations (as for ``stall_actuations``) under which ``momentum_in_plan``
            applies. **Decision**: ``("torque",)``. Through the hydraulic adapter the momentum-adjusted velocity
            lowered the maxima in 7 of 8 directions (by up to 8.75 N·s at 135° and 225°), below the ankle
            policy's on the same adapter at 90°, 135° and 225° (README's stepping section).
        momentum_gain: κ in [0, 1]: the fraction of L the controller is expected to hand to the COM (1: all of
            it, the torso task stops the body's rotation within ~0.1 s of a push; 0: the plain velocity).
        swing_clearance: apex of the swing (m; 5.6.5: "a predefined height of 5cm").
        swing_kp, swing_kd: swing-foot task gains (1/s², 1/s).
        swing_max_error: the swing task's position error is clipped to this length (m).
        limit_horizon: T of the force controller's joint-range rows, q + q̇ T + ½ q̈ T² in range (s).
        landing_speed: past the planned touchdown the swing target keeps descending at this speed (m/s).
        torso_kp, torso_kd: torso orientation task (1/s², 1/s).
        posture_kp, posture_kd: joint posture task (1/s², 1/s); leg_posture_weight scales its leg rows.
        leg_posture: the legs' posture reference: ``"ik"`` (default; 5.6.5/7.2.1: the inverse kinematics on the
            planned feet, COM and torso, one IK step per tick, re-synced to the robot at each touchdown:
            :mod:`hpe_baselines.stepping.posture`) or ``"touchdown"`` (their angles at the last touchdown, held;
            the walker's, for its tick budget). Measured (thesis72, 8 directions, seeds 0-2): the IK is within the
            bisection's resolution of the held angles in 7 directions and recovers 4.4 N·s more backward.
        hip_yaw_weight: ``None`` (default): the hip-yaw joints are leg joints like the others (reference: their
            angle at the last touchdown). A number: their reference stays at the home angle (the pelvis faces the
            feet) and this weight replaces ``leg_posture_weight`` on their rows (the walker uses 10, see
            :func:`hpe_baselines.walking.config.walking_stepping`).
        weights: the force controller's objective weights (keys of Table 7.1 + SWING, POSTURE).
        touchdown_after: fraction of the planned swing before an F/T touchdown counts.
        touchdown_clearance: an F/T touchdown of the swing foot counts only while the lowest corner of its sole
            (kinematics) is within this height (m) of its landing height; ``None``: the F/T sensor alone (the
            thesis). **Decision** (not in the thesis): 0.03. The sensor reads the foot's own inertia as load
            (−m_foot a): a fast swing decelerating near its apex read 105-150 N, above the detector's contact
            load, with the sole 12 cm up (traced: 47.8 and 48.1 N·s forward, seed 1: the policy went to double
            support with a foot in the air and fell 8 and 14 steps later). Every real touchdown traced in 15
            trials near the maxima had the lowest corner at most 0.2 cm above the landing height.
        min_knee_bend: the COM height is lowered below the standing height where a leg in contact (or the swing
            leg at its footstep) would otherwise bend its knee less than this (rad).
        support_scale: the COP region used by the COM tracking and the force controller's COP constraints, as a
            fraction of the foot (a COP on the edge lets the foot roll over it at the smallest model error).
        plan_support_scale: PR-MPC's COP regions (4.3.2), as a fraction of each foot's half-sizes; None: the same
            ``support_scale`` the COM tracking and the force controller use (an ``mpc`` override of
            ``foot_half_length``/``foot_half_width`` wins). **Decision** (thirty-first session, with the momentum
            weight ``weights["ANG"]`` 1e-2 instead of 1e-3): None, 4.3.2's "smaller-than-actual-size feet", the
            feet the force controller can put its COP on. Planned on the real feet (1.0, the default before:
            :func:`earlier_stepping`) the plan counts on COP the controller cannot reach: after the first step
            the capture point ends beyond the landed foot, no step looks cheapest while ξ leaves the staggered
            stance, and near the maxima the recoveries run to 5-15 steps whose outcome flips from one probe to
            the next. Measured (thesis72, 8 directions, README's stepping section): the two changes together lift
            the sum of the maxima 378.8 → 395.0 N·s on seeds 0-2 and 380.9 → 402.2 on seeds 3-5 and cut the
            non-monotone seed-direction pairs 3 → 2 and 8 → 2 of 24 (on the feet EKF with noise 7 → 4), for
            backward −3.8 and −4.7 N·s; either alone does less (the weight alone: 397.8 / 394.4 N·s but 5 and 7
            pairs; the feet alone: 8 → 2 pairs, backward −4.1 and −3.1).
        support_region: the base of support the capture point is tested against (the trigger, the stall's depth,
            the touchdown replan): ``"hull"``, the convex hull of the feet's rectangles (3.2's "the capture point
            remains inside the base of support"), or ``"box"``, their bounding box. **Decision**: the hull. The
            box holds points outside the support once the feet are staggered, so after a step, or after a foot
            slid, the policy waited where a step was due: at 45 N·s on 16 directions × seeds 3-7 the hull
            recovers 66 of 80 trials and the box 45 (at 40 N·s 73 and 74). The COM tracking's COP clamp stays
            the box (a hull clamp cost 0.3-2.2 N·s in 6 of 8 directions when measured).
        corner: the corners cut off every foot's COP region in the standing phase (the ankle strategy's contact
            solve): |x|/d_x + |y|/d_y ≤ ``corner`` (:class:`~hpe_baselines.wbc.contact_forces.ContactForceConfig`;
            2 cuts nothing; the stepping phase keeps its ``support_scale`` rectangles). **Decision** (not in the
            thesis): 1.6. A box sole loaded at its corner rests on one MuJoCo contact point, with no torsional
            friction. Pushes a little off sideways (67.5°, 112.5°, ...) drove the standing phase's COP into the
            front- or rear-outer corner of the loaded foot, which rolled onto it, turned by 50-120° and slid;
            10 of 20 pushes of 28 N·s there were not recovered (9 falls after 4-10 steps). Measured on 16
            directions × seeds 3-7 (80 trials): at 28 N·s the rectangle recovers 70, the cut 80; at 33 N·s 67
            and 76. Cutting the stepping phase's regions as well (1.6: 80 and 74; 1.7: 80 and 70; 1.85: 77 at
            28 N·s) cost 1-7 N·s of the protocol's maxima and was not kept (see the README's stepping section).
        torsion: the feet's yaw-moment bound in both phases' contact wrenches
            (:class:`~hpe_baselines.wbc.contact_forces.ContactForceConfig`): ``"half_size"`` (default) or
            ``"cwc"``, the rectangle's exact contact wrench cone (no yaw moment at a corner).
    """

    standing: StandingConfig = field(default_factory=StandingConfig)
    strategies: tuple[str, ...] = tuple(STRATEGIES)
    step_time: float = 0.25
    mpc: dict = field(default_factory=dict)
    replan: str = "touchdown"
    replan_period: int = 1
    replan_at_touchdown: bool = False
    liftoff_trigger: bool = False
    trigger_margin: float = 0.0
    stall_residual: float | None = 150.0
    stall_time: float = 0.05
    stall_depth: float = 0.02
    stall_actuations: tuple[str, ...] = ("torque",)
    edge_time: float | None = 0.1
    xi_gain: float = 1.5
    cop_lead: float = 0.005
    momentum_damping: float = 2.0
    momentum_in_plan: bool = True
    momentum_gain: float = 1.0
    momentum_actuations: tuple[str, ...] = ("torque",)
    swing_clearance: float = 0.05
    swing_kp: float = 400.0
    swing_kd: float = 40.0
    landing_speed: float = 0.3
    swing_max_error: float = 0.15
    limit_horizon: float = 0.05
    torso_kp: float = 100.0
    torso_kd: float = 20.0
    posture_kp: float = 100.0
    posture_kd: float = 20.0
    leg_posture_weight: float = 0.1
    leg_posture: str = "ik"
    hip_yaw_weight: float | None = None
    weights: dict = field(default_factory=lambda: dict(STEP_WEIGHTS))
    touchdown_after: float = 0.5
    touchdown_clearance: float | None = 0.03
    support_scale: float = 0.8
    plan_support_scale: float | None = None
    support_region: str = "hull"
    corner: float = 1.6
    torsion: str = "half_size"
    min_knee_bend: float = 0.3
    contact: ContactDetectorConfig = field(default_factory=ContactDetectorConfig)

    def __post_init__(self) -> None:
        unknown = set(self.strategies) - set(STRATEGIES)
        if unknown or not self.strategies:
            raise ConfigError(f"strategies={self.strategies!r}; choose from {list(STRATEGIES)}")
        fields = {f.name for f in dataclasses.fields(PRMPCConfig)} - {"n_steps", "first_swing", "replan",
                                                                      "step_time"}
        bad = set(self.mpc) - fields
        if bad:
            raise ConfigError(f"mpc has unknown keys {sorted(bad)}; allowed {sorted(fields)}")
        check_choice("replan", self.replan, ("touchdown", "every_tick"))
        if not isinstance(self.replan_period, int) or isinstance(self.replan_period, bool) \
                or not 1 <= self.replan_period <= 100:
            raise ConfigError(f"replan_period={self.replan_period!r} must be an int in [1, 100] (control ticks)")
        check_choice("support_region", self.support_region, ("hull", "box"))
        check_choice("leg_posture", self.leg_posture, ("touchdown", "ik"))
        check_range("step_time", self.step_time, 0.05, 2.0)
        allowed = {**TABLE_7_1, **STEPPING_ROWS}
        bad = set(self.weights) - set(allowed)
        if bad:
            raise ConfigError(f"weights has unknown objectives {sorted(bad)}; allowed {sorted(allowed)}")
        self.weights = {**STEP_WEIGHTS, **self.weights}
        check_range("cop_lead", self.cop_lead, 0.0, 0.1)
        check_range("trigger_margin", self.trigger_margin, -0.1, 0.5)
        if self.stall_residual is not None:
            check_range("stall_residual", self.stall_residual, 0.0, 1e5, lo_open=True)
        check_range("stall_time", self.stall_time, 0.0, 1.0)
        check_range("stall_depth", self.stall_depth, 0.0, 0.5)
        if self.edge_time is not None:
            check_range("edge_time", self.edge_time, 0.0, 5.0, lo_open=True)
        modes = action_modes()
        for name in ("stall_actuations", "momentum_actuations"):
            setattr(self, name, tuple(getattr(self, name)))
            for mode in getattr(self, name):
                check_choice(f"{name} entry", mode, modes)
        for name in ("xi_gain", "momentum_damping", "swing_kp", "swing_kd", "torso_kp", "torso_kd", "posture_kp",
                     "posture_kd"):
            check_range(name, getattr(self, name), 0.0, 1e5)
        check_range("momentum_gain", self.momentum_gain, 0.0, 1.0)
        check_range("swing_clearance", self.swing_clearance, 0.0, 0.3)
        check_range("swing_max_error", self.swing_max_error, 1e-3, 1.0)
        check_range("limit_horizon", self.limit_horizon, 1e-3, 1.0)
        check_range("landing_speed", self.landing_speed, 0.0, 5.0)
        check_range("leg_posture_weight", self.leg_posture_weight, 0.0, 1e3)
        if self.hip_yaw_weight is not None:
            check_range("hip_yaw_weight", self.hip_yaw_weight, 0.0, 1e3)
        check_range("touchdown_after", self.touchdown_after, 0.0, 1.0)
        if self.touchdown_clearance is not None:
            check_range("touchdown_clearance", self.touchdown_clearance, 0.0, 0.5, lo_open=True)
        check_range("min_knee_bend", self.min_knee_bend, 0.0, 1.5)
        check_range("support_scale", self.support_scale, 0.1, 1.0)
        if self.plan_support_scale is not None:
            check_range("plan_support_scale", self.plan_support_scale, 0.1, 1.0)
        check_range("corner", self.corner, 1.0, 2.0)
        check_choice("torsion", self.torsion, TORSION_BOUNDS)


def held_cop_stepping(cfg: SteppingConfig | None = None) -> SteppingConfig:
    """``cfg`` (default: the defaults) as the stepping policy of the thirty-first session: the weight shift's COP held
    where the trigger left it (``cop_lead=0``; decision under ``SteppingConfig.cop_lead``)."""
    return dataclasses.replace(cfg or SteppingConfig(), cop_lead=0.0)


def earlier_stepping(cfg: SteppingConfig | None = None) -> SteppingConfig:
    """``cfg`` (default: the defaults) as the stepping policy before the thirty-first session: the momentum-damping
    weight 1e-3 (``weights["ANG"]``), PR-MPC planning on the real feet (``plan_support_scale=1.0``) and the weight
    shift's COP held (:func:`held_cop_stepping`). The policy the README's older stepping rows,
    :func:`~hpe_baselines.stepping.policy.prmpc_dbfc_earlier` and the tests that pin a band found on it were
    measured on."""
    cfg = held_cop_stepping(cfg)
    return dataclasses.replace(cfg, weights={**cfg.weights, "ANG": 1e-3}, plan_support_scale=1.0)
