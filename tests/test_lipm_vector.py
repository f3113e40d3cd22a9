"""The batched LIPM env equals N single LIPM-v0 envs in a SyncVectorEnv."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from humanoid_push_envs.core.errors import ActionError
from humanoid_push_envs.envs import LIPMVectorEnv

KW = dict(action_mode="target", reset_noise_scale=0.01,
          push={"impulse_range": (5.0, 30.0), "first_time": 0.05, "interval_range": (0.2, 0.4), "duration": 0.05,
                "shape": "half_sine"})


@pytest.mark.parametrize("mode", ["target", "rate"])
def test_batched_equals_sync_vector_of_single_envs(mode):
    n = 5
    kw = {**KW, "action_mode": mode}
    batched = LIPMVectorEnv(num_envs=n, episode_length_s=0.6, **kw)
    sync = gym.vector.SyncVectorEnv([lambda: gym.make("HumanoidPush/LIPM-v0", episode_length_s=0.6, **kw)
                                     for _ in range(n)])
    o1, _ = batched.reset(seed=7)
    o2, _ = sync.reset(seed=7)
    np.testing.assert_allclose(o1, o2, atol=1e-6)
    rng = np.random.default_rng(0)
    ends = 0
    for _ in range(300):  # several falls, truncations and autoresets
        a = rng.uniform(-1, 1, (n, 2)).astype(np.float32) * 0.3
        s1, s2 = batched.step(a), sync.step(a)
        np.testing.assert_allclose(s1[0], s2[0], atol=1e-5)
        np.testing.assert_allclose(s1[1], s2[1], atol=1e-6)
        np.testing.assert_array_equal(s1[2], s2[2])
        np.testing.assert_array_equal(s1[3], s2[3])
        ends += int(s1[2].sum() + s1[3].sum())
    assert ends > 5
    sync.close()


def test_batched_validation():
    env = LIPMVectorEnv(num_envs=3)
    env.reset(seed=0)
    with pytest.raises(ActionError, match="shape"):
        env.step(np.zeros((2, 2)))
    with pytest.raises(ActionError, match="NaN"):
        env.step(np.full((3, 2), np.nan))
