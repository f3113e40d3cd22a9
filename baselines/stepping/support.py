"""The feet as the stepping policy's decisions see them (world frame, m): the base of support the capture point is
tested against (the feet's bounding box, or the hull of two feet: the box cut by the angled edges of Eqs.
4.29-4.31) and the height of a sole's lowest corner (the kinematic check of an F/T touchdown)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from hpe_baselines.mpc.support import double_support_strip


def support_box(foot_pos: np.ndarray, feet: Sequence[int], half: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) corners (x, y) of the bounding box of the feet ``feet`` (indices into ``foot_pos``, sole centres
    n × 3), each foot a rectangle of half-sizes ``half`` (d_x, d_y) about its centre, axis-aligned."""
    if len(feet) == 1:
        return foot_pos[feet[0], :2] - half, foot_pos[feet[0], :2] + half
    a, b = foot_pos[feet[0], :2], foot_pos[feet[1], :2]
    return np.minimum(a, b) - half, np.maximum(a, b) + half


def support_violation(foot_pos: np.ndarray, xi: np.ndarray, feet: Sequence[int], half: np.ndarray,
                      region: str = "hull") -> float:
    """How far (m) ξ lies outside the base of support of ``feet`` (``region``: ``"box"`` or ``"hull"``),
    negative inside: the largest signed distance to its edges' lines (the box's, and for the hull of two feet the
    two angled edges of Eq. 4.29-4.31). Inside, and in sign outside, this is the exact distance to the boundary;
    outside a corner it is a lower bound."""
    lo, hi = support_box(foot_pos, feet, half)
    v = float(max((lo - xi).max(), (xi - hi).max()))
    if region == "hull" and len(feet) == 2:
        b = foot_pos[feet[1], :2]
        strip = double_support_strip(foot_pos[feet[0], :2], b, *half)
        if strip is not None:
            n, h = strip
            v = max(v, abs(float(n @ (xi - b))) - h)
    return v


def lowest_corner(sole: np.ndarray, rot: np.ndarray, half: np.ndarray) -> float:
    """World z (m) of the lowest corner of a sole centred at ``sole`` (3,) with rotation ``rot`` (3 × 3) and
    half-sizes ``half`` (d_x, d_y): z_c − |R₂₀| d_x − |R₂₁| d_y."""
    return float(sole[2] - abs(rot[2, 0]) * half[0] - abs(rot[2, 1]) * half[1])
