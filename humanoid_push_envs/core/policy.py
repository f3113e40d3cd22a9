"""The one policy protocol of the project: what the evaluation, residual RL and the agents call.

A policy has the stable-baselines3 ``predict`` signature and may have ``reset()`` (called at every episode
start); a policy class may offer ``from_env(env)`` to build itself for an env. Plain callables
``observation -> action`` are accepted everywhere through :func:`as_policy`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class Policy(Protocol):
    """SB3-style policy: ``predict(observation, state, episode_start, deterministic) -> (action, state)``."""

    def predict(self, observation: np.ndarray, state: Any = None, episode_start: np.ndarray | None = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]: ...


#: ``factory(env) -> policy``: how the evaluation builds a fresh policy for each trial's env.
PolicyFactory = Callable[[Any], Policy]


class CallablePolicy:
    """A plain ``observation -> action`` callable seen through the :class:`Policy` protocol."""

    def __init__(self, fn: Callable[[np.ndarray], Any]):
        self.fn = fn

    def predict(self, observation: np.ndarray, state: Any = None, episode_start: np.ndarray | None = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        return self.fn(observation), state

    def reset(self) -> None:
        reset = getattr(self.fn, "reset", None)
        if callable(reset):
            reset()

    def __repr__(self) -> str:
        return f"CallablePolicy({self.fn!r})"


def as_policy(obj: Any) -> Policy:
    """``obj`` itself if it has ``predict``, a :class:`CallablePolicy` if it is a plain callable."""
    if callable(getattr(obj, "predict", None)):
        return obj
    if callable(obj):
        return CallablePolicy(obj)
    raise TypeError(f"{obj!r} is neither a policy with predict(...) nor a callable observation -> action")


def reset_policy(policy: Any) -> None:
    """Call ``policy.reset()`` when the policy has one (episode start)."""
    reset = getattr(policy, "reset", None)
    if callable(reset):
        reset()
