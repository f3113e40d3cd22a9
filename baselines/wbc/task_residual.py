"""A task-space residual: an offset added to the desired centroidal motion the force controller is asked for.

Every DBFC policy of the project (the standing ankle and hip strategies, PR-MPC + DBFC stepping, the walker) ends
in one request to the force layer: a desired COM acceleration C̈_des and a desired rate of centroidal angular
momentum Ḣ_des, from which the contact QP (5.3-5.12) or the weighted ID (7.10-7.12) computes contact forces and
joint torques. :class:`TaskResidual` is an external input added to that request,

    C̈_des,xy += (a_x, a_y)        (m/s², world frame)
    Ḣ_des    += (h_x, h_y, h_z)   (N·m, world axes, about the COM)

so that a learned residual acts through the controller's contact constraints (friction cone, COP inside the
feet, torque limits) instead of beside them: a residual Ḣ with a residual C̈ outside the support is the hip
strategy (a CMP outside the feet, 3.3), which a joint-torque residual has to discover joint by joint. It is set
by the caller (``hpe_agents.residual``: ``space="task"``), held until set again, and left alone by the policy's
``reset`` (its owner clears it). All zeros is the policy without it, bit for bit (the offset is skipped).
"""

from __future__ import annotations

import numpy as np

from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.symmetry import PSEUDOVECTOR_SIGNS, VECTOR_SIGNS

#: The components, in order, with their units.
NAMES = ("com_acc_x", "com_acc_y", "hdot_x", "hdot_y", "hdot_z")
UNITS = ("m/s²", "m/s²", "N·m", "N·m", "N·m")
#: A full-scale residual (per unit of a ±1 action): 2 m/s² moves the COP of the LIPM by 2 / ω² ≈ 0.18 m at a
#: 0.9 m COM height (beyond a foot's half length); 40 N·m is Table 4.1's flywheel torque limit τ_max, 10 N·m of yaw
#: about what the feet's torsional friction carries.
DEFAULT_SCALE = (2.0, 2.0, 40.0, 40.0, 10.0)
#: The left-right mirror of a residual (:mod:`humanoid_push_envs.symmetry`): C̈_xy is a vector, Ḣ a pseudovector.
MIRROR_SIGNS = VECTOR_SIGNS[:2] + PSEUDOVECTOR_SIGNS
#: The largest offset accepted per component (SI): far beyond anything a standing robot can realize.
LIMITS = (50.0, 50.0, 2000.0, 2000.0, 2000.0)


class TaskResidual:
    """The offset (5,) in SI units; :meth:`set` checks it, :meth:`apply` adds it."""

    size = len(NAMES)

    def __init__(self) -> None:
        self.value = np.zeros(self.size)
        self.active = False

    def set(self, value) -> None:
        """Hold ``value`` ((5,) = (C̈_x, C̈_y m/s², Ḣ_x, Ḣ_y, Ḣ_z N·m)) until the next call."""
        v = np.asarray(value, dtype=float)
        if v.shape != (self.size,):
            raise ConfigError(f"task residual must have shape ({self.size},) = {NAMES}, got shape {v.shape}")
        for name, unit, lim, x in zip(NAMES, UNITS, LIMITS, v):
            if not np.isfinite(x) or abs(x) > lim:
                raise ConfigError(f"task residual {name}={float(x)!r} must be finite and within ±{lim} {unit}")
        self.value = v.copy()
        self.active = bool(np.any(v))

    def clear(self) -> None:
        self.value[:] = 0.0
        self.active = False

    def apply(self, acc: np.ndarray, hdot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(C̈_des (3,), Ḣ_des (3,)) with the offset added (new arrays); the inputs themselves when it is zero."""
        if not self.active:
            return acc, hdot
        v = self.value
        return acc + np.array([v[0], v[1], 0.0]), hdot + v[2:]
