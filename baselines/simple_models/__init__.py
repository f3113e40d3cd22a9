"""Simple balance models of thesis ch. 3: LIPM, LIPM + force, LIPM + flywheel, stability regions, stepping."""

from baselines.simple_models.lipm import StateSpace, lipm, lipm_flywheel, lipm_force
from baselines.simple_models.params import PRESETS, THESIS72, SimpleModelParams, resolve
from baselines.simple_models.regions import (capture_point, cmp_margin, cmp_stable, cop_stable, push_limits,
                                             t_max)
from baselines.simple_models.stepping import capture_step, hofmann_step

__all__ = ["PRESETS", "THESIS72", "SimpleModelParams", "StateSpace", "capture_point", "capture_step", "cmp_margin",
           "cmp_stable", "cop_stable", "hofmann_step", "lipm", "lipm_flywheel", "lipm_force", "push_limits",
           "resolve", "t_max"]
