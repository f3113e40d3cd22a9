"""The dm_env view of the envs (``dm`` extra)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

dm_env = pytest.importorskip("dm_env")
from dm_env import test_utils  # noqa: E402

from humanoid_push_envs.dm_env_adapter import DmEnvAdapter  # noqa: E402


class DmEnvContract(test_utils.EnvironmentTestMixin):
    """dm_env's own conformance tests (spec agreement, step types, reset semantics)."""

    def make_object_under_test(self):
        return DmEnvAdapter(gym.make("HumanoidPush/Stand-v0", episode_length_s=0.05, action_mode="pd"), seed=0)

    def make_action_sequence(self):
        rng = np.random.default_rng(0)
        for _ in range(60):
            yield rng.uniform(-0.1, 0.1, 21).astype(np.float32)


import unittest  # noqa: E402


class TestDmEnvContract(DmEnvContract, unittest.TestCase):
    pass


def test_observation_dict_matches_gym_observation():
    g = gym.make("HumanoidPush/Stand-v0")
    ref_obs, _ = gym.make("HumanoidPush/Stand-v0").reset(seed=3)
    ts = DmEnvAdapter(g, seed=3).reset()
    assert ts.first()
    assert list(ts.observation) == list(g.unwrapped.obs_layout.names)
    np.testing.assert_array_equal(np.concatenate(list(ts.observation.values())), ref_obs)


def test_fall_is_termination_with_zero_discount_and_timeout_is_truncation():
    env = DmEnvAdapter(gym.make("HumanoidPush/Stand-v0", action_mode="pd",
                                push={"first_time": 0.05, "impulse_range": (200.0, 200.0)}), seed=0)
    env.reset()
    ts = None
    for _ in range(2000):
        ts = env.step(np.zeros(21, np.float32))
        if ts.last():
            break
    assert ts.last() and ts.discount == 0.0 and env.last_info["termination"]
    short = DmEnvAdapter(gym.make("HumanoidPush/Stand-v0", action_mode="pd", episode_length_s=0.01,
                                  push={"enabled": False}), seed=0)
    short.reset()
    steps = [short.step(np.zeros(21, np.float32)) for _ in range(4)]
    assert steps[-1].last() and steps[-1].discount == 1.0
