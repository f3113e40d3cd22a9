"""Environment ids, registered with Gymnasium when :mod:`humanoid_push_envs` is imported.

Versioned ids: a change that alters an env's dynamics, observation or reward gets a new version and
the old one stays registered.
"""

from __future__ import annotations

import gymnasium as gym

#: id -> entry point. Episode length is a keyword (``episode_length_s``) turned into ``TimeLimit`` steps.
ENV_IDS: dict[str, str] = {
    "HumanoidPush/Stand-v0": "humanoid_push_envs.envs:make_stand",
    "HumanoidPush/Walk-v0": "humanoid_push_envs.envs:make_walk",
    "HumanoidPush/LIPM-v0": "humanoid_push_envs.envs:make_lipm",
    "HumanoidPush/LIPMFlywheel-v0": "humanoid_push_envs.envs:make_lipm_flywheel",
    "HumanoidPush/LIPMStep-v0": "humanoid_push_envs.envs:make_lipm_step",
}

#: Wrapper ids (not tested as plain envs: they take another id, see agents.residual).
WRAPPER_IDS: dict[str, str] = {
    "HumanoidPush/Residual-v0": "agents.residual:make_residual_env",
}


def register_envs() -> None:
    """Register every id in :data:`ENV_IDS` (idempotent)."""
    for env_id, entry_point in {**ENV_IDS, **WRAPPER_IDS}.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=entry_point, disable_env_checker=False)
