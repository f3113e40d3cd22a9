"""Settings of the PR-MPC walking policy (SI units; see :mod:`hpe_baselines.walking.policy`)."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from hpe_baselines.stepping.config import SteppingConfig, earlier_stepping
from hpe_baselines.wbc.standing import StandingConfig
from humanoid_push_envs.core.errors import ConfigError, check_choice, check_range


def walking_stepping(standing: StandingConfig | None = None) -> SteppingConfig:
    """The walker's default stepping settings (on ``standing``, default the privileged-state standing policy):
    re-optimized every tick, the COP read 5 ms ahead, and the hip-yaw joints held at their home angle
    (``hip_yaw_weight=10``: posture weight 10 · w_POSTURE = 0.1, the COM task's). At 0.6 m/s the stance foot's
    torsional friction saturates and the force controller turns the free pelvis as a reaction wheel: with the
    hip-yaw references following each touchdown (the stepping default) both hip-yaw joints and the waist
    reached their ±0.6 rad limits within 3 s and primus fell; with weight 1 they still swung to ±0.65 rad while
    the speed ramped up, with 10 they stay under 0.3 rad (primus seeds 0 1, thesis72 seed 1; 100 is no
    better). The legs' posture reference stays at their touchdown angles (``leg_posture="touchdown"``): the IK
    posture of the stepping policy costs ~200 µs a tick, and the walker's tick, re-planned every tick, has no
    room for it under 1 ms. The feet's COP regions keep their corners (``corner=2``), a stalled ankle
    strategy plans no step (``stall_residual=None``, ``edge_time=None``), the capture point is tested against the feet's
    bounding box (``support_region="box"``) and read from the plain COM velocity (``momentum_in_plan=False``), and
    an F/T touchdown needs no kinematic check (``touchdown_clearance=None``): the walking tables were measured so,
    before the stepping policy gained them. The feet's yaw moment is bounded by the rectangle's exact contact wrench
    cone (``torsion="cwc"``, twenty-sixth session): with the COP-blind bound the force controller asked a stance
    foot for its full yaw moment with the COP in a corner of the sole, where the box sole rests on one contact
    point; the sole pivoted on it (up to 15 rad/s) and, on the robot's own sensors, the feet EKF, which nails a
    loaded foot to the ground, read the pivot as COM motion (README). The momentum-damping task (Ḣ_des = −K_H L)
    weighs 1e-2, ten times the stepping default of then (thirtieth session; the stepping default since the
    thirty-first, kept explicit here as the walker's own decision): pushed at 135° in mid single support, primus's
    pelvis spun 27° in 0.1 s on the weight 1e-3, both hip-yaw joints hit their ±0.6 rad limits and the walk ran away
    to 1.3 m/s (fell at 40 N·s); with 1e-2 the spin is damped and the trial recovers to ≥ 100 N·s. A stiffer hip-yaw
    posture instead (weight 100) made it worse (32 of 36 single-support grid trials against 35; 1e-2: 36).
    PR-MPC's push-recovery strategies (standing, before the walk starts) plan on the real feet
    (``plan_support_scale=1.0``), as when the walking tables were measured; the stepping policy plans on the force
    controller's since the thirty-first session."""
    return SteppingConfig(standing=standing or StandingConfig(), replan="every_tick", cop_lead=0.005,
                          hip_yaw_weight=10.0, leg_posture="touchdown", corner=2.0, stall_residual=None, edge_time=None,
                          support_region="box", momentum_in_plan=False, touchdown_clearance=None, torsion="cwc",
                          weights={"ANG": 1e-2}, plan_support_scale=1.0)


@dataclass
class WalkingConfig:
    """Attributes (SI units):
        stepping: the stepping policy underneath: the standing policy before the first step and after
            stopping, the push-recovery steps while standing, the force controller, the swing and the contact
            detector. ``replan="every_tick"`` by default: the walking plan is re-optimized on every
            tick, the swing foot re-targeted (4.6.3's footsteps moved after a push, Fig. 4.6).
        step_time, double_support_time: the single- and double-support time of each walking step (s; fixed
            ahead of time, 4.3.1); their sum, the step period, must be a multiple of PR-MPC's dt (0.05 s).
        lookahead: footsteps planned ahead by the walking PR-MPC (5.6.5: three), 1..3.
        speed: a fixed commanded forward speed (m/s, along the robot's heading); ``None`` (default): read
            the env's ``command`` observation (``Walk-v0``), or 0 where there is none.
        in_place: at a zero command keep stepping in place (4.6.2) instead of stopping to stand.
        stop_speed: commands with |v| below this are zero (m/s).
        max_acceleration: the desired velocity follows the command at most this fast (m/s²; ``None``: at once).
            4.6.3 ramped the command "slowly ... from zero to 0.4 m/s and back to zero"; a step change from
            standing made the first step overshoot (0.8 m/s after 1 s for a 0.4 m/s command on primus) and the
            walk fall sideways.
        max_speed_lead, max_speed_lag: the desired speed PR-MPC is given is at most ``max_speed_lead`` above and
            ``max_speed_lag`` below the robot's forward COM speed (along the walk's heading; m/s; ``None``: no
            bound on that side). **Decision** (beyond the thesis): after a push that slows the walk the ramped
            command is still the full speed, and PR-MPC asked for the whole difference at once: the next steps
            overshot (primus, 47.5 N·s backward at mid double support: −0.19 → 1.22 m/s within 1.3 s, the pelvis
            yawing 25-35°) and the walk fell 2-3 s after a push it had caught; after a forward push it braked as
            hard. With the difference bounded the walk returns to the command through the steps it can take
            (README). Unpushed walks never meet 0.2: there the ramp stays within 0.05-0.10 m/s of the COM speed.
        w_com, w_vel, w_input, w_step: the walking PR-MPC's weights w1-w4 (Eq. 4.17: COM position toward the
            final feet, COM velocity toward v_des, COP rate, footstep against its reference; with the
            capture-point objective w_com weighs the capture point and w_vel is unused).
        w_step_width: the footsteps' lateral weight alone (``None``: ``w_step``; PRMPCConfig). **Decision**
            (beyond the thesis): 10, so the walk keeps the robot's standing stance width (0.25 m) instead of the
            0.16-0.17 m the velocity and COP terms settle on with 0.01: a sideways push in double support meets
            the stance the standing ankle policy holds its maxima on. With ``w_step=10`` (both axes) the steps
            were as wide, but each step's length was pulled toward v_des·T too and the walks fell 0.05-0.25 m/s
            short of the command; weighting the width alone they keep it (README, walking decisions).
        max_stance_width: PR-MPC's footstep reach (m): |Δx| and |Δy| of a footstep from its stance foot.
            **Decision:** 0.7, not Table 4.1's 0.5: pushed sideways toward the foot that stays, the catching
            step of the quick step below lands at the reach limit with the capture point at its outer edge
            (measured with 0.5 and 0.6; the README's walking decisions have the rows). With the held 0.25 m
            stance (``w_step_width``) the sideways double-support maxima met the planner's own LIPM capacity at
            0.6 (99-110 %); 0.7 raises it (primus, pushed toward the staying foot at mid double support: 0.55
            -> 0.62 m/s) and the humanoid follows (sideways double-support maxima +4-9 N·s); 0.75 and 0.8 added
            1-2 of 24 grid trials, within the seeds' spread (README, *Reach 0.7 m*). Unpushed walks never reach
            it.
        objective: the walking PR-MPC's objective: ``"com"`` (Eq. 4.17 with Ċ_des = v_des; default) or
            ``"capture_point"`` (Eqs. 4.37-4.40, the thesis's forward walking). **Decision:** Eq. 4.40's goal is
            constant within each support phase (the stance foot + v_des/ω), so it asks the capture point to
            stand still through every single support; closed loop on the exact LIPM (0.35 s steps, 3
            footsteps ahead; ``python -m hpe_baselines.walking.lipm``) it walks at 0.004/0.097/0.318 m/s for
            commands of 0.2/0.4/0.6 m/s, 4.17's velocity term at 0.203/0.401/0.600 m/s. The position term (weight
            ``w_com``, small) keeps the COM between the final feet laterally.
        start_shift_time: the double support before the first step of a walk (s; a multiple of PR-MPC's dt):
            gait initiation needs time to move the COM toward the stance foot (the COP goes to the swing foot
            first), which the 0.1 s shift between walking steps does not give.
        switch_ratio: in each walking double support the step is also planned with the other foot swinging,
            taken when its plan costs less than this times the current one's (0: off; Multi-Strategy PR-MPC,
            4.4, within the walk).
        quick_step_ratio: in each walking double support the step is also planned with the rest of the double
            support skipped (lift-off now, the touchdown that much sooner), taken when its plan costs less than
            this times the current one's (0: off, the thesis's fixed timing of 4.3.1). Unpushed the two cost
            about the same (ratios 0.92-1.0 measured over 2 s of walking), and after a push toward the foot that
            stays the quick one ~0.3 of the other.
    """

    stepping: SteppingConfig = field(default_factory=walking_stepping)
    step_time: float = 0.25
    double_support_time: float = 0.1
    lookahead: int = 3
    speed: float | None = None
    in_place: bool = False
    stop_speed: float = 0.02
    max_acceleration: float | None = 0.5
    max_speed_lead: float | None = 0.2
    max_speed_lag: float | None = 0.2
    w_com: float = 0.1
    w_vel: float = 1.0
    w_input: float = 1e-3
    w_step: float = 1e-2
    w_step_width: float | None = 10.0
    max_stance_width: float = 0.7
    objective: str = "com"
    start_shift_time: float = 0.3
    switch_ratio: float = 0.0
    quick_step_ratio: float = 0.5

    def __post_init__(self) -> None:
        if not isinstance(self.stepping, SteppingConfig):
            raise ConfigError(f"stepping must be a SteppingConfig, got {type(self.stepping).__name__}")
        if not isinstance(self.lookahead, int) or not 1 <= self.lookahead <= 3:
            raise ConfigError(f"lookahead={self.lookahead!r} must be an integer in [1, 3] (footsteps)")
        if self.speed is not None:
            check_range("speed", self.speed, -1.0, 2.0)
        if not isinstance(self.in_place, bool):
            raise ConfigError(f"in_place={self.in_place!r} must be True or False")
        check_range("stop_speed", self.stop_speed, 0.0, 0.5)
        if self.max_acceleration is not None:
            check_range("max_acceleration", self.max_acceleration, 0.0, 100.0, lo_open=True)
        for name in ("max_speed_lead", "max_speed_lag"):
            if getattr(self, name) is not None:
                check_range(name, getattr(self, name), 0.0, 2.0, lo_open=True)
        check_range("w_com", self.w_com, 0.0, 1e9)
        check_range("w_vel", self.w_vel, 0.0, 1e9)
        check_range("w_input", self.w_input, 0.0, 1e9, lo_open=True)
        check_range("w_step", self.w_step, 0.0, 1e9)
        if self.w_step_width is not None:
            check_range("w_step_width", self.w_step_width, 0.0, 1e9)
        check_range("max_stance_width", self.max_stance_width, 0.2, 3.0)
        check_range("step_time", self.step_time, 0.05, 2.0)
        check_range("double_support_time", self.double_support_time, 0.0, 1.0)
        period = self.step_time + self.double_support_time
        if abs(period / 0.05 - round(period / 0.05)) > 1e-9:
            raise ConfigError(f"step_time + double_support_time = {period!r} s must be a multiple of 0.05 s "
                              "(PR-MPC's dt)")
        check_range("start_shift_time", self.start_shift_time, 0.05, 2.0)
        if abs(self.start_shift_time / 0.05 - round(self.start_shift_time / 0.05)) > 1e-9:
            raise ConfigError(f"start_shift_time={self.start_shift_time!r} s must be a multiple of 0.05 s "
                              "(PR-MPC's dt)")
        check_range("switch_ratio", self.switch_ratio, 0.0, 1.0)
        check_range("quick_step_ratio", self.quick_step_ratio, 0.0, 1.0)
        check_choice("objective", self.objective, ("com", "capture_point"))
        check_choice("stepping.replan", self.stepping.replan, ("touchdown", "every_tick"))


def earlier_walker(cfg: WalkingConfig | None = None) -> WalkingConfig:
    """``cfg`` (default: the defaults) as the walker before the held step width, the 0.7 m reach and the momentum
    weight 1e-2 (twenty-seventh to thirtieth sessions): the free step width (``w_step_width=None``), footsteps
    within 0.6 m (``max_stance_width``) and the momentum-damping weight of the stepping policy then (``weights["ANG"]``
    of :func:`~hpe_baselines.stepping.config.earlier_stepping`). The
    walker the older README rows, :func:`~hpe_baselines.walking.policy.prmpc_walk_half_size` and the tests that pin
    a band found on it were measured on."""
    cfg = cfg or WalkingConfig()
    stepping = replace(cfg.stepping, weights={**cfg.stepping.weights, "ANG": earlier_stepping().weights["ANG"]})
    return replace(cfg, w_step_width=None, max_stance_width=0.6, stepping=stepping)
