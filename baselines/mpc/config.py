"""Configuration of Push Recovery MPC (thesis 4.3). SI units; x forward, y left, world frame.

Timing (4.3.1, fixed ahead of time): an initial double-support *shift* phase of ``shift_time`` (the COP moves
onto the stance foot), then ``n_steps`` single-support phases of ``step_time`` each, stance feet
alternating, each ending with the touchdown of the swing foot, then double support until the end of the
horizon. Between two steps the weight moves to the new stance foot at touchdown (the "instant transfer"
form of "Alternate Forms", 4.3.2): the COP rate is not bounded, only penalised (w3), so this is feasible.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from humanoid_push_envs.core.errors import ConfigError, check_choice, check_range
from humanoid_push_envs.models.simple import SimpleModelParams

OBJECTIVES = ("com", "capture_point")
REPLAN = ("every_tick", "touchdown")
FEET = ("left", "right")


@dataclass(frozen=True)
class PRMPCConfig:
    """PR-MPC parameters.

    Attributes:
        horizon_steps: N, the number of lookahead timesteps (thesis: 30).
        dt: timestep of the prediction (s; thesis: 0.05).
        n_steps: M, footsteps of lookahead, 0..3.
        first_swing: the foot that steps first (``"left"`` or ``"right"``).
        shift_time: initial double-support weight shift (s); a multiple of ``dt``.
        step_time: single-support duration of each step (s); a multiple of ``dt``.
        w_com, w_vel, w_input, w_step: w1-w4 of Eq. (4.17) (COM position, COM velocity, COP rate, footstep
            against its reference). With ``objective="capture_point"`` (4.37) w1 weighs the capture point,
            w2 is unused, w3/w4 as before.
        w_step_width: w4 of the footsteps' lateral (y) coordinate only (``None``: ``w_step``), so that the step
            width can be held near ``nominal_step_width`` without also tying the step length to v_des·T.
        objective: ``"com"`` (4.17) or ``"capture_point"`` (4.37-4.39; with ``desired_velocity`` ≠ 0 the
            walking goal of 4.40).
        desired_velocity: (ẋ, ẏ) of the walking objective (4.40), m/s.
        foot_half_length, foot_half_width: Δx, Δy of the COP regions (4.24-4.25), from the ankle (m).
            ``None`` (default): from the robot description, see :meth:`for_robot` (the shorter of ankle-to-toe
            and ankle-to-heel, half the foot width). Set them smaller than the real foot to plan with
            "smaller-than-actual-size feet" (4.3.2).
        nominal_step_width: lateral offset of the reference footstep from its stance foot (m); the reference
            of each step is [x_stance, y_stance ± width] (4.17's p_ref, "bias towards a desired step width").
            ``None`` (default): the robot's stance width.
        max_stance_width: largest |Δx| and |Δy| between a new footstep and its stance foot (m).
        min_lateral_gap: smallest lateral distance from a new footstep to its stance foot, on its own side
            (m): the legs never cross.
        terminal_capture: add the constraint that the capture point at the horizon end lies in the final
            double-support region (not in the thesis; makes an unrecoverable state an infeasible QP).
        replan: ``"every_tick"`` (continuous re-optimisation) or ``"touchdown"`` (4.3.6).
        phase_resolution: bin width of the discretized phase lookup (4.3.4), s.
        backend: QP backend (``"daqp"`` default, chosen by benchmarks/bench_mpc.py; or ``"osqp"``).
    """

    horizon_steps: int = 30
    dt: float = 0.05
    n_steps: int = 1
    first_swing: str = "right"
    shift_time: float = 0.1
    step_time: float = 0.4
    w_com: float = 1.0
    w_vel: float = 1.0
    w_input: float = 1e-3
    w_step: float = 1e-2
    w_step_width: float | None = None
    objective: str = "com"
    desired_velocity: tuple[float, float] = (0.0, 0.0)
    foot_half_length: float | None = None
    foot_half_width: float | None = None
    nominal_step_width: float | None = None
    max_stance_width: float = 0.5
    min_lateral_gap: float = 0.15
    terminal_capture: bool = False
    replan: str = "every_tick"
    phase_resolution: float = 0.005
    backend: str = "daqp"

    def __post_init__(self) -> None:
        if not isinstance(self.horizon_steps, int) or not 2 <= self.horizon_steps <= 400:
            raise ConfigError(f"horizon_steps={self.horizon_steps!r} must be an int in [2, 400]")
        if not isinstance(self.n_steps, int) or not 0 <= self.n_steps <= 3:
            raise ConfigError(f"n_steps={self.n_steps!r} must be an int in [0, 3]")
        check_range("dt", self.dt, 1e-3, 1.0)
        for name in ("shift_time", "step_time"):
            v = check_range(name, getattr(self, name), 0.0, 5.0)
            if abs(v / self.dt - round(v / self.dt)) > 1e-9:
                raise ConfigError(f"{name}={v!r} must be a multiple of dt={self.dt!r}")
        if self.step_time <= 0:
            raise ConfigError(f"step_time={self.step_time!r} is out of range; allowed (0, 5]")
        for name in ("w_com", "w_vel", "w_input", "w_step"):
            check_range(name, getattr(self, name), 0.0, 1e9)
        if self.w_step_width is not None:
            check_range("w_step_width", self.w_step_width, 0.0, 1e9)
        if self.w_input <= 0:
            raise ConfigError("w_input must be > 0 (it keeps the QP strictly convex); allowed (0, 1e9]")
        check_choice("objective", self.objective, OBJECTIVES)
        check_choice("replan", self.replan, REPLAN)
        check_choice("first_swing", self.first_swing, FEET)
        check_choice("backend", self.backend, ("daqp", "osqp"))
        if len(self.desired_velocity) != 2:
            raise ConfigError("desired_velocity must be (vx, vy)")
        for v in self.desired_velocity:
            check_range("desired_velocity", v, -5.0, 5.0)
        if self.foot_half_length is not None:
            check_range("foot_half_length", self.foot_half_length, 0.0, 1.0, lo_open=True)
        if self.foot_half_width is not None:
            check_range("foot_half_width", self.foot_half_width, 0.0, 1.0, lo_open=True)
        if self.nominal_step_width is not None:
            check_range("nominal_step_width", self.nominal_step_width, 0.0, 2.0)
        check_range("max_stance_width", self.max_stance_width, 0.0, 3.0, lo_open=True)
        check_range("min_lateral_gap", self.min_lateral_gap, 0.0, self.max_stance_width)
        check_range("phase_resolution", self.phase_resolution, 1e-4, self.dt)
        if abs(self.dt / self.phase_resolution - round(self.dt / self.phase_resolution)) > 1e-9:
            raise ConfigError(f"phase_resolution={self.phase_resolution!r} must divide dt={self.dt!r}")

    @property
    def horizon(self) -> float:
        return self.horizon_steps * self.dt

    def replace(self, **changes: Any) -> PRMPCConfig:
        return dataclasses.replace(self, **changes)

    def for_robot(self, p: SimpleModelParams) -> PRMPCConfig:
        """This config with the robot-derived fields left at ``None`` filled from ``p``: the COP region
        half-sizes min(δ⁺, −δ⁻) and w/2 about the ankle, the nominal step width W."""
        half_length = min(p.foot_front, -p.foot_back)
        return self.replace(
            foot_half_length=half_length if self.foot_half_length is None else self.foot_half_length,
            foot_half_width=p.foot_width / 2 if self.foot_half_width is None else self.foot_half_width,
            nominal_step_width=p.stance_width if self.nominal_step_width is None else self.nominal_step_width)
