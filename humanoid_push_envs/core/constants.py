"""Physical constants of the project (SI units). One fact, one place: every model and controller reads these
through the robot description (``HumanoidDescription.gravity``, ``SimpleModelParams.gravity``) or from here."""

from __future__ import annotations

#: Standard gravity g (m/s²). The generated MuJoCo model's ``opt.gravity`` is (0, 0, -GRAVITY), Pinocchio's
#: model built from that MJCF has the same, and the simple models default to it.
GRAVITY = 9.81

#: Lowest COM height (m) used for the LIPM frequency ω = √(g / z) of a measured state. Below it (a robot lying
#: on the floor) the capture point is meaningless anyway; the clamp only keeps ω finite.
MIN_COM_HEIGHT = 0.05

#: The envs' ``info_level`` choices: ``"full"`` (the privileged truth in ``info``, the default) and ``"lean"`` (only
#: ``time``, ``physics_diverged``, ``action_clipped`` and, when they happen, ``termination`` and ``push_finished``).
INFO_LEVELS = ("full", "lean")
