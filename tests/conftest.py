"""Shared fixtures and helpers."""

from __future__ import annotations

import contextlib
import os
import warnings

# Offscreen rendering on a CPU machine goes through Mesa's EGL; set before mujoco is imported.
os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np
import pytest

import humanoid_push_envs  # noqa: F401  (registers the ids)
from humanoid_push_envs.registration import ENV_IDS

#: Environment-checker warnings that are accepted (README, "Environment checks"); every other warning fails.
#: Sensor readings have no physical bound, so the observation Box is unbounded, as in Gymnasium's own
#: MuJoCo envs (Humanoid-v5 draws the same two warnings).
CHECKER_WARNING_WHITELIST = (
    r".*A Box observation space minimum value is -infinity.*",
    r".*A Box observation space maximum value is infinity.*",
)

MUJOCO_IDS = ["HumanoidPush/Stand-v0", "HumanoidPush/Walk-v0"]
SIMPLE_IDS = ["HumanoidPush/LIPM-v0", "HumanoidPush/LIPMFlywheel-v0", "HumanoidPush/LIPMStep-v0"]
assert sorted(MUJOCO_IDS + SIMPLE_IDS) == sorted(ENV_IDS), "a registered id is missing from the test lists"


@pytest.fixture(params=MUJOCO_IDS)
def mujoco_id(request) -> str:
    return request.param


@pytest.fixture(params=MUJOCO_IDS + SIMPLE_IDS)
def env_id(request) -> str:
    """Every registered id."""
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


@contextlib.contextmanager
def strict_warnings():
    """Turn every warning into an error except the documented checker whitelist."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for pattern in CHECKER_WARNING_WHITELIST:
            warnings.filterwarnings("ignore", message=pattern)
        yield


@pytest.fixture(scope="module")
def thesis72_standing():
    """(env.unwrapped, RobotDynamics) of thesis72 standing at its reset state (seed 0)."""
    import gymnasium as gym

    from hpe_baselines.wbc.dynamics import RobotDynamics

    env = gym.make("HumanoidPush/Stand-v0", model="thesis72")
    env.reset(seed=0)
    u = env.unwrapped
    yield u, RobotDynamics(u.desc).update_mujoco(u.data.qpos, u.data.qvel)
    env.close()
