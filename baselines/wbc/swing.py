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

import copy
from dataclasses import dataclass, field

import numpy as np

from humanoid_push_envs.core.errors import check_choice, check_range


def _smoothstep(s: float) -> tuple[float, float, float]:
    """10s³ − 15s⁴ + 6s⁵ and its first two derivatives in s."""
    return (10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5, 30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4,
            60 * s - 180 * s ** 2 + 120 * s ** 3)


#: 10x³ − 15x⁴ + 6x⁵ by power (x³, x⁴, x⁵): a retarget's blend in the time to touchdown (see ``retarget``)
_SMOOTH = np.array([10.0, -15.0, 6.0])
_POWERS = np.array([3, 4, 5])
#: a retarget this close to touchdown (fraction of the swing) or later changes nothing: its blend would need an
#: unbounded acceleration, and the summed polynomial's derivatives lose all precision as r_i -> 0
_LATE = 1e-6


def landing_height(sole_z: np.ndarray, contact: tuple[bool, bool], stance: int) -> float:
    """The sole height (m, world) a swing foot lands at, from the feet's sole heights ``sole_z`` (m, world; 0 left,
    1 right) and their F/T contact flags: the stance foot's when it is in contact, else the swing foot's own (it
    stood on the ground until lift-off), else the lower sole's. A stance foot tipped up on an edge at lift-off sits
    centimetres above the ground, and a target at its height left the swing foot hovering there: touchdown came
    late by the time it took to descend at the stepping policy's ``landing_speed``."""
    if contact[stance]:
        return float(sole_z[stance])
    if contact[1 - stance]:
        return float(sole_z[1 - stance])
    return float(np.min(sole_z))


@dataclass(frozen=True)
class SwingTrajectory:
    start: np.ndarray
    end: np.ndarray
    t0: float
    duration: float
    clearance: float = 0.05
    kind: str = "quintic"
    _blend: tuple = ()  # (t_i, Δend_i) of each retarget (those within _LATE of touchdown or after are inert)
    # the blends summed: Σ Δend_i of all retargets (3,), of those before touchdown (3,) and, per power
    # k = 3, 4, 5 of the normalized time to touchdown r = (t_end − t)/T, Σ_i Δend_i · a_k / r_i^k (3 × 3; rows k)
    _blend_sum: np.ndarray = field(default_factory=lambda: np.zeros(3))
    _blend_active: np.ndarray = field(default_factory=lambda: np.zeros(3))
    _blend_coef: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))

    def __post_init__(self) -> None:
        object.__setattr__(self, "start", np.asarray(self.start, dtype=float).reshape(3))
        object.__setattr__(self, "end", np.asarray(self.end, dtype=float).reshape(3))
        check_range("duration", self.duration, 0.0, 10.0, lo_open=True)
        check_range("clearance", self.clearance, 0.0, 1.0)
        check_choice("kind", self.kind, ("quintic", "minimum_jerk"))

    def retarget(self, t: float, end: np.ndarray) -> SwingTrajectory:
        """The same swing (start, timing, lift profile) landing on a new ``end``, continuous at t: the
        horizontal offset to the new end is blended in with 10u³ − 15u⁴ + 6u⁵ over the rest of the swing
        (u from 0 at t to 1 at touchdown), so position, velocity and acceleration change smoothly.

        A walker re-targets on every tick, so the blends are also kept summed: with r = (t_end − t)/T and
        r_i the same at retarget i, u_i = 1 − r/r_i and, by the symmetry g(1 − x) = 1 − g(x) of the
        smoothstep g, Σ_i g(u_i) Δ_i = Σ_i Δ_i − Σ_k r^k Σ_i Δ_i a_k / r_i^k (k = 3, 4, 5; a = 10, −15, 6):
        one polynomial in r, evaluated in O(1) from the last retarget on. A retarget within ``_LATE`` of the
        swing's duration before touchdown, or after it, changes nothing but ``end``."""
        end = np.asarray(end, float).reshape(3)
        delta = end - self.end
        rb = (self.t0 + self.duration - float(t)) / self.duration
        late = rb <= _LATE
        new = copy.copy(self)  # the same validated swing with new blend fields (a per-tick call: no re-validation)
        for name, value in (("end", end), ("_blend", (*self._blend, (float(t), delta))),
                            ("_blend_sum", self._blend_sum + delta),
                            ("_blend_active", self._blend_active + (0.0 if late else delta)),
                            ("_blend_coef", self._blend_coef if late else
                             self._blend_coef + (_SMOOTH / rb ** _POWERS)[:, None] * delta)):
            object.__setattr__(new, name, value)
        return new

    def _blends(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Σ of the retargets' blends at t: position, velocity, acceleration offsets (m, m/s, m/s²)."""
        T, t_end = self.duration, self.t0 + self.duration
        if not self._blend or t >= self._blend[-1][0]:  # every blend active: the summed polynomial in r
            r = max((t_end - t) / T, 0.0)
            c = self._blend_coef
            pos = self._blend_active - (r ** 3 * c[0] + r ** 4 * c[1] + r ** 5 * c[2])
            vel = (3 * r ** 2 * c[0] + 4 * r ** 3 * c[1] + 5 * r ** 4 * c[2]) / T
            acc = -(6 * r * c[0] + 12 * r ** 2 * c[1] + 20 * r ** 3 * c[2]) / T ** 2
            return pos, vel, acc
        pos, vel, acc = np.zeros(3), np.zeros(3), np.zeros(3)
        for tb, delta in self._blend:  # before the last retarget (a look back): each blend on its own
            if t >= tb and t_end - tb > _LATE * T:
                u = min((t - tb) / (t_end - tb), 1.0)
                g, dg, ddg = _smoothstep(u)
                pos += g * delta
                vel += dg * delta / (t_end - tb)
                acc += ddg * delta / (t_end - tb) ** 2
        return pos, vel, acc

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position (m), velocity (m/s), acceleration (m/s²) of the sole centre at time t."""
        T = self.duration
        s = min(max(float((t - self.t0) / T), 0.0), 1.0)
        f, df, ddf = _smoothstep(s)
        d = self.end - self.start - self._blend_sum
        bp, bv, ba = self._blends(t)
        pos, vel, acc = self.start + f * d + bp, df * d / T + bv, ddf * d / T ** 2 + ba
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
