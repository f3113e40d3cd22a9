"""The momentum-adjusted COM velocity (thesis 8.1's missing piece): what PR-MPC's point mass should start from.

A push high on the torso gives the body centroidal angular momentum L (N·m·s, about the COM) that the LIPM does
not see. Stopping the body's rotation with ground moments hands that momentum to the COM: with ground force m g at
the COP p and moment τ about the COM, m z ẍ = m g (x − p) − τ_y and L̇_y = τ_y, so

    d/dt (ẋ + L_y / (m z)) = ω² (x − p)    whatever τ is (and ẏ − L_x / (m z) likewise).

The stepping policy reads ẋ + κ L_y / (m z), ẏ − κ L_x / (m z) in place of the plain COM velocity for its trigger,
PR-MPC's start and the plan's tracking alike (``SteppingConfig.momentum_in_plan``; κ = ``momentum_gain``); the
force controller also damps L, Ḣ_des = −K_H L (``momentum_damping``; :mod:`hpe_baselines.stepping.tasks`).
"""

from __future__ import annotations

import numpy as np


def momentum_velocity(L: np.ndarray, mass: float, height: float, gain: float = 1.0) -> np.ndarray:
    """κ (L_y, −L_x) / (m z), m/s, world frame: what removing the centroidal angular momentum ``L`` (3,) N·m·s
    with ground moments adds to the COM velocity of a body of ``mass`` kg whose COM is ``height`` m above the
    soles (floored at 5 cm); κ = ``gain`` in [0, 1]."""
    return (gain / (mass * max(height, 0.05))) * np.array([L[1], -L[0]])
