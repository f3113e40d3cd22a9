"""Simple-model controllers and analyses of thesis ch. 3: stability regions, flywheel controllers, stepping.

The models themselves (LIPM, LIPM + force, LIPM + flywheel) are the environment layer's
(:mod:`humanoid_push_envs.dynamics`), and their parameters come from the robot description
(:func:`humanoid_push_envs.models.simple_params`).
"""

from hpe_baselines.simple_models.regions import cmp_stable, cop_stable, push_limits
from hpe_baselines.simple_models.stepping import capture_step, hofmann_step

__all__ = ["capture_step", "cmp_stable", "cop_stable", "hofmann_step", "push_limits"]
