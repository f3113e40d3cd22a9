"""Policy references for the evaluation: strings that every worker process resolves to ``factory(env) -> policy``.

A reference is either ``"module:attribute"``, where the attribute may be

* a factory taking the env (its first parameter is named ``env``), returning a policy;
* a class with a ``from_env(env)`` classmethod;
* an object with an SB3-style ``predict(observation, state, episode_start, deterministic)``;
* a plain callable ``observation -> action``;

or a string that a registered **policy source** claims, such as the path of a saved agent (a training run
folder or its ``model.zip``, claimed by the ``agents`` package). Sources plug in without this module knowing
them: a package declares a callable ``source(spec: str) -> factory | None`` in the entry-point group
:data:`POLICY_SOURCE_GROUP` (``[project.entry-points."humanoid_push_envs.policy_sources"]``), or calls
:func:`register_policy_source`. Whatever comes out is used through the policy protocol
(:mod:`humanoid_push_envs.core.policy`).
"""

from __future__ import annotations

import importlib
import inspect
from collections.abc import Callable
from importlib.metadata import entry_points
from pathlib import Path
from typing import Any

from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.core.policy import PolicyFactory, as_policy

#: Entry-point group of the policy sources.
POLICY_SOURCE_GROUP = "humanoid_push_envs.policy_sources"

PolicySource = Callable[[str], "PolicyFactory | None"]
_SOURCES: dict[str, PolicySource] = {}
_LOADED = False


def register_policy_source(name: str, source: PolicySource, *, overwrite: bool = False) -> None:
    """Add a policy source: ``source(spec)`` returns a factory for the strings it recognizes, else ``None``."""
    if name in _SOURCES and not overwrite:
        raise ConfigError(f"policy source {name!r} is already registered; pass overwrite=True to replace it")
    _SOURCES[name] = source


def policy_sources() -> dict[str, PolicySource]:
    """The registered sources, the entry-point ones loaded on first use."""
    global _LOADED
    if not _LOADED:
        _LOADED = True
        for ep in entry_points(group=POLICY_SOURCE_GROUP):
            _SOURCES.setdefault(ep.name, ep.load())
    return dict(_SOURCES)


def resolve_attribute(spec: str) -> Any:
    """Import ``module:attribute`` (attribute may be dotted); a clear error for a bad path."""
    if not isinstance(spec, str) or ":" not in spec:
        hint = f"; no file or folder {spec!r} exists either" if isinstance(spec, str) and not Path(spec).exists() \
            else ""
        raise ConfigError(f"policy={spec!r} must look like 'module:attribute' or name a saved agent{hint}")
    module_name, attr = spec.split(":", 1)
    try:
        obj: Any = importlib.import_module(module_name)
    except ImportError as e:
        raise ConfigError(f"policy={spec!r}: cannot import module {module_name!r} ({e})") from None
    for part in attr.split("."):
        if not hasattr(obj, part):
            raise ConfigError(f"policy={spec!r}: module {module_name!r} has no attribute {attr!r}")
        obj = getattr(obj, part)
    return obj


def _is_env_factory(obj: Any) -> bool:
    if not callable(obj) or inspect.isclass(obj):
        return False
    try:
        params = list(inspect.signature(obj).parameters)
    except (TypeError, ValueError):
        return False
    return bool(params) and params[0] == "env"


def policy_factory(obj: Any) -> PolicyFactory:
    """Turn a reference string (or a live object) into ``factory(env) -> policy``."""
    if isinstance(obj, str):
        for source in policy_sources().values():
            factory = source(obj)
            if factory is not None:
                return factory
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
        policy = as_policy(obj)
        return lambda env: policy
    raise ConfigError(f"policy {obj!r} is neither a factory, a policy with predict, nor a callable")
