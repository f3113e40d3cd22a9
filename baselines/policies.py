"""Reference policies by name, as factories ``f(env) -> policy`` for the evaluation protocol.

    hpe-eval --policy hpe_baselines.policies:pd_hold ...
    hpe-eval --policy hpe_baselines.policies:zero_torque ...
"""

from __future__ import annotations

import numpy as np

from hpe_baselines.pd_hold import JointPDHoldPolicy


class ZeroPolicy:
    """Always the zero action: zero torque in ``"torque"`` mode (the floor of every comparison)."""

    def __init__(self, shape: tuple[int, ...]):
        self.shape = shape

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        obs = np.asarray(observation)
        shape = self.shape if obs.ndim == 1 else (obs.shape[0], *self.shape)
        return np.zeros(shape, np.float32), state


def zero_torque(env) -> ZeroPolicy:
    return ZeroPolicy(env.action_space.shape)


def pd_hold(env) -> JointPDHoldPolicy:
    return JointPDHoldPolicy.from_env(env)


def capture_point(env):
    """The analytic ankle-strategy controller of the LIPM envs (capture-point COP feedback)."""
    from hpe_baselines.simple_models.policies import CapturePointPolicy

    return CapturePointPolicy.from_env(env)


def pd_hold_hydraulic(env):
    """The joint-PD hold (torque mode) through the hydraulic action adapter."""
    from humanoid_push_envs.adapter import adapted

    return adapted(pd_hold)(env)
