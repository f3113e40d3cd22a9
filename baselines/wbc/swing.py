"""Swing-foot trajectories for stepping (thesis 5.6.5, 7.2): from the lift-off pose to the planned footstep.

Horizontal: the quintic 10s³ − 15s⁴ + 6s⁵ of s = (t − t0)/T (zero velocity and acceleration at both ends;
for a point-to-point move it is also the minimum-jerk trajectory). Vertical, with apex ``clearance`` above
the line between the two ends at mid-swing:

* ``"quintic"`` (7.2, "fifth order spline"): the lift profile 64 s³ (1 − s)³ — zero velocity and
  acceleration at lift-off and touchdown, one smooth arc;
* ``"minimum_jerk"`` (5.6.5): two minimum-jerk segments, up to the apex and down, at rest at the apex.

SI units, world frame; ``at(t)`` clamps t to [t0, t0 + T].
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from humanoid_push_envs.core.errors import check_choice, check_range


def _smoothstep(s: float) -> tuple[float, float, float]:
    """10s³ − 15s⁴ + 6s⁵ and its first two derivatives in s."""
    return (10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5, 30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4,
            60 * s - 180 * s ** 2 + 120 * s ** 3)


@dataclass(frozen=True)
class SwingTrajectory:
    start: np.ndarray
    end: np.ndarray
    t0: float
    duration: float
    clearance: float = 0.05
    kind: str = "quintic"
    _blend: tuple = ()  # (t_i, Δend_i) of each retarget

    def __post_init__(self) -> None:
        object.__setattr__(self, "start", np.asarray(self.start, dtype=float).reshape(3))
        object.__setattr__(self, "end", np.asarray(self.end, dtype=float).reshape(3))
        check_range("duration", self.duration, 0.0, 10.0, lo_open=True)
        check_range("clearance", self.clearance, 0.0, 1.0)
        check_choice("kind", self.kind, ("quintic", "minimum_jerk"))

    def retarget(self, t: float, end: np.ndarray) -> SwingTrajectory:
        """The same swing (start, timing, lift profile) landing on a new ``end``, continuous at t: the
        horizontal offset to the new end is blended in with 10u³ − 15u⁴ + 6u⁵ over the rest of the swing
        (u from 0 at t to 1 at touchdown), so position, velocity and acceleration change smoothly."""
        return dataclasses.replace(self, end=np.asarray(end, float), _blend=(
            *self._blend, (float(t), np.asarray(end, float) - self.end)))

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position (m), velocity (m/s), acceleration (m/s²) of the sole centre at time t."""
        T = self.duration
        s = float(np.clip((t - self.t0) / T, 0.0, 1.0))
        f, df, ddf = _smoothstep(s)
        d = self.end - self.start - sum((e for _, e in self._blend), np.zeros(3))
        pos, vel, acc = self.start + f * d, df * d / T, ddf * d / T ** 2
        t_end = self.t0 + T
        for tb, delta in self._blend:
            if t >= tb and t_end > tb:
                u = min((t - tb) / (t_end - tb), 1.0)
                g, dg, ddg = _smoothstep(u)
                pos += g * delta
                vel += dg * delta / (t_end - tb)
                acc += ddg * delta / (t_end - tb) ** 2
        h = self.clearance
        if self.kind == "quintic":
            z = 64 * s ** 3 * (1 - s) ** 3
            dz = 64 * (3 * s ** 2 * (1 - s) ** 3 - 3 * s ** 3 * (1 - s) ** 2)
            ddz = 64 * (6 * s * (1 - s) ** 3 - 18 * s ** 2 * (1 - s) ** 2 + 6 * s ** 3 * (1 - s))
        else:
            u = 2 * s if s <= 0.5 else 2 * (1 - s)
            sign = 1.0 if s <= 0.5 else -1.0
            g, dg, ddg = _smoothstep(u)
            z, dz, ddz = g, 2 * sign * dg, 4 * ddg
        pos[2] += h * z
        vel[2] += h * dz / T
        acc[2] += h * ddz / T ** 2
        return pos, vel, acc
