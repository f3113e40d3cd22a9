"""The task-space residual (hpe_baselines.wbc.task_residual, hpe_agents.residual space="task"): an offset to the DBFC
policies' desired COM acceleration and centroidal momentum rate. Zero reproduces each base exactly; an offset moves
the requested wrench by exactly m·ΔC̈ and ΔḢ; training (the wrapper) and deployment (the saved policy) apply the
same actions; bad input is refused by name."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from hpe_baselines.wbc.task_residual import TaskResidual
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.evaluation.policies import policy_factory
from tests.helpers.residuals import wrapper_and_deployed

pytest.importorskip("stable_baselines3")

from hpe_agents.config import ResidualSpec
from hpe_agents.policy import ResidualPolicy
from hpe_agents.residual import ResidualActionWrapper, task_scales

PUSH = {"impulse_range": (24.0, 24.0), "first_time": 0.3, "max_pushes": 1, "direction_deg": 0.0}
ANKLE, STEPPING = "hpe_baselines.wbc.standing:ankle", "hpe_baselines.stepping.policy:prmpc_dbfc"


def _stand(**kw):
    return gym.make("HumanoidPush/Stand-v0", model="thesis72", **kw)


@pytest.mark.parametrize("name", [ANKLE, STEPPING])
def test_the_offset_moves_the_requested_wrench_by_m_dc_and_dh(name):
    """Standing (the stepping policy's stand phase too): the same state twice, with and without the offset."""
    env = _stand(push={"enabled": False})
    obs, _ = env.reset(seed=0)
    pol = policy_factory(name)(env)
    pol.predict(obs)
    base = pol.last["wrench_des"].copy()
    offset = np.array([1.5, -0.7, 12.0, -25.0, 4.0])
    pol.task_residual.set(offset)
    pol.predict(obs)  # the same state: only the offset differs
    m = (pol.dyn if name == ANKLE else pol.stand.dyn).mass
    np.testing.assert_allclose(pol.last["wrench_des"] - base, [m * 1.5, m * -0.7, 0.0, 12.0, -25.0, 4.0],
                               rtol=0, atol=1e-9)
    pol.reset()  # the caller's input survives the policy's reset; clear() drops it
    assert pol.task_residual.active
    pol.task_residual.clear()
    pol.predict(obs)
    np.testing.assert_allclose(pol.last["wrench_des"], base, rtol=0, atol=1e-9)


def test_bad_offsets_and_scales_are_refused_by_name():
    t = TaskResidual()
    with pytest.raises(ConfigError, match=r"shape \(5,\)"):
        t.set(np.zeros(3))
    with pytest.raises(ConfigError, match="hdot_y=nan must be finite"):
        t.set([0, 0, 0, np.nan, 0])
    with pytest.raises(ConfigError, match=r"com_acc_x=60.0 must be finite and within ±50.0 m/s²"):
        t.set([60.0, 0, 0, 0, 0])
    assert not t.active and not np.any(t.value)  # nothing half-applied
    with pytest.raises(ConfigError, match=r"task_scale\[hdot_z\]"):
        task_scales([1, 1, 1, 1, 0])
    with pytest.raises(ConfigError, match="5 numbers"):
        task_scales([1, 1])
    with pytest.raises(ConfigError, match="task_residual"):
        ResidualActionWrapper(_stand(), "hpe_baselines.policies:pd_hold", space="task")
    with pytest.raises(ConfigError, match="residual_space"):
        ResidualActionWrapper(_stand(), ANKLE, space="joint")
    with pytest.raises(ConfigError, match="task_scale is for"):
        ResidualSpec(base_policy=ANKLE, task_scale=[1, 1, 1, 1, 1])


@pytest.mark.slow
@pytest.mark.parametrize("base", [ANKLE, STEPPING])
def test_a_zero_task_residual_reproduces_the_base_exactly(base):
    """A 24 N·s push (the stepping base steps): the same torques and states, step for step, at period 8."""
    plain = _stand(push=PUSH)
    policy = policy_factory(base)(plain)
    res = gym.make("HumanoidPush/Residual-v0", env_id="HumanoidPush/Stand-v0", base_policy=base,
                   residual_space="task", residual_period=8, model="thesis72", push=PUSH)
    assert res.action_space.shape == (5,)
    obs, _ = plain.reset(seed=5)
    res.reset(seed=5)
    steps = 0
    for _ in range(100):
        _, _, term_r, _, info = res.step(np.zeros(5, np.float32))
        for _ in range(info["env_steps"]):
            action, _ = policy.predict(obs)
            obs, _, term, _, _ = plain.step(action)
            steps += 1
        np.testing.assert_array_equal(info["applied_action"], np.asarray(action, np.float64))
        np.testing.assert_array_equal(res.unwrapped.data.qpos, plain.unwrapped.data.qpos)
        assert term == term_r
        if term:
            break
    assert steps >= 300  # well past the push at 0.3 s (120 env steps); the ankle base falls from it at ~1 s
    if base == STEPPING:
        assert policy.steps >= 1  # the comparison covered a step


class FakeAgent:
    """A deterministic task residual from the agent's observation."""

    def predict(self, obs, deterministic=True):
        return np.float32([np.sin(30 * obs[0]), np.cos(30 * obs[1]), 0.8, -0.6, np.sin(obs[-1])]), None


def test_the_deployed_task_residual_policy_applies_the_training_wrappers_actions():
    period, agent, push = 4, FakeAgent(), {**PUSH, "first_time": 0.05}
    env = ResidualActionWrapper(_stand(push=push), ANKLE, clip=0.9, period=period, space="task",
                                task_scale=[1.0, 1.0, 30.0, 30.0, 5.0])
    obs, _ = env.reset(seed=3)
    assert obs.shape == env.observation_space.shape and not np.any(obs[-21:])  # no base action yet
    plain = _stand(push=push)
    pol = ResidualPolicy(policy_factory(ANKLE)(plain), agent, 0.0, 0.9, True, period, "task",
                         [1.0, 1.0, 30.0, 30.0, 5.0], plain.action_space.shape)
    applied, obs, last, p_obs = wrapper_and_deployed(env, pol, plain, agent, 3, 6, period)
    np.testing.assert_array_equal(last, applied)
    np.testing.assert_array_equal(p_obs, obs[:-21])
    np.testing.assert_array_equal(pol.task.value, env.task.value)
    assert abs(env.task.value[2] - 0.8 * 30.0) < 1e-6  # a residual of 0.8 · 30 N·m about x was applied
