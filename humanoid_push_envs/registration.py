"""Environment ids, registered with Gymnasium when :mod:`humanoid_push_envs` is imported.

Versioned ids: a change that alters an env's dynamics, observation or reward gets a new version and
the old one stays registered. Packages built on top (the project's ``agents`` with ``Residual-v0``, or a third
party's) add ids through the entry-point group :data:`ENV_PLUGIN_GROUP`: each entry point names a function
that registers its ids; it is called here, so this module never imports those packages.
"""

from __future__ import annotations

import warnings
from importlib.metadata import entry_points

import gymnasium as gym

#: id -> entry point. Episode length is a keyword (``episode_length_s``) turned into ``TimeLimit`` steps.
ENV_IDS: dict[str, str] = {
    "HumanoidPush/Stand-v0": "humanoid_push_envs.envs:make_stand",
    "HumanoidPush/Walk-v0": "humanoid_push_envs.envs:make_walk",
    "HumanoidPush/LIPM-v0": "humanoid_push_envs.envs:make_lipm",
    "HumanoidPush/LIPMFlywheel-v0": "humanoid_push_envs.envs:make_lipm_flywheel",
    "HumanoidPush/LIPMStep-v0": "humanoid_push_envs.envs:make_lipm_step",
}

#: Entry-point group of the functions that register further ids.
ENV_PLUGIN_GROUP = "humanoid_push_envs.envs"


def register_envs() -> None:
    """Register every id in :data:`ENV_IDS`, then call the registered plugins (idempotent).

    A plugin that fails to load is reported as a ``RuntimeWarning`` naming it; the built-in ids stay usable.
    """
    for env_id, entry_point in ENV_IDS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=entry_point, disable_env_checker=False)
    for ep in entry_points(group=ENV_PLUGIN_GROUP):
        try:
            ep.load()()
        except Exception as e:  # a broken third-party plugin must not break the built-in envs
            warnings.warn(f"env plugin {ep.name!r} ({ep.value}) failed to register: {type(e).__name__}: {e}",
                          RuntimeWarning, stacklevel=2)
