"""The instantaneous capture point, thesis Eq. (3.13)/(3.15): the one implementation the project uses."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from humanoid_push_envs.core.constants import GRAVITY, MIN_COM_HEIGHT


def lipm_omega(com_height: float, gravity: float = GRAVITY) -> float:
    """LIPM natural frequency ω = √(g / z) (1/s), with z (m) clamped below at :data:`MIN_COM_HEIGHT`."""
    return math.sqrt(gravity / max(float(com_height), MIN_COM_HEIGHT))


def capture_point(com: Any, com_vel: Any, omega: Any = None, gravity: float = GRAVITY) -> Any:
    """ξ = x + ẋ/ω (m), Eq. (3.13).

    Two uses, one formula:

    * ``omega`` given (1/s, a model with a fixed COM height): elementwise on whatever is passed — floats or
      arrays of one axis, or (..., 2) horizontal vectors; the result has their shape.
    * ``omega=None``: ``com`` and ``com_vel`` are 3-D (..., 3) world-frame states, ω = √(g / z) from the COM
      height z (clamped at :data:`MIN_COM_HEIGHT`), and the result is the horizontal (..., 2) ξ.
    """
    if omega is not None:
        if type(com) is float and type(com_vel) is float:  # the scalar hot path (envs, per axis)
            return com + com_vel / omega
        return np.asarray(com, dtype=float) + np.asarray(com_vel, dtype=float) / omega
    com, com_vel = np.asarray(com, dtype=float), np.asarray(com_vel, dtype=float)
    if com.shape[-1] != 3 or com_vel.shape[-1] != 3:
        raise ValueError(f"capture_point without omega needs 3-D COM states, got shapes {com.shape}, {com_vel.shape}")
    w = np.sqrt(gravity / np.maximum(com[..., 2:3], MIN_COM_HEIGHT))
    return com[..., :2] + com_vel[..., :2] / w
