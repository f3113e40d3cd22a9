"""Shared fixtures and helpers."""

from __future__ import annotations

import numpy as np
import pytest

import humanoid_push_envs  # noqa: F401  (registers the ids)
from humanoid_push_envs.registration import ENV_IDS

MUJOCO_IDS = [i for i, ep in ENV_IDS.items() if ep.startswith("humanoid_push_envs.envs:")]


@pytest.fixture(params=MUJOCO_IDS)
def mujoco_id(request) -> str:
    return request.param


def rollout(env, actions, seed):
    """Reset with ``seed`` and apply ``actions``; return stacked observations, rewards and push indices."""
    obs, _ = env.reset(seed=seed)
    out_obs, out_rew, pushes = [obs], [], []
    for a in actions:
        obs, r, term, trunc, info = env.step(a)
        out_obs.append(obs)
        out_rew.append(r)
        pushes.append((info["push"]["index"], info["push"]["target_impulse"], info["push"]["direction_deg"]))
        if term or trunc:
            obs, _ = env.reset()
    return np.array(out_obs), np.array(out_rew), pushes
