"""Policy references for the evaluation: ``"module:attribute"`` strings that every worker process resolves.

The attribute may be:

* a factory taking the env (its first parameter is named ``env``), returning a policy;
* a class with a ``from_env(env)`` classmethod;
* an object with an SB3-style ``predict(observation, state, episode_start, deterministic)``;
* a plain callable ``observation -> action``;

or the string is the path of a saved agent (a training run folder or its ``model.zip``).
"""

from __future__ import annotations

import importlib
import inspect

from humanoid_push_envs.core.errors import ConfigError


def resolve_attribute(spec: str):
    """Import ``module:attribute`` (attribute may be dotted); a clear error for a bad path."""
    if not isinstance(spec, str) or ":" not in spec:
        raise ConfigError(f"policy={spec!r} must look like 'module:attribute'")
    module_name, attr = spec.split(":", 1)
    try:
        obj = importlib.import_module(module_name)
    except ImportError as e:
        raise ConfigError(f"policy={spec!r}: cannot import module {module_name!r} ({e})") from None
    for part in attr.split("."):
        if not hasattr(obj, part):
            raise ConfigError(f"policy={spec!r}: module {module_name!r} has no attribute {attr!r}")
        obj = getattr(obj, part)
    return obj


def _is_env_factory(obj) -> bool:
    if not callable(obj) or inspect.isclass(obj):
        return False
    try:
        params = list(inspect.signature(obj).parameters)
    except (TypeError, ValueError):
        return False
    return bool(params) and params[0] == "env"


def policy_factory(obj):
    """Turn a resolved attribute (or a live object) into ``factory(env) -> policy``.

    A string that names an existing training run folder or saved ``.zip`` loads that stable-baselines3
    agent (``agents.policy.load_run``, the ``rl`` extra).
    """
    if isinstance(obj, str):
        from pathlib import Path

        if Path(obj).exists() and (Path(obj).is_dir() or obj.endswith(".zip")):
            from agents.policy import load_run

            return load_run(obj)
        obj = resolve_attribute(obj)
    if inspect.isclass(obj):
        if hasattr(obj, "from_env"):
            return obj.from_env
        raise ConfigError(f"policy class {obj.__name__} needs a from_env(env) classmethod")
    if hasattr(obj, "from_env") and not hasattr(obj, "predict"):
        return obj.from_env
    if _is_env_factory(obj):
        return obj
    if hasattr(obj, "predict") or callable(obj):
        return lambda env: obj
    raise ConfigError(f"policy {obj!r} is neither a factory, a policy with predict, nor a callable")
