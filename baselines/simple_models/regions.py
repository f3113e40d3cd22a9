"""Analytic stability regions of standing balance (thesis 3.3) and the push limits they imply.

ξ = x + ẋ/ω is the capture point. COP balancing (ankle strategy) recovers iff δ⁻ < ξ < δ⁺ (Eq. 3.15).
CMP balancing (hip strategy, bang-bang flywheel of Eqs. 3.19-3.26) widens this by a margin M past each edge
(:func:`humanoid_push_envs.dynamics.cmp_margin`, with the correction to Eq. (3.26) documented there).

A push of impulse J on a robot at rest gives Δv = J/m; the largest recoverable one from x = 0 is
Δv = edge · ω for the support edge in the push direction.
"""

from __future__ import annotations

import math

import numpy as np

from humanoid_push_envs.core.capture import capture_point
from humanoid_push_envs.dynamics.margins import cmp_margin, t_max
from humanoid_push_envs.models.simple import SimpleModelParams


def cop_stable(p: SimpleModelParams, x, xd) -> np.ndarray:
    """COP-balancing region, Eq. (3.15): δ⁻ < x + ẋ/ω < δ⁺ (sagittal)."""
    xi = capture_point(x, xd, p.omega)
    return (p.foot_back < xi) & (xi < p.foot_front)


def cmp_stable(p: SimpleModelParams, x, xd, form: str = "corrected") -> np.ndarray:
    """CMP-balancing (bang-bang flywheel) region, Eq. (3.26) (corrected margin by default)."""
    xi = capture_point(x, xd, p.omega)
    m = cmp_margin(p, form)
    return (p.foot_back - m < xi) & (xi < p.foot_front + m)


def bang_bang_half_period(p: SimpleModelParams, xi0: float, target: float) -> float:
    """Smallest T ≤ T_max of the bang-bang profile (3.19) that brings ξ(2T) to ``target`` (Eqs. 3.24-3.25).

    With the COP held at the edge δ on the side of the fall and a = τ_max/(m g), the capture point after
    the profile is ξ(2T) − δ = (ξ0 − δ − a) z² + 2 a z − a with z = e^{ωT}. Returns T_max when the target
    cannot be reached, 0 when no flywheel action is needed.
    """
    sign = 1.0 if xi0 >= 0 else -1.0
    delta = p.foot_front if sign > 0 else p.foot_back
    a = p.tau_max / (p.mass * p.gravity)
    e0 = sign * (xi0 - delta)  # distance beyond the edge, > 0 when falling out of COP balancing
    et = sign * (target - delta)
    if e0 <= et or a == 0:
        return 0.0
    # (e0 - a) z^2 + 2 a z - a - et = 0, root in [1, z_max]
    qa, qb, qc = e0 - a, 2 * a, -a - et
    if abs(qa) < 1e-15:
        z = -qc / qb
    else:
        disc = qb * qb - 4 * qa * qc
        if disc < 0:
            return t_max(p)
        roots = [(-qb + s * math.sqrt(disc)) / (2 * qa) for s in (1.0, -1.0)]
        good = [r for r in roots if 1.0 - 1e-12 <= r]
        if not good:
            return t_max(p)
        z = min(good)
    return min(t_max(p), math.log(max(z, 1.0)) / p.omega)


def ankle_limit_pulse(p: SimpleModelParams, duration: float, edge: float | None = None) -> float:
    """Largest rectangular push (N·s) of ``duration`` D from rest that COP balancing recovers.

    With the COP at the edge δ from the push start and the push acceleration a = J/(m D), the capture point
    obeys ξ̇ = ω(ξ − δ) + a/ω, so ξ(D) = (δ − a/ω²)(1 − e^{ωD}); requiring ξ(D) ≤ δ gives
    J ≤ m ω² δ D e^{ωD} / (e^{ωD} − 1), which tends to the impulsive bound m ω δ (Eq. 3.15) as D → 0.
    """
    delta = p.foot_front if edge is None else edge
    w = p.omega
    if duration <= 0:
        return p.mass * w * delta
    z = math.exp(w * duration)
    return p.mass * w * w * delta * duration * z / (z - 1.0)


def push_limits(p: SimpleModelParams) -> dict[str, dict[str, float]]:
    """Largest recoverable push from rest (x = ẋ = 0) per standing strategy, as Δv (m/s) and J (N·s).

    Directions: forward (toe edge), backward (heel edge), lateral (outer edge of the double support).
    """
    w = p.omega
    lateral = p.stance_width / 2 + p.foot_width / 2
    out = {}
    for name, extra in (("ankle", 0.0), ("hip", cmp_margin(p)), ("hip_eq326_as_printed", cmp_margin(p, "thesis"))):
        for direction, edge in (("forward", p.foot_front), ("backward", -p.foot_back), ("lateral", lateral)):
            dv = (edge + extra) * w
            out[f"{name}_{direction}"] = {"delta_v": dv, "impulse": dv * p.mass}
    return out
