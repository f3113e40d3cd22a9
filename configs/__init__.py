"""The shipped YAML configurations, installed as ``humanoid_push_envs.configs`` (package data).

Folders: ``eval/`` (evaluation scenarios, ``hpe-eval --config``), ``controllers/`` (``hpe-wbc stand --config``),
``envs/`` (env keywords), ``agents/`` (``hpe-agents train``). Name one by its stem, e.g. ``ppo_lipm``, wherever a
config path is accepted (:func:`humanoid_push_envs.core.config_files.find_config`).
"""
