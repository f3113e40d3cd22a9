"""Rollout assertions shared by the policy tests."""

from __future__ import annotations

import gymnasium as gym
import numpy as np


def pushed_stand_env(J: float, direction: float = 0.0, seconds: float = 4.0, **kw):
    """thesis72 Stand-v0 with one push of ``J`` N·s at ``direction`` degrees, at 1 s, for ``seconds`` s."""
    return gym.make("HumanoidPush/Stand-v0", model="thesis72", episode_length_s=seconds,
                    push={"impulse_range": (J, J), "direction_deg": direction, "first_time": 1.0, "max_pushes": 1},
                    **kw)


def run_episode(env, pol, seed=0, hook=None):
    """One episode from ``seed``: every action finite; returns (the policy's ``last`` per tick with the time, whether
    it terminated, the last info). ``hook(pol, info)`` runs after every step."""
    obs, _ = env.reset(seed=seed)
    log, term = [], False
    while True:
        a, _ = pol.predict(obs)
        assert np.all(np.isfinite(a))
        obs, _, term, trunc, info = env.step(a)
        log.append(dict(getattr(pol, "last", {}), time=info["time"]))
        if hook is not None:
            hook(pol, info)
        if term or trunc:
            return log, term, info


def assert_same_actions(envs, policies, seed: int, ticks: int) -> None:
    """Two policies on two copies of an env from the same seed: the same action on every tick (bitwise)."""
    obs = [env.reset(seed=seed)[0] for env in envs]
    for _ in range(ticks):
        actions = [p.predict(o)[0] for p, o in zip(policies, obs)]
        np.testing.assert_array_equal(actions[0], actions[1])
        obs = [env.step(a)[0] for env, a in zip(envs, actions)]
