"""ResidualSAC (hpe_agents.sac): the policy warm-up and the critic burn-in; the defaults are SB3's SAC."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from stable_baselines3.common.vec_env import DummyVecEnv

from hpe_agents.config import TrainConfig, algorithm, from_dict
from hpe_agents.train import _model
from humanoid_push_envs.core.errors import ConfigError


def _sac(tmp_path, **hyper):
    cfg = from_dict(TrainConfig, {
        "algo": "SAC", "env": {"id": "HumanoidPush/LIPM-v0", "kwargs": {"action_mode": "target"}},
        "total_timesteps": 64, "n_envs": 1, "zero_init": True,
        "hyperparameters": {"batch_size": 16, "buffer_size": 500, **hyper},
        "policy_kwargs": {"net_arch": [16], "log_std_init": -3.0}})
    venv = DummyVecEnv([lambda: gym.make("HumanoidPush/LIPM-v0", action_mode="target")])
    return _model(cfg, venv, tmp_path / "tb"), venv


def test_sac_is_the_residual_subclass_and_its_options_are_hyperparameters():
    cls = algorithm("SAC")
    assert cls.__name__ == "ResidualSAC"
    with pytest.raises(ConfigError, match=r"unknown keys \['warmupp'\]"):
        from_dict(TrainConfig, {"algo": "SAC", "env": {"id": "HumanoidPush/LIPM-v0"}, "total_timesteps": 8,
                                "hyperparameters": {"warmupp": "policy"}})


@pytest.mark.parametrize("hyper,match", [({"warmup": "zero"}, r"warmup='zero'; choose one of \('uniform', 'policy'\)"),
                                         ({"critic_burn_in": -1}, r"critic_burn_in=-1 must be an integer >= 0")])
def test_bad_options_name_the_field(tmp_path, hyper, match):
    with pytest.raises(ConfigError, match=match):
        _sac(tmp_path, **hyper)


@pytest.mark.parametrize("warmup", ["uniform", "policy"])
def test_warmup_acts_with_the_policy_or_uniformly(tmp_path, warmup):
    """Before ``learning_starts``: "policy" samples the zero-initialized actor (std exp(−3) = 0.05 before the
    squash: every component within 0.25 of 0 on 200 draws, 5 std), "uniform" SB3's uniform actions over [−1, 1]
    (a quarter of them beyond 0.75 in magnitude)."""
    model, venv = _sac(tmp_path, learning_starts=1000, warmup=warmup)
    try:
        model._last_obs = venv.reset()
        a = np.concatenate([model._sample_action(1000)[1] for _ in range(200)])
        if warmup == "policy":
            assert np.abs(a).max() < 0.25
        else:
            assert np.mean(np.abs(a) > 0.75) > 0.15
    finally:
        venv.close()


def test_critic_burn_in_freezes_the_actor_and_entropy_but_not_the_critic(tmp_path):
    """For ``critic_burn_in`` gradient steps the actor (its zeroed mean head) and the entropy coefficient stay where
    they are while the critic moves; after it they move too."""
    import torch

    model, venv = _sac(tmp_path, learning_starts=16, warmup="policy", critic_burn_in=40)
    try:
        critic0 = [p.detach().clone() for p in model.critic.parameters()]
        ent0 = model.log_ent_coef.detach().clone()
        model.learn(50)  # 34 gradient steps (after 16 warm-up steps), all inside the burn-in
        assert model._n_updates == 34
        assert torch.count_nonzero(model.actor.mu.weight) == 0 and torch.equal(model.log_ent_coef, ent0)
        assert any(not torch.equal(p, q) for p, q in zip(model.critic.parameters(), critic0))
        model.learn(20, reset_num_timesteps=False)
        assert torch.count_nonzero(model.actor.mu.weight) > 0 and not torch.equal(model.log_ent_coef, ent0)
    finally:
        venv.close()
