"""humanoid-push-envs: Gymnasium environments of a force-controlled humanoid under random pushes.

Importing the package registers the ids in :data:`humanoid_push_envs.registration.ENV_IDS`::

    import gymnasium as gym
    env = gym.make("humanoid_push_envs:HumanoidPush/Stand-v0", model="thesis72")
"""

from humanoid_push_envs.core import errors as _errors
from humanoid_push_envs.registration import ENV_IDS, register_envs

__version__ = "0.1.0"

register_envs()

#: The error hierarchy at the top level (``humanoid_push_envs.ConfigError`` …); it lives in the core.
HumanoidPushError, ConfigError, ActionError = _errors.HumanoidPushError, _errors.ConfigError, _errors.ActionError
ResetNeededError, PhysicsDivergedError = _errors.ResetNeededError, _errors.PhysicsDivergedError
NumericalError, PolicyError = _errors.NumericalError, _errors.PolicyError

__all__ = ["ENV_IDS", "ActionError", "ConfigError", "HumanoidPushError", "NumericalError", "PhysicsDivergedError",
           "PolicyError", "ResetNeededError", "__version__", "register_envs"]
