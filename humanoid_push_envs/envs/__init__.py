"""MuJoCo push environments and the factories that ``gym.make`` calls."""

from __future__ import annotations

import inspect
from typing import Any

from gymnasium.wrappers import TimeLimit

from humanoid_push_envs.core.errors import check_keys, check_range
from humanoid_push_envs.envs.base import HumanoidPushEnv
from humanoid_push_envs.envs.lipm_envs import LIPMEnv, LIPMFlywheelEnv, LIPMStepEnv
from humanoid_push_envs.envs.lipm_vector import LIPMVectorEnv
from humanoid_push_envs.envs.stand import StandEnv
from humanoid_push_envs.envs.walk import WalkEnv


def _time_limited(env: HumanoidPushEnv, episode_length_s: float) -> TimeLimit:
    """Wrap in ``TimeLimit`` with ``round(episode_length_s / control_dt)`` steps, at least 1 (truncation, not
    termination): the nearest whole number of control steps, so 10 s at 0.0025 s is exactly 4000."""
    length = check_range("episode_length_s", episode_length_s, 0.0, 1e5, lo_open=True)
    steps = max(1, int(round(length / env.control_dt)))
    return TimeLimit(env, max_episode_steps=steps)


def keywords(cls: type) -> set[str]:
    """The keyword arguments ``cls(...)`` accepts, over its ``__init__`` chain (subclasses pass ``**kwargs`` up)."""
    names: set[str] = set()
    for klass in cls.__mro__:
        init = klass.__dict__.get("__init__")
        if init is None:
            continue
        params = inspect.signature(init).parameters.values()
        names |= {p.name for p in params if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY) and p.name != "self"}
        if not any(p.kind is p.VAR_KEYWORD for p in params):
            break
    return names


def _construct(cls: type, kwargs: dict[str, Any]) -> Any:
    """``cls(**kwargs)``; an unknown keyword is a :class:`ConfigError` listing the allowed ones."""
    check_keys(f"{cls.__name__} (gym.make keywords)", kwargs, keywords(cls) | {"episode_length_s"})
    return cls(**kwargs)


def make_stand(episode_length_s: float = 10.0, **kwargs) -> TimeLimit:
    """``HumanoidPush/Stand-v0``: :class:`StandEnv` with an episode of ``episode_length_s`` seconds (default 10)."""
    return _time_limited(_construct(StandEnv, kwargs), episode_length_s)


def make_walk(episode_length_s: float = 20.0, **kwargs) -> TimeLimit:
    """``HumanoidPush/Walk-v0``: :class:`WalkEnv` with an episode of ``episode_length_s`` seconds (default 20)."""
    return _time_limited(_construct(WalkEnv, kwargs), episode_length_s)


def _simple(cls, default_length: float):
    def make(episode_length_s: float = default_length, **kwargs) -> TimeLimit:
        return _time_limited(_construct(cls, kwargs), episode_length_s)

    make.__doc__ = f"{cls.__name__} with an episode of ``episode_length_s`` seconds (default {default_length:g})."
    return make


make_lipm = _simple(LIPMEnv, 5.0)
make_lipm_flywheel = _simple(LIPMFlywheelEnv, 5.0)
make_lipm_step = _simple(LIPMStepEnv, 5.0)

__all__ = ["HumanoidPushEnv", "LIPMEnv", "LIPMFlywheelEnv", "LIPMStepEnv", "LIPMVectorEnv", "StandEnv", "WalkEnv",
           "make_lipm", "make_lipm_flywheel", "make_lipm_step", "make_stand", "make_walk"]
