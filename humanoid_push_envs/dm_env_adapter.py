"""A ``dm_env.Environment`` view of any HumanoidPush env, for dm_control / Acme style agents.

Needs the ``dm`` extra (dm-control, which brings dm-env). Observations are dm_control-style ordered dicts
keyed by the env's observation groups (``joint_pos``, ``imu_gyro``, …); termination (a fall or divergence)
ends the episode with discount 0, truncation by the time limit with discount 1, as dm_env prescribes.

    from humanoid_push_envs.dm_env_adapter import DmEnvAdapter
    env = DmEnvAdapter(gym.make("HumanoidPush/Stand-v0"), seed=0)
    ts = env.reset()
    while not ts.last():
        ts = env.step(policy(ts.observation))
"""

from __future__ import annotations

import collections

import dm_env
import numpy as np
from dm_env import specs


class DmEnvAdapter(dm_env.Environment):
    """Adapt a Gymnasium HumanoidPush env (wrapped or not) to ``dm_env.Environment``.

    Args:
        env: the Gymnasium env (``gym.make`` result).
        seed: seed of the first reset; later resets continue the env's generator.
    """

    def __init__(self, env, seed: int | None = None):
        self._env = env
        # The outermost layout: a wrapper that extends the observation (Residual-v0's base action) says so.
        self._layout = env.get_wrapper_attr("obs_layout")
        if self._layout.size != env.observation_space.shape[0]:
            raise ValueError(f"obs_layout covers {self._layout.size} entries but the observation has "
                             f"{env.observation_space.shape[0]}: a wrapper changed it without saying how")
        self._seed = seed
        self._needs_reset = True
        self.last_info: dict = {}

    def _split(self, obs: np.ndarray) -> collections.OrderedDict:
        return collections.OrderedDict((n, obs[self._layout[n]].copy()) for n in self._layout.names)

    def reset(self) -> dm_env.TimeStep:
        obs, self.last_info = self._env.reset(seed=self._seed)
        self._seed = None
        self._needs_reset = False
        return dm_env.restart(self._split(obs))

    def step(self, action) -> dm_env.TimeStep:
        if self._needs_reset:
            return self.reset()
        obs, reward, terminated, truncated, self.last_info = self._env.step(np.asarray(action))
        o = self._split(obs)
        if terminated:
            self._needs_reset = True
            return dm_env.termination(reward, o)
        if truncated:
            self._needs_reset = True
            return dm_env.truncation(reward, o)
        return dm_env.transition(reward, o)

    def observation_spec(self) -> collections.OrderedDict:
        return collections.OrderedDict(
            (n, specs.Array(shape=(self._layout[n].stop - self._layout[n].start,), dtype=np.float32, name=n))
            for n in self._layout.names)

    def action_spec(self) -> specs.BoundedArray:
        space = self._env.action_space
        return specs.BoundedArray(shape=space.shape, dtype=np.float32, minimum=space.low, maximum=space.high,
                                  name="action")

    def close(self) -> None:
        self._env.close()
