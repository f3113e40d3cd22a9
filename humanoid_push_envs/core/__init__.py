"""The neutral core: errors and validators, physical constants, the capture point, the policy protocol.

It imports nothing from the rest of the project; every other layer may import it (see ``.importlinter``).
"""

from humanoid_push_envs.core.capture import capture_point, lipm_omega
from humanoid_push_envs.core.constants import GRAVITY, MIN_COM_HEIGHT
from humanoid_push_envs.core.errors import (
                                            ActionError,
                                            ConfigError,
                                            HumanoidPushError,
                                            NumericalError,
                                            PhysicsDivergedError,
                                            PolicyError,
                                            ResetNeededError,
                                            check_choice,
                                            check_range,
                                            config_from_value,
                                            merge_weights,
)
from humanoid_push_envs.core.policy import CallablePolicy, Policy, PolicyFactory, as_policy, reset_policy

__all__ = ["GRAVITY", "MIN_COM_HEIGHT", "ActionError", "CallablePolicy", "ConfigError", "HumanoidPushError",
           "NumericalError", "PhysicsDivergedError", "Policy", "PolicyError", "PolicyFactory", "ResetNeededError",
           "as_policy", "capture_point", "check_choice", "check_range", "config_from_value", "lipm_omega",
           "merge_weights", "reset_policy"]
