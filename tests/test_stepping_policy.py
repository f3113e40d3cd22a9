"""The experimental PR-MPC + DBFC stepping policy: what already holds (see its module docstring)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from hpe_baselines.stepping.policy import SteppingConfig, SteppingPolicy
from hpe_baselines.wbc.standing import ankle
from humanoid_push_envs.core.errors import ConfigError


def _env(J: float, direction: float = 0.0, seconds: float = 3.0):
    return gym.make("HumanoidPush/Stand-v0", model="thesis72", episode_length_s=seconds,
                    push={"impulse_range": (J, J), "direction_deg": direction, "first_time": 1.0, "max_pushes": 1})


def test_below_the_trigger_it_is_the_standing_policy():
    """A push the ankle strategy holds (10 N·s): no plan, no step, the standing policy's actions exactly."""
    e1, e2 = _env(10.0), _env(10.0)
    o1, _ = e1.reset(seed=3)
    o2, _ = e2.reset(seed=3)
    step, stand = SteppingPolicy(e1), ankle(e2)
    for _ in range(800):
        a1, _ = step.predict(o1)
        a2, _ = stand.predict(o2)
        np.testing.assert_array_equal(a1, a2)
        o1, *_ = e1.step(a1)
        o2, *_ = e2.step(a2)
    assert step.steps == 0 and step.last["phase"] == "stand"


@pytest.mark.slow
def test_a_large_push_plans_a_step_that_lands_on_the_footstep():
    env = _env(25.0)
    obs, _ = env.reset(seed=0)
    pol = SteppingPolicy(env, SteppingConfig(strategies=("NS", "LS1", "RS1")))
    phases, landing = set(), None
    for _ in range(700):
        a, _ = pol.predict(obs)
        assert np.all(np.isfinite(a))
        obs, _, term, trunc, _ = env.step(a)
        phases.add(pol.last["phase"])
        if "touchdown" in pol.last and landing is None:
            landing = float(np.hypot(*(pol.last["landed"] - pol.last["planned"])))
        if term or trunc:
            break
    assert {"shift", "swing"} <= phases and pol.steps >= 1
    assert landing is not None and landing < 0.05  # the F/T touchdown, within 5 cm of the planned footstep


def test_config_errors_name_the_field():
    with pytest.raises(ConfigError, match="strategies"):
        SteppingConfig(strategies=("XS1",))
    with pytest.raises(ConfigError, match=r"unknown keys \['n_step'\]"):
        SteppingConfig(mpc={"n_step": 1})
