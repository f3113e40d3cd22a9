"""Test-only: a residual agent run through training's wrapper and through the deployed policy, side by side."""

from __future__ import annotations

import numpy as np


def wrapper_and_deployed(env, policy, plain, agent, seed: int, agent_steps: int, period: int):
    """(the wrapper's applied actions, its last observation, the deployed policy's action at the last env step of
    each period, the plain env's last observation): ``env`` is the training wrapper, ``policy`` the deployed
    ``ResidualPolicy`` on ``plain``, both driven by ``agent`` from ``seed``."""
    obs, _ = env.reset(seed=seed)
    applied = []
    for _ in range(agent_steps):
        r, _ = agent.predict(obs)
        obs, *_, info = env.step(r)
        applied.append(info["applied_action"])  # the last env step's action of each period
    p_obs, _ = plain.reset(seed=seed)
    policy.reset()
    last = []
    for t in range(agent_steps * period):
        a, _ = policy.predict(p_obs, episode_start=np.array([t == 0]))
        p_obs, *_ = plain.step(a)
        if t % period == period - 1:
            last.append(a)
    return np.array(applied), obs, np.array(last, np.float64), p_obs
