"""Random pushes in physical units: force pulses at a point on a body, applied through ``xfrc_applied``.

A push is a horizontal force pulse of impulse J (N·s) and duration D (s), rectangular (F = J/D) or
half-sine (F(t) = πJ/(2D)·sin(πt/D)). Each physics step applies the *average* force of the pulse over that
step, computed in closed form, so the applied impulse equals J to rounding error whatever the phase of
the pulse against the step grid. The direction is an angle in the horizontal plane relative to the
robot's heading (pelvis yaw) when the push starts: 0° pushes forward (+x of the robot), 90° to its left.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field

import numpy as np

from humanoid_push_envs.core.errors import (
    ConfigError,
    check_bool,
    check_choice,
    check_range,
    check_vector,
    config_from_value,
)

PULSE_SHAPES = ("rect", "half_sine")


def _pair(name: str, value, lo: float, hi: float | None) -> tuple[float, float]:
    try:
        a, b = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be a (low, high) pair, got {value!r}") from None
    check_range(f"{name}[0]", a, lo, hi)
    check_range(f"{name}[1]", b, lo, hi)
    if a > b:
        raise ConfigError(f"{name}={value!r} must satisfy low <= high")
    return a, b


def _factors(name: str, value) -> tuple[float, ...]:
    try:
        v = tuple(value)
    except TypeError:
        raise ConfigError(f"{name}={value!r} must be a list of positive factors (one per direction)") from None
    if not 1 <= len(v) <= 360:
        raise ConfigError(f"{name} must have 1 to 360 factors, got {len(v)}")
    return tuple(check_range(f"{name}[{i}]", x, 0.0, 100.0, lo_open=True) for i, x in enumerate(v))


def direction_factor(factors: tuple[float, ...], direction_deg: float) -> float:
    """The factor at ``direction_deg`` of k factors at 0°, 360°/k, ... (linear, periodic; ``push.direction_scale``)."""
    k = len(factors)
    u = (direction_deg % 360.0) * k / 360.0
    i = int(u) % k  # (% again: a direction just below 360° can round u up to k)
    f = u - int(u)
    return factors[i] + f * (factors[(i + 1) % k] - factors[i])


@dataclass(frozen=True)
class PushConfig:
    """The ``push`` group of an env's configuration.

    Attributes:
        enabled: apply pushes at all.
        body: name of the pushed body.
        point: application point in the body frame (m); ``None`` is the middle of the torso
            (the thesis's push location) when ``body == "torso"``, else the body origin.
        impulse_range: (low, high) of the impulse magnitude J, N·s, drawn uniformly.
        direction_deg: fixed direction (degrees, 0 = forward, 90 = left) or ``None`` for uniform.
        duration: pulse duration D, s.
        shape: ``"rect"`` or ``"half_sine"``.
        first_time: start time of the first push (settle time after reset), s.
        interval_range: (low, high) of the gap between the end of a push and the start of the next, s.
        max_pushes: stop after this many pushes (``None``: no limit).
        direction_scale: direction-dependent impulses: k positive factors at k evenly spaced directions (0°,
            360°/k, ...; relative to the heading, as ``direction_deg``), interpolated linearly and periodically;
            each push's impulse drawn from ``impulse_range`` is multiplied by the factor at its direction, so the
            range can be given relative to, e.g., a policy's per-direction maxima (pushes that are equally hard in
            every direction). ``None`` (default): 1 in every direction.
        gait_phase: phase-locked pushes: ``(support, fraction)`` or ``"support:fraction"`` — each push, once its
            time has come (``first_time``, then the interval), waits for the env's gait clock
            (:mod:`humanoid_push_envs.gait`, from the F/T sensors) to be in ``support`` (``"left"`` / ``"right"``:
            single support on that foot; ``"double"``) with at least ``fraction`` ∈ [0, 1) of the phase's
            expected duration elapsed, and starts at that control step. ``None`` (default): by time only.
    """

    enabled: bool = True
    body: str = "torso"
    point: tuple[float, float, float] | None = None
    impulse_range: tuple[float, float] = (5.0, 15.0)
    direction_deg: float | None = None
    duration: float = 0.1
    shape: str = "rect"
    first_time: float = 1.0
    interval_range: tuple[float, float] = (2.0, 3.0)
    max_pushes: int | None = None
    direction_scale: tuple[float, ...] | None = None
    gait_phase: tuple[str, float] | None = None

    def __post_init__(self) -> None:
        if self.gait_phase is not None:
            object.__setattr__(self, "gait_phase", parse_gait_phase(self.gait_phase))
        check_bool("push.enabled", self.enabled)
        if not isinstance(self.body, str):
            raise ConfigError(f"push.body={self.body!r} must be a body name (a string)")
        object.__setattr__(self, "impulse_range", _pair("push.impulse_range", self.impulse_range, 0.0, 1e4))
        object.__setattr__(self, "interval_range", _pair("push.interval_range", self.interval_range, 0.01, 1e4))
        check_range("push.duration", self.duration, 1e-4, 10.0)
        check_choice("push.shape", self.shape, PULSE_SHAPES)
        check_range("push.first_time", self.first_time, 0.0, 1e4)
        if self.direction_deg is not None:
            check_range("push.direction_deg", self.direction_deg, -360.0, 360.0)
        if self.point is not None:
            object.__setattr__(self, "point", check_vector("push.point", self.point, 3, "m, body frame"))
        if self.max_pushes is not None and (isinstance(self.max_pushes, bool) or not isinstance(
                self.max_pushes, (int, float)) or int(self.max_pushes) != self.max_pushes or self.max_pushes < 0):
            raise ConfigError(f"push.max_pushes={self.max_pushes!r} must be a non-negative integer or None")
        if self.direction_scale is not None:
            object.__setattr__(self, "direction_scale", _factors("push.direction_scale", self.direction_scale))

    @classmethod
    def from_value(cls, value: PushConfig | dict | None) -> PushConfig:
        """Accept a config, a dict of fields (unknown keys rejected) or ``None`` (defaults)."""
        return config_from_value(cls, value, "push")


GAIT_SUPPORTS = ("left", "right", "double")


def parse_gait_phase(value) -> tuple[str, float]:
    """``(support, fraction)`` from a pair or a ``"support:fraction"`` string (``push.gait_phase``)."""
    if isinstance(value, str):
        support, sep, frac = value.partition(":")
        value = (support, frac if sep else None)
    try:
        support, fraction = value
        fraction = float(fraction)
    except (TypeError, ValueError):
        raise ConfigError(f"push.gait_phase={value!r} must be (support, fraction) or 'support:fraction', e.g. "
                          f"'left:0.5'") from None
    check_choice("push.gait_phase support", support, GAIT_SUPPORTS)
    check_range("push.gait_phase fraction", fraction, 0.0, 1.0, hi_open=True)
    return str(support), fraction


@dataclass
class PushRecord:
    """One push, as reported in ``info["push_finished"]`` and ``env.push_history``."""

    index: int
    start_time: float  # s
    duration: float  # s
    impulse: float  # N·s, the applied impulse
    delta_v: float  # m/s, impulse / total mass
    direction_deg: float  # relative to the heading at the start
    force_dir_world: tuple[float, float, float]
    shape: str

    def as_dict(self) -> dict:
        return asdict(self)


def pulse_impulse(shape: str, impulse: float, duration: float, a: float, b: float) -> float:
    """Impulse (N·s) of the pulse between times ``a`` and ``b`` measured from its start (clipped to it)."""
    a, b = max(a, 0.0), min(b, duration)
    if b <= a:
        return 0.0
    if shape == "rect":
        return impulse * (b - a) / duration
    w = math.pi / duration
    return 0.5 * impulse * (math.cos(w * a) - math.cos(w * b))


@dataclass
class PushScheduler:
    """Times pushes and draws them from the env's generator (passed in, never stored).

    Call :meth:`reset` at an episode start, then :meth:`force` once per physics step.
    """

    config: PushConfig
    total_mass: float
    next_start: float = math.inf
    index: int = -1  # index of the current or last push; -1 before the first
    active: bool = False
    _impulse: float = 0.0  # magnitude of the current push
    _direction: float = 0.0
    _dir_world: np.ndarray = field(default_factory=lambda: np.zeros(3))
    _start: float = 0.0
    applied: float = 0.0  # impulse applied so far by the current (or last) push, N·s
    history: list[PushRecord] = field(default_factory=list)
    #: a push may begin only while this is true (the env sets it each control step for phase-locked pushes)
    gate: bool = True

    def with_impulse_range(self, impulse_range) -> PushConfig:
        """Use ``impulse_range`` (low, high) N·s from the next push on; returns the new (validated) config."""
        self.config = dataclasses.replace(self.config, impulse_range=tuple(impulse_range))
        return self.config

    def reset(self) -> None:
        self.index, self.active, self.applied = -1, False, 0.0
        self.history.clear()
        self.next_start = self.config.first_time if self._more_allowed() else math.inf

    def _more_allowed(self) -> bool:
        c = self.config
        return c.enabled and (c.max_pushes is None or self.index + 1 < c.max_pushes)

    def force(self, t: float, dt: float, heading: Callable[[], float], rng: np.random.Generator
              ) -> tuple[np.ndarray | None, PushRecord | None]:
        """Average force (world, N) over the physics step [t, t + dt], and the record of a push that ended in it.

        ``heading()`` gives the pelvis yaw (rad); it is called only when a push starts in this step.
        """
        c = self.config
        if not self.active and t + dt > self.next_start and self.gate:
            self._begin(heading(), rng, t)
        if not self.active:
            return None, None
        j = pulse_impulse(c.shape, self._impulse, c.duration, t - self._start, t + dt - self._start)
        self.applied += j
        finished = None
        if t + dt >= self._start + c.duration - 1e-12:
            finished = self._finish(rng)
        return self._dir_world * (j / dt), finished

    def _begin(self, heading: float, rng: np.random.Generator, t: float) -> None:
        c = self.config
        self.index += 1
        self.active = True
        self._start = max(self.next_start, t)  # later than planned only when a gait-phase gate held it back
        self._impulse = float(rng.uniform(*c.impulse_range))
        self._direction = float(rng.uniform(0.0, 360.0)) if c.direction_deg is None else float(c.direction_deg)
        if c.direction_scale is not None:
            self._impulse *= direction_factor(c.direction_scale, self._direction)
        ang = heading + math.radians(self._direction)
        self._dir_world = np.array([math.cos(ang), math.sin(ang), 0.0])
        self.applied = 0.0

    def _finish(self, rng: np.random.Generator) -> PushRecord:
        c = self.config
        self.active = False
        rec = PushRecord(index=self.index, start_time=self._start, duration=c.duration, impulse=self.applied,
                         delta_v=self.applied / self.total_mass, direction_deg=self._direction,
                         force_dir_world=tuple(self._dir_world.tolist()), shape=c.shape)
        self.history.append(rec)
        gap = float(rng.uniform(*c.interval_range))
        self.next_start = self._start + c.duration + gap if self._more_allowed() else math.inf
        return rec

    def state(self, force: np.ndarray | None, point: np.ndarray, copy: bool = True) -> dict:
        """The ``info["push"]`` entry: push state after the last physics step of a control step. ``copy=False``:
        ``force`` and ``point`` are fresh arrays the caller keeps no reference to, stored as they are."""
        return {
            "active": self.active,
            "force": np.zeros(3) if force is None else force.copy() if copy else force,
            "point": point.copy() if copy else point,
            "impulse": self.applied,
            "target_impulse": self._impulse if self.index >= 0 else 0.0,
            "direction_deg": self._direction if self.index >= 0 else 0.0,
            "index": self.index,
            "start_time": self._start if self.index >= 0 else None,  # s; None before the first push
            "next_start": self.next_start,
        }
