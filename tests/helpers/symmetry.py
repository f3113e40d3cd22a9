"""Checks of a trained mirror-symmetric run (hpe_agents.symmetry): its statistics and its closed loop."""

from __future__ import annotations

import pickle
from pathlib import Path

import gymnasium as gym
import numpy as np


def assert_mirror_symmetric_run(run: Path, ticks: int = 300, atol: float = 1e-5) -> None:
    """The run's saved observation statistics commute with the mirror, and the deployed policy (base + residual)
    answers a push at -60° with the mirror of its answer to the same push at +60°, tick by tick."""
    from hpe_agents.policy import load_run
    from hpe_agents.symmetry import MirrorRunningMeanStd
    from humanoid_push_envs.symmetry import env_joint_mirror

    with open(run / "vecnormalize.pkl", "rb") as f:
        rms = pickle.load(f).obs_rms
    assert isinstance(rms, MirrorRunningMeanStd)
    # to rounding, relative to each entry's spread (a zero mean accumulates ~1e-10 N·m over a million updates)
    assert np.all(np.abs(rms.mirror(rms.mean) - rms.mean) <= 1e-8 * np.sqrt(rms.var) + 1e-12)
    np.testing.assert_allclose(np.abs(rms.mirror(rms.var)), rms.var, rtol=1e-8)
    envs = [gym.make("HumanoidPush/Stand-v0", model="thesis72", reset_noise_scale=0.0,
                     push={"direction_deg": d, "impulse_range": [15.0, 15.0], "first_time": 0.2, "max_pushes": 1})
            for d in (60.0, -60.0)]
    joints = env_joint_mirror(envs[0])
    factory = load_run(run)
    policies = [factory(e) for e in envs]
    obs = [e.reset(seed=0)[0] for e in envs]
    for p in policies:
        p.reset()
    for _ in range(ticks):
        a, b = (np.asarray(p.predict(o, deterministic=True)[0], dtype=float) for p, o in zip(policies, obs))
        np.testing.assert_allclose(joints(a), b, rtol=0, atol=atol)
        obs = [e.step(x)[0] for e, x in zip(envs, (a, b))]
    for e in envs:
        e.close()
