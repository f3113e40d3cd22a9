"""MuJoCo push environments and the factories that ``gym.make`` calls."""

from __future__ import annotations

from gymnasium.wrappers import TimeLimit

from humanoid_push_envs.core.errors import check_range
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


def make_stand(episode_length_s: float = 10.0, **kwargs) -> TimeLimit:
    """``HumanoidPush/Stand-v0``: :class:`StandEnv` with an episode of ``episode_length_s`` seconds (default 10)."""
    return _time_limited(StandEnv(**kwargs), episode_length_s)


def make_walk(episode_length_s: float = 20.0, **kwargs) -> TimeLimit:
    """``HumanoidPush/Walk-v0``: :class:`WalkEnv` with an episode of ``episode_length_s`` seconds (default 20)."""
    return _time_limited(WalkEnv(**kwargs), episode_length_s)


def _simple(cls, default_length: float):
    def make(episode_length_s: float = default_length, **kwargs) -> TimeLimit:
        return _time_limited(cls(**kwargs), episode_length_s)

    make.__doc__ = f"{cls.__name__} with an episode of ``episode_length_s`` seconds (default {default_length:g})."
    return make


make_lipm = _simple(LIPMEnv, 5.0)
make_lipm_flywheel = _simple(LIPMFlywheelEnv, 5.0)
make_lipm_step = _simple(LIPMStepEnv, 5.0)

__all__ = ["HumanoidPushEnv", "LIPMEnv", "LIPMFlywheelEnv", "LIPMStepEnv", "LIPMVectorEnv", "StandEnv", "WalkEnv",
           "make_lipm", "make_lipm_flywheel", "make_lipm_step", "make_stand", "make_walk"]
