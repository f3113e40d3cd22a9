"""The residual agent's period: k env steps per agent step, the residual held, the base acting at every env step;
training (the wrapper) and deployment (the saved policy) apply the same actions."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from hpe_agents.config import ResidualSpec
from hpe_agents.policy import ResidualPolicy
from hpe_agents.residual import ResidualActionWrapper
from humanoid_push_envs.core.errors import ConfigError
from tests.helpers.residuals import wrapper_and_deployed

LIPM = {"id": "HumanoidPush/LIPM-v0", "action_mode": "target", "push": {"enabled": False}}


class StateBase:
    """A base whose action depends on the observation, so that a base held over the period would show."""

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        return np.tanh(5.0 * np.asarray(obs[:2], np.float64)), state


class FakeAgent:
    """Deterministic residual from the agent's observation (the obs with the base action appended)."""

    def predict(self, obs, deterministic=True):
        return np.float32([np.sin(40.0 * obs[0]) + 0.5, np.cos(40.0 * obs[1]) - 0.5]), None


def _lipm():
    kw = {k: v for k, v in LIPM.items() if k != "id"}
    return gym.make(LIPM["id"], **kw)


@pytest.mark.parametrize("period", [1, 3])
def test_a_period_runs_k_env_steps_with_the_residual_held_and_sums_their_rewards(period):
    env = ResidualActionWrapper(_lipm(), StateBase(), scale=0.5, clip=0.6, base_in_obs=True, period=period)
    plain, base = _lipm(), StateBase()
    obs, _ = env.reset(seed=1)
    p_obs, _ = plain.reset(seed=1)
    r32 = np.float32([0.3, -0.8])
    for _ in range(4):
        o, reward, term, trunc, info = env.step(r32)
        total = 0.0
        for _ in range(period):
            b, _ = base.predict(p_obs)
            p_obs, rew, *_ = plain.step(b + 0.5 * np.clip(r32.astype(np.float64), -0.6, 0.6))
            total += rew
        np.testing.assert_array_equal(o[:-2], p_obs)
        np.testing.assert_array_equal(o[-2:], base.predict(p_obs)[0].astype(np.float32))  # the next base action
        assert reward == pytest.approx(total, abs=1e-12) and info["env_steps"] == period


def test_a_period_ends_at_the_env_step_that_ends_the_episode():
    inner = gym.make("HumanoidPush/LIPM-v0", action_mode="target", push={"enabled": False}, episode_length_s=0.05)
    env = ResidualActionWrapper(inner, StateBase(), scale=0.1, period=4)
    env.reset(seed=0)
    n_steps = round(0.05 / env.unwrapped.control_dt)
    ran = 0
    while True:
        *_, term, trunc, info = env.step(np.zeros(2, np.float32))
        ran += info["env_steps"]
        if term or trunc:
            break
    assert trunc and ran == n_steps and info["env_steps"] == (n_steps - 1) % 4 + 1


def test_the_deployed_residual_policy_applies_the_training_wrappers_actions():
    """ResidualPolicy (what hpe-agents evaluate runs) recomputes the residual every period ticks, as the wrapper."""
    period, agent = 3, FakeAgent()
    env = ResidualActionWrapper(_lipm(), StateBase(), scale=0.5, clip=0.6, base_in_obs=True, period=period)
    plain = _lipm()
    pol = ResidualPolicy(StateBase(), agent, scale=0.5, clip=0.6, base_in_obs=True, period=period)
    applied, obs, last, p_obs = wrapper_and_deployed(env, pol, plain, agent, 2, 5, period)
    np.testing.assert_array_equal(last, applied)  # both clip the residual in float64
    np.testing.assert_array_equal(p_obs, obs[:-2])


def test_the_residual_period_is_checked():
    for bad in (0, 2.5, True, 10_000):
        with pytest.raises(ConfigError, match=r"residual period must be an integer in \[1, 1000\]"):
            ResidualSpec(base_policy="hpe_baselines.policies:pd_hold", period=bad)
    with pytest.raises(ConfigError, match="residual period"):
        gym.make("HumanoidPush/Residual-v0", env_id="HumanoidPush/Stand-v0",
                 base_policy="hpe_baselines.policies:pd_hold", residual_period=0)


def test_the_residual_penalty_charges_w_mean_r2_per_env_step():
    """reward = Σ env rewards − k · w · mean(clip(r)²); the env's physics are untouched by it."""
    plain = ResidualActionWrapper(_lipm(), StateBase(), scale=0.5, clip=0.6, period=3)
    charged = ResidualActionWrapper(_lipm(), StateBase(), scale=0.5, clip=0.6, period=3, penalty=0.4)
    plain.reset(seed=4)
    charged.reset(seed=4)
    r32 = np.float32([0.3, -0.8])  # clipped to (0.3, -0.6): mean r² = 0.225
    for _ in range(3):
        o1, rew1, *_ = plain.step(r32)
        o2, rew2, *_, info = charged.step(r32)
        np.testing.assert_array_equal(o1, o2)
        assert rew1 - rew2 == pytest.approx(3 * 0.4 * 0.225, abs=1e-6)
        assert info["residual_penalty"] == pytest.approx(3 * 0.4 * 0.225, abs=1e-6)
    with pytest.raises(ConfigError, match=r"residual_penalty"):
        ResidualActionWrapper(_lipm(), StateBase(), penalty=-1.0)
    with pytest.raises(ConfigError, match=r"residual.penalty"):
        ResidualSpec(base_policy="hpe_baselines.policies:pd_hold", penalty=1e3)


def test_the_rate_penalty_charges_w_mean_dr2_per_agent_step_from_zero_after_reset():
    """reward = Σ env rewards − w · mean((clip(r) − clip(r_prev))²), r_prev = 0 after a reset; physics untouched."""
    plain = ResidualActionWrapper(_lipm(), StateBase(), scale=0.5, clip=0.6, period=3)
    charged = ResidualActionWrapper(_lipm(), StateBase(), scale=0.5, clip=0.6, period=3, rate_penalty=2.0)
    residuals = [np.float32([0.3, -0.8]), np.float32([0.3, -0.8]), np.float32([-0.1, 0.2])]
    # clipped: (0.3, -0.6), the same, (-0.1, 0.2): changes from zero, none, (-0.4, 0.8)
    expected = [2.0 * (0.09 + 0.36) / 2, 0.0, 2.0 * (0.16 + 0.64) / 2]
    for episode in range(2):  # the second episode starts again from a zero residual
        plain.reset(seed=4)
        charged.reset(seed=4)
        for r, cost in zip(residuals, expected):
            o1, rew1, *_ = plain.step(r)
            o2, rew2, *_, info = charged.step(r)
            np.testing.assert_array_equal(o1, o2)
            assert rew1 - rew2 == pytest.approx(cost, abs=1e-6)
            assert info["residual_penalty"] == pytest.approx(cost, abs=1e-6)
    with pytest.raises(ConfigError, match=r"residual_rate_penalty"):
        ResidualActionWrapper(_lipm(), StateBase(), rate_penalty=-1.0)
    with pytest.raises(ConfigError, match=r"residual.rate_penalty"):
        ResidualSpec(base_policy="hpe_baselines.policies:pd_hold", rate_penalty=1e3)


def test_the_penalty_gate_weights_the_penalty_by_the_capture_points_distance_from_the_feet():
    """penalty_gate s: each env step charges w · mean(r²) · exp(-(|ξ - c| / s)²), the same Gaussian as Stand-v0's
    capture-point reward term (weight 0.5, scale 0.05 m), read here from that term: with s = 0.05 m the gate is
    term / 0.5, with s = 0.1 m its (0.05 / 0.1)² power; the physics is untouched."""
    kw = {"model": "thesis72", "action_mode": "pd", "push": {"impulse_range": [20.0, 20.0], "first_time": 0.02,
                                                              "direction_deg": 0.0}}
    envs = {s: gym.make("HumanoidPush/Residual-v0", env_id="HumanoidPush/Stand-v0",
                        base_policy="hpe_baselines.policies:pd_hold", residual_scale=0.01, residual_penalty=0.4,
                        residual_penalty_gate=s, **kw) for s in (None, 0.05, 0.1)}
    for env in envs.values():
        env.reset(seed=3)
    r = np.full(envs[None].action_space.shape, 0.5, np.float32)  # mean r² = 0.25
    gates = []
    for _ in range(120):  # 0.3 s: the push moves ξ ahead of the feet
        out = {s: env.step(r) for s, env in envs.items()}
        (o0, rew0, *_, info0), (o1, rew1, *_, info1), (o2, rew2, *_, info2) = out[None], out[0.05], out[0.1]
        np.testing.assert_array_equal(o0, o1)
        np.testing.assert_array_equal(o0, o2)
        gate = info1["reward_terms"]["capture_point"] / 0.5
        gates.append(gate)
        assert info0["residual_penalty"] == pytest.approx(0.4 * 0.25, abs=1e-9)
        assert info1["residual_penalty"] == pytest.approx(0.4 * 0.25 * gate, abs=1e-9)
        assert info2["residual_penalty"] == pytest.approx(0.4 * 0.25 * gate ** 0.25, abs=1e-9)
        assert rew1 - rew0 == pytest.approx(0.4 * 0.25 * (1.0 - gate), abs=1e-9)
        assert rew2 - rew0 == pytest.approx(0.4 * 0.25 * (1.0 - gate ** 0.25), abs=1e-9)
    assert max(gates) > 0.8 and min(gates) < 0.2  # both ends of the gate were exercised
    with pytest.raises(ConfigError, match=r"residual_penalty_gate.*MuJoCo humanoid"):
        ResidualActionWrapper(_lipm(), StateBase(), penalty=1.0, penalty_gate=0.05)
    with pytest.raises(ConfigError, match=r"residual_penalty_gate"):
        ResidualActionWrapper(envs[None].unwrapped, StateBase(), penalty_gate=0.0)
    with pytest.raises(ConfigError, match=r"residual.penalty_gate"):
        ResidualSpec(base_policy="hpe_baselines.policies:pd_hold", penalty_gate=2.0)
