"""Simple-model dynamics (thesis ch. 3): the LIPM family as state-space models, and the CMP capture margin.

Environment layer: the pure-numpy envs integrate these; the controllers import them from here.
"""

from humanoid_push_envs.dynamics.lipm import (
                                              StateSpace,
                                              flywheel_limit_clip,
                                              lipm,
                                              lipm_flywheel,
                                              lipm_force,
                                              with_external_acceleration,
)
from humanoid_push_envs.dynamics.margins import MARGIN_FORMS, cmp_margin, t_max

__all__ = ["MARGIN_FORMS", "StateSpace", "cmp_margin", "flywheel_limit_clip", "lipm", "lipm_flywheel", "lipm_force",
           "t_max", "with_external_acceleration"]
