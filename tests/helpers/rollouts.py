"""Rollout assertions shared by the policy tests."""

from __future__ import annotations

import numpy as np


def assert_same_actions(envs, policies, seed: int, ticks: int) -> None:
    """Two policies on two copies of an env from the same seed: the same action on every tick (bitwise)."""
    obs = [env.reset(seed=seed)[0] for env in envs]
    for _ in range(ticks):
        actions = [p.predict(o)[0] for p, o in zip(policies, obs)]
        np.testing.assert_array_equal(actions[0], actions[1])
        obs = [env.step(a)[0] for env, a in zip(envs, actions)]
