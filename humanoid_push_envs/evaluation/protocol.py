"""The push-recovery protocol: one scenario, one trial, one documented success rule.

A trial resets the env with a seed, lets the policy stand for ``settle_time``, applies exactly one push of
impulse J (N·s) in a fixed horizontal direction (degrees relative to the robot's heading, 0 = forward,
90 = left) at the pushed body's point, and watches a recovery window after the push ends.

Success rule (:class:`SuccessRule`): no fall and no physics divergence from the reset until
``recovery_window`` seconds after the push ends, and (criterion ``"rest"``, standing) the horizontal COM speed
below ``speed_threshold`` at the end of the window; criterion ``"upright"`` (walking) drops the speed test.
Failure reasons: ``"fall"`` (the env terminated; its ``info["termination"]`` is kept), ``"fall_before_push"``,
``"diverged"``, ``"not_recovered"`` (still moving at the end of the window), ``"push_not_applied"`` (a
phase-locked push whose gait phase did not come within ``MAX_PHASE_WAIT``), ``"policy_error"`` (an
exception, NaN or a wrong shape from the policy).

A phase-locked push (``PushScenario.gait_phase``) starts at the first control step after ``settle_time`` at which
the env's gait clock is in the named phase; the window is measured from the push's real start.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

import humanoid_push_envs  # noqa: F401  (registers the ids)
from humanoid_push_envs.core.errors import ConfigError, PolicyError, check_choice, check_range
from humanoid_push_envs.core.policy import Policy, as_policy, reset_policy
from humanoid_push_envs.evaluation.steps import StepCounter
from humanoid_push_envs.pushes import PULSE_SHAPES, parse_gait_phase


@dataclass(frozen=True)
class PushScenario:
    """Everything that defines the push of a trial, except its impulse and direction (swept)."""

    env_id: str = "HumanoidPush/Stand-v0"
    env_kwargs: dict = field(default_factory=dict)
    body: str = "torso"  # pushed body (MuJoCo envs); point-mass envs push the COM
    point: tuple[float, float, float] | None = None  # body frame (m); None: mid-torso
    duration: float = 0.1  # s
    shape: str = "rect"
    settle_time: float = 1.0  # s from reset to the push (standing); for Walk-v0, the push time
    #: a phase-locked push (MuJoCo envs): "left:0.5" = at 50 % of the left single support (env's F/T gait clock,
    #: :mod:`humanoid_push_envs.gait`), the first such moment after ``settle_time``; None: at ``settle_time``
    gait_phase: str | None = None

    def __post_init__(self) -> None:
        if self.env_id not in gym.registry:
            raise ConfigError(f"env_id={self.env_id!r} is not registered; known HumanoidPush ids: "
                              f"{sorted(k for k in gym.registry if k.startswith('HumanoidPush/'))}")
        if "push" in self.env_kwargs or "episode_length_s" in self.env_kwargs:
            raise ConfigError("env_kwargs must not set 'push' or 'episode_length_s': the protocol sets them")
        if self.env_kwargs.get("info_level", "full") != "full":
            raise ConfigError(f"env_kwargs info_level={self.env_kwargs['info_level']!r}: the protocol reads the "
                              "privileged info (COM, feet, pushes); leave it at 'full'")
        check_range("duration", self.duration, 1e-4, 10.0)
        check_choice("shape", self.shape, PULSE_SHAPES)
        check_range("settle_time", self.settle_time, 0.0, 100.0)
        if self.gait_phase is not None:
            if self.env_id.startswith("HumanoidPush/LIPM"):
                raise ConfigError(f"gait_phase={self.gait_phase!r}: the simple-model envs have no feet to time it")
            support, fraction = parse_gait_phase(self.gait_phase)
            object.__setattr__(self, "gait_phase", f"{support}:{fraction:g}")

    def push_config(self, impulse: float, direction_deg: float) -> dict:
        cfg = {"impulse_range": (impulse, impulse), "direction_deg": direction_deg, "duration": self.duration,
               "shape": self.shape, "first_time": self.settle_time, "max_pushes": 1}
        if not self.env_id.startswith("HumanoidPush/LIPM"):
            cfg["body"] = self.body
            cfg["point"] = self.point
        if self.gait_phase is not None:
            cfg["gait_phase"] = self.gait_phase
        return cfg

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


#: ``"rest"``: no fall and at rest at the end of the window (standing); ``"upright"``: no fall until the end of
#: the window (walking, where the robot keeps moving)
CRITERIA = ("rest", "upright")
#: the longest wait for a phase-locked push's gait phase after ``settle_time`` (s); a push that never came is a
#: failure with reason ``"push_not_applied"``
MAX_PHASE_WAIT = 2.0


@dataclass(frozen=True)
class SuccessRule:
    recovery_window: float = 3.0  # s after the push ends
    speed_threshold: float = 0.1  # m/s, horizontal COM speed at the end of the window ("rest" only)
    criterion: str = "rest"

    def __post_init__(self) -> None:
        check_range("recovery_window", self.recovery_window, 0.0, 100.0, lo_open=True)
        check_range("speed_threshold", self.speed_threshold, 0.0, 10.0, lo_open=True)
        check_choice("criterion", self.criterion, CRITERIA)


#: The protocol's default success rule (3 s window, 0.1 m/s).
DEFAULT_RULE = SuccessRule()


@dataclass
class TrialRecord:
    """One trial's outcome and trajectory summary (SI units)."""

    target_impulse: float  # N·s, as asked
    impulse: float  # N·s, as applied (reported by the env)
    direction_deg: float
    seed: int
    success: bool
    reason: str | None  # None on success
    detail: str | None  # env termination reason or the policy error
    delta_v: float  # m/s, impulse / mass
    peak_com_offset: float  # m, largest horizontal COM distance from its position at the push start
    steps_taken: int  # steps after the push start: lift-off and landing >= 2 cm away (evaluation.steps)
    time_to_recover: float | None  # s after the push end until the COM speed stays under the threshold
    end_time: float  # s of simulated time

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


def _act(policy: Policy, obs, state, first: bool, space: gym.spaces.Box):
    """Call the policy's ``predict``; check the action (a :class:`PolicyError` says what was wrong)."""
    try:
        action, state = policy.predict(obs, state=state, episode_start=np.array([first]), deterministic=True)
    except Exception as e:  # the policy's own failure is the trial's outcome, not the sweep's
        raise PolicyError(f"{type(e).__name__}: {e}") from e
    action = np.asarray(action, dtype=np.float64)
    if action.shape != space.shape:
        raise PolicyError(f"action shape {action.shape}, expected {space.shape}")
    if not np.all(np.isfinite(action)):
        raise PolicyError("action contains NaN or inf")
    return action, state


def run_trial(scenario: PushScenario, policy_factory, impulse: float, direction_deg: float, seed: int,
              rule: SuccessRule = DEFAULT_RULE, observer=None) -> TrialRecord:
    """Run one trial. ``policy_factory(env)`` returns a fresh policy (SB3 ``predict`` or a callable);
    ``observer(env, info)``, when given, sees every step (a video recorder, a logger) and changes nothing."""
    wait = MAX_PHASE_WAIT if scenario.gait_phase is not None else 0.0
    length = scenario.settle_time + wait + scenario.duration + rule.recovery_window + 0.05
    env = gym.make(scenario.env_id, **scenario.env_kwargs, push=scenario.push_config(impulse, direction_deg),
                   episode_length_s=length)
    u: Any = env.unwrapped
    mass = u.total_mass
    push_start = scenario.settle_time
    push_end = push_start + scenario.duration
    window_end = push_end + rule.recovery_window
    started = scenario.gait_phase is None  # a phase-locked push's times are known once it starts
    try:
        policy = as_policy(policy_factory(env))
        reset_policy(policy)
    except Exception as e:
        return TrialRecord(impulse, impulse, direction_deg, seed, False, "policy_error",
                           f"{type(e).__name__}: {e}", impulse / mass, 0.0, 0, None, 0.0)
    obs, info = env.reset(seed=seed)
    state, first = None, True
    com0 = None
    peak, steps = 0.0, StepCounter()
    slow_since = None
    applied = impulse
    reason = detail = None
    t = 0.0
    while True:
        try:
            action, state = _act(policy, obs, state, first, u.action_space)
        except PolicyError as e:
            reason, detail = "policy_error", str(e)
            break
        first = False
        obs, _, terminated, truncated, info = env.step(action)
        if observer is not None:
            observer(env, info)
        t = float(info["time"]) if math.isfinite(info["time"]) else t
        if "push_finished" in info:
            applied = info["push_finished"]["impulse"]
        if info.get("physics_diverged"):
            reason, detail = "diverged", ",".join(info.get("mujoco_warnings", []))
            break
        if not started:
            if info["push"]["index"] >= 0:
                started = True
                push_start = float(info["push"]["start_time"])
                push_end = push_start + scenario.duration
                window_end = push_end + rule.recovery_window
            elif t >= scenario.settle_time + wait:
                reason, detail = "push_not_applied", f"gait phase {scenario.gait_phase} not reached by {t:.2f} s"
                break
        if started and t >= push_start:
            if com0 is None:
                com0 = info["com_pos"][:2].copy()
            peak = max(peak, float(np.hypot(*(info["com_pos"][:2] - com0))))
            steps.update(info)
        if terminated:
            reason = "fall" if started and t >= push_start else "fall_before_push"
            detail = info.get("termination")
            break
        if started and t >= push_end:
            speed = float(np.hypot(*info["com_vel"][:2]))
            slow_since = (slow_since if slow_since is not None else t) if speed < rule.speed_threshold else None
        if (started and t >= window_end - 1e-9) or truncated:
            if slow_since is None and rule.criterion == "rest":
                reason = "not_recovered"
            break
    env.close()
    ttr = None if slow_since is None or reason is not None else max(0.0, slow_since - push_end)
    if not started and reason is None:  # the episode ended before the push could come
        reason, detail = "push_not_applied", f"gait phase {scenario.gait_phase} not reached by {t:.2f} s"
    return TrialRecord(target_impulse=impulse, impulse=applied, direction_deg=direction_deg, seed=seed,
                       success=reason is None, reason=reason,
                       detail=detail, delta_v=applied / mass, peak_com_offset=peak, steps_taken=steps.count,
                       time_to_recover=ttr, end_time=t)
